"""`navlang test`: golden-output runner for users' CI.

Every `X.nav` with an expected file beside it is compiled and compared: `X.path.json` (the
canonical path file) or `X.stderr` (a program expected to fail with exactly those text-format
diagnostics). File names inside both are relative to the program's folder, so the expected
files do not depend on where the command runs. `--bless` rewrites them from the actual output.
"""

from __future__ import annotations

import argparse
import difflib
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from navlang.cli.common import (
    EXIT_INPUT,
    EXIT_OK,
    add_budgets,
    add_common,
)
from navlang.cli.compile import Session, find_programs, relative
from navlang.cli.worlds import add_world_option
from navlang.diagnostics import Diagnostic, Label, Sink
from navlang.files import write_atomic
from navlang.report import Sources, render, summary_line
from navlang.source import SourceFile

PATH_SUFFIX = ".path.json"
STDERR_SUFFIX = ".stderr"


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "test",
        help="check that committed path files and expected errors are current",
        description="Compile every X.nav that has X.path.json or X.stderr beside it and compare "
        "with that file; print a unified diff for each mismatch.",
    )
    parser.add_argument(
        "paths", nargs="*", default=["."], metavar="PATH", help=".nav files or folders (default: .)"
    )
    parser.add_argument("--bless", action="store_true", help="rewrite the expected files")
    add_world_option(parser)
    add_budgets(parser, waypoints=True)
    add_common(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    session = Session(args.world, None, args.max_steps, args.max_waypoints)
    passed = failed = blessed = 0
    for program, _, _ in find_programs(args.paths):
        expected = expected_files(program)
        if not any(p.is_file() for p in expected):
            continue
        target, actual = actual_output(session, program)
        old = target.read_text(encoding="utf-8") if target.is_file() else None
        if old == actual:
            passed += 1
            continue
        if args.bless:
            write_atomic(target, actual)
            for other in expected:
                if other != target and other.is_file():
                    other.unlink()
            print(f"blessed {target.as_posix()}")
            blessed += 1
            continue
        failed += 1
        print(f"FAIL {program.as_posix()}")
        before = old if old is not None else _other(expected, target)
        print(
            "".join(
                difflib.unified_diff(
                    before.splitlines(keepends=True),
                    actual.splitlines(keepends=True),
                    fromfile=f"{_existing(expected, target).as_posix()} (expected)",
                    tofile=f"{target.as_posix()} (actual)",
                )
            ),
            end="",
        )
    parts = [f"{passed} passed", f"{failed} failed"] + ([f"{blessed} blessed"] if blessed else [])
    print(", ".join(parts))
    return EXIT_INPUT if failed else EXIT_OK


def expected_files(program: Path) -> list[Path]:
    """`X.path.json` and `X.stderr` beside `X.nav`."""
    stem = program.name.removesuffix(".nav")
    return [program.with_name(stem + suffix) for suffix in (PATH_SUFFIX, STDERR_SUFFIX)]


def actual_output(session: Session, program: Path) -> tuple[Path, str]:
    """Compile `program` (named by its file name alone) and return the expected file its
    outcome is compared with and the actual text: the path file, or the diagnostics."""
    from navlang.compile.writers import WriteContext, write_json

    expected = expected_files(program)
    outcome = session.compile(program, program.name)
    if outcome.path is not None and outcome.world is not None:
        folder = program.parent
        context = WriteContext(program.name, relative(outcome.world, folder))
        return expected[0], write_json(outcome.path, context)
    sink = Sink()
    sink.extend(outcome.diagnostics)
    shown, omitted = sink.capped()
    shown, sources = _relocated(shown, program, session.sources)
    text = render(shown, "text", sources, colour=False, omitted=omitted)
    line = summary_line(sink.error_count(), sink.warning_count())
    return expected[1], text + (f"{line}\n" if line else "")


def _relocated(
    diagnostics: Sequence[Diagnostic], program: Path, sources: Sources
) -> tuple[list[Diagnostic], Sources]:
    """The diagnostics with every other file (the world's) named relative to the program's
    folder, in spans and in backticked names in the text, and the sources under those names."""
    names: dict[str, str] = {program.name: program.name}
    moved = Sources()

    def name(old: str) -> str:
        if old not in names:
            names[old] = relative(Path(old), program.parent)
            found = sources.get(old)
            if found is not None:
                moved.add(SourceFile(names[old], found.text))
        return names[old]

    def words(text: str) -> str:
        for old, new in names.items():
            text = text.replace(f"`{old}`", f"`{new}`")
        return text

    def label(old: Label) -> Label:
        span = replace(old.span, file=name(old.span.file))
        return Label(span, words(old.message))

    out = []
    for d in diagnostics:
        primary = label(d.primary) if d.primary else None
        secondary = tuple(label(s) for s in d.secondary)
        file = name(d.file) if d.file else None
        out.append(
            replace(
                d,
                message=words(d.message),
                primary=primary,
                secondary=secondary,
                notes=tuple(words(n) for n in d.notes),
                help=words(d.help) if d.help else None,
                file=file,
            )
        )
    if (own := sources.get(program.name)) is not None:
        moved.add(own)
    return out, moved


def _existing(expected: list[Path], target: Path) -> Path:
    return target if target.is_file() else next(p for p in expected if p.is_file())


def _other(expected: list[Path], target: Path) -> str:
    return _existing(expected, target).read_text(encoding="utf-8")
