"""The actual output of a program for its golden test, compiled by the workspace engine.

`navlang test` and the pytest plugin both compile here, so the two agree byte for byte; the
engine loads each world once per process (and takes its roadmap from a shared cache folder when
given one). The output is the canonical path file, or the text diagnostics of a program that
does not compile. File names inside both are relative to the program's folder, so the expected
files do not depend on where the tests run.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from navlang.diagnostics import Diagnostic, DiagnosticError, Label, Severity, Sink, error
from navlang.goldens.expected import expected_files
from navlang.report import Sources, render, summary_line
from navlang.source import SourceFile

if TYPE_CHECKING:
    from navlang.cachedir import CacheFolder
    from navlang.workspace.engine import Workspace


class UnreadableProgram(Exception):
    """The program file could not be opened; `problem` says so for its test."""

    def __init__(self, problem: Diagnostic) -> None:
        super().__init__(problem.message)
        self.problem = problem


class GoldenCompiler:
    """Compiles programs for their golden tests; one per process (or pytest worker)."""

    def __init__(
        self,
        world: Path | None = None,
        *,
        max_steps: int = 100_000,
        max_waypoints: int = 100_000,
        cache: CacheFolder | None = None,
    ) -> None:
        from navlang.workspace.engine import Workspace

        self.workspace: Workspace = Workspace(
            world, max_steps=max_steps, max_waypoints=max_waypoints, roadmap_cache=cache
        )

    def world_of(self, program: Path) -> Path | None:
        """The `world.toml` the program is compiled in."""
        return self.workspace.world_path(program)

    def actual(self, program: Path) -> tuple[Path, str]:
        """The expected file the outcome is compared with (`X.path.json` when the program
        compiles, else `X.stderr`) and the actual text. Raises `UnreadableProgram`."""
        outcome = self.outcome(program)
        return outcome.target, outcome.text

    def outcome(self, program: Path) -> Outcome:
        """`actual`, and the warnings of a program that compiles (a path file holds none)."""
        from navlang.compile.writers import WriteContext, write_json
        from navlang.lang.reader import read_source

        path_file, stderr_file = expected_files(program)
        try:
            source = read_source(program, program.name)
        except DiagnosticError as exc:
            return Outcome(stderr_file, _text(program, exc.diagnostics, program.name, None))
        except OSError as exc:
            raise UnreadableProgram(_unreadable(program, exc)) from None
        resolved = program.resolve()
        self.workspace.open(resolved, source.text, 0)
        try:
            analysis = self.workspace.analyse(resolved)
        finally:
            self.workspace.close(resolved)
        assert analysis is not None  # opened just above, in this thread
        if analysis.world is None:
            found = [*analysis.diagnostics, _no_world(program)]
            return Outcome(stderr_file, _text(program, found, str(resolved), source))
        if analysis.compiled is not None:
            world = _relative(analysis.world.path, program.parent)
            text = write_json(analysis.compiled, WriteContext(program.name, world))
            warned = [d for d in analysis.diagnostics if d.severity is Severity.WARNING]
            if not warned:  # most programs: nothing to rename on a fleet's hot path
                return Outcome(path_file, text)
            # Named as the run names the program, and the world's files from the current folder.
            shown, _ = _relocated(
                warned, program, str(resolved), source, program.as_posix(), Path.cwd()
            )
            return Outcome(path_file, text, tuple(shown))
        # The engine names the program by its resolved path; the expected file by its name.
        return Outcome(stderr_file, _text(program, analysis.diagnostics, str(resolved), source))


@dataclass(frozen=True)
class Outcome:
    """What a program gives for its golden test: the expected file it is compared with, the
    actual text, and (for a program that compiles) its warnings, with the program named as
    the run names it."""

    target: Path
    text: str
    warnings: tuple[Diagnostic, ...] = ()


def _text(
    program: Path, diagnostics: Sequence[Diagnostic], named: str, own: SourceFile | None
) -> str:
    """The diagnostics as `navlang compile` prints them, with the summary line; the program is
    `named` in them and `own` is its source (None when it could not be decoded)."""
    sink = Sink()
    sink.extend(diagnostics)
    shown, omitted = sink.capped()
    shown, sources = _relocated(shown, program, named, own, program.name, program.parent)
    text = render(shown, "text", sources, colour=False, omitted=omitted)
    line = summary_line(sink.error_count(), sink.warning_count())
    return text + (f"{line}\n" if line else "")


def _relative(path: Path, folder: Path) -> str:
    return Path(os.path.relpath(path.resolve(), folder.resolve())).as_posix()


def _no_world(program: Path) -> Diagnostic:
    return error(
        "E514",
        f"no `world.toml` for `{program.name}` in its folder or any parent",
        file=program.name,
        help="give the world with `--world PATH`",
    )


def _unreadable(program: Path, exc: OSError) -> Diagnostic:
    return error(
        "E093",
        f"cannot read the program `{program.as_posix()}`: {exc.strerror or exc}",
        file=program.as_posix(),
        help="check that the file exists and can be read, then run the tests again",
    )


def _relocated(
    diagnostics: Sequence[Diagnostic],
    program: Path,
    named: str,
    own: SourceFile | None,
    shown: str,
    folder: Path,
) -> tuple[list[Diagnostic], Sources]:
    """The diagnostics with the program (`named` in them) called `shown` and every other file
    (the world's) relative to `folder`, in spans and in backticked names in the text, and the
    sources under those names."""
    names: dict[str, str] = {named: shown, program.name: shown}
    disk = Sources()
    moved = Sources()
    # A program that could not be decoded has no SourceFile; its spans point into the bytes.
    mine = own if own is not None else disk.get(str(program))
    if mine is not None:
        moved.add(SourceFile(shown, mine.text))

    def name(old: str) -> str:
        if old not in names:
            names[old] = _relative(Path(old), folder)
            found = disk.get(old)
            if found is not None:
                moved.add(SourceFile(names[old], found.text))
        return names[old]

    def words(text: str) -> str:
        for old, new in names.items():
            text = text.replace(f"`{old}`", f"`{new}`")
        return text

    def label(old: Label) -> Label:
        return Label(replace(old.span, file=name(old.span.file)), words(old.message))

    out = []
    for d in diagnostics:
        out.append(
            replace(
                d,
                message=words(d.message),
                primary=label(d.primary) if d.primary else None,
                secondary=tuple(label(s) for s in d.secondary),
                notes=tuple(words(n) for n in d.notes),
                help=words(d.help) if d.help else None,
                file=name(d.file) if d.file else None,
            )
        )
    return out, moved
