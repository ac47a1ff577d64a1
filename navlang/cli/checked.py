"""The line `navlang check` ends with: how many programs, against which world, the outcome.

Printed on stderr in every diagnostic format, so a clean run says it ran (and a run with no
world says the landmark names went unchecked) while stdout keeps only a diagnostics document.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from navlang.report import summary_line


def shown_path(path: Path) -> str:
    """A path as the user sees it: relative to the current folder when that is possible."""
    try:
        return Path(os.path.relpath(path)).as_posix()
    except ValueError:  # another drive on Windows
        return path.as_posix()


def checked_lines(
    against: Sequence[str | None], unread: Sequence[tuple[str, bool]], errors: int, warnings: int
) -> list[str]:
    """`against[i]` is the world (or landmark file) program i's names were checked in, None
    when they were not; `unread` holds, for each program whose world (True) or landmark file
    (False) was found or named but gave no names, that file. The summary line, then a note
    for each reason names went unchecked."""
    count = len(against)
    programs = f"{count} program{'s' if count != 1 else ''} checked"
    found = sorted({a for a in against if a is not None})
    if len(found) == 1:
        programs += f" against {found[0]}"
    elif found:
        programs += f" against {len(found)} worlds"
    outcome = summary_line(errors, warnings) or "no problems"
    lines = [f"{programs}: {outcome}"]
    for where, is_world in sorted(set(unread)):
        why = (
            "it gave no landmark file that could be read (see the errors above, or the "
            "`landmarks` key of its [world])"
            if is_world
            else "it could not be read as a landmark file (see the errors above)"
        )
        lines.append(f"note: landmark names were not checked against {where}: {why}")
    unchecked = sum(1 for a in against if a is None) - len(unread)
    if unchecked:
        which = "the program" if count == 1 else f"{unchecked} of the {count} programs"
        if unchecked == count and count > 1:
            which = "the programs"
        lines.append(
            f"note: no `world.toml` with a landmark file found for {which} (in its folder or "
            "any parent), so landmark names and `do` actions were not checked; point at one with "
            "`--world PATH` or `--landmarks FILE`"
        )
    return lines
