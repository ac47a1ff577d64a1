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


def checked_lines(against: Sequence[str | None], errors: int, warnings: int) -> list[str]:
    """`against[i]` is the world (or landmark file) program i's names were checked in, None
    when none was found; the summary line, then a note when some names went unchecked."""
    count = len(against)
    programs = f"{count} program{'s' if count != 1 else ''} checked"
    found = sorted({a for a in against if a is not None})
    if len(found) == 1:
        programs += f" against {found[0]}"
    elif found:
        programs += f" against {len(found)} worlds"
    outcome = summary_line(errors, warnings) or "no problems"
    lines = [f"{programs}: {outcome}"]
    unchecked = sum(1 for a in against if a is None)
    if unchecked:
        which = "the program" if count == 1 else f"{unchecked} of the {count} programs"
        if unchecked == count and count > 1:
            which = "the programs"
        lines.append(
            f"note: no `world.toml` with a landmark file found for {which} (in its folder or "
            "any parent), so landmark names were not checked; point at one with `--world PATH` "
            "or `--landmarks FILE`"
        )
    return lines
