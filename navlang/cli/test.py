"""`navlang test`: golden-output runner for users' CI.

Every `X.nav` found is compiled and compared with its expected file beside it: `X.path.json`
(the canonical path file) or `X.stderr` (a program expected to fail with exactly those
diagnostics); the test logic is `navlang.goldens`, shared with the pytest plugin. A program with
no expected file is counted (an error when it was named on the command line); `--bless` writes
or rewrites expected files. `--shard K/N` runs one of N CI jobs' share, `--junit-xml` writes a
report for CI systems.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from navlang.cli.common import (
    EXIT_INPUT,
    EXIT_OK,
    UsageError,
    add_budgets,
    add_common,
    emit,
    human_stream,
)
from navlang.cli.compile import find_programs
from navlang.cli.roadmap import add_cache_options, cache_option
from navlang.cli.worlds import add_world_option, world_argument
from navlang.diagnostics import Diagnostic, error
from navlang.files import write_atomic

if TYPE_CHECKING:
    from navlang.goldens.case import Result
    from navlang.goldens.junit import Case


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "test",
        help="check that committed path files and expected errors are current",
        description="Compile every X.nav and compare it with X.path.json or X.stderr beside "
        "it; print a unified diff for each mismatch and count the programs with no expected "
        "file.",
    )
    parser.add_argument(
        "paths", nargs="*", default=["."], metavar="PATH", help=".nav files or folders (default: .)"
    )
    parser.add_argument(
        "--bless", action="store_true", help="write the expected files from the current output"
    )
    parser.add_argument(
        "--shard",
        metavar="K/N",
        help="run only the K-th of N equal shares of the programs (a CI matrix of N jobs)",
    )
    parser.add_argument(
        "--junit-xml", metavar="FILE", help="also write the results as a JUnit XML report"
    )
    add_world_option(parser)
    add_cache_options(parser)
    add_budgets(parser, waypoints=True)
    add_common(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from navlang.goldens.case import run_case
    from navlang.goldens.outputs import GoldenCompiler

    world = world_argument(args.world) if args.world else None
    compiler = GoldenCompiler(
        world,
        max_steps=args.max_steps,
        max_waypoints=args.max_waypoints,
        cache=cache_option(args),
    )
    found = find_programs(args.paths)
    named = {program for program, _, base in found if base is None}
    programs = _my_share(args.shard, [program for program, _, _ in found], compiler.world_of)
    out = human_stream(args)  # stderr when the diagnostics document holds stdout
    problems: list[Diagnostic] = []
    shown: set[Diagnostic] = set()
    cases: list[Case] = []
    counts = {"passed": 0, "failed": 0, "missing": 0, "blessed": 0}
    for program in programs:
        result = run_case(compiler, program, bless_it=args.bless)
        problem = _report(result, program in named, out, counts)
        if problem is not None:
            problems.append(problem)
        # A path file holds no warnings: shown here (once each: a world's own warning would
        # otherwise come with every program of it), so a passing test does not hide them.
        for warned in result.warnings:
            if warned not in shown:
                shown.add(warned)
                problems.append(warned)
        cases.append(_junit_case(result, problem))
    if args.junit_xml:
        from navlang.goldens.junit import junit_xml

        write_atomic(Path(args.junit_xml), junit_xml(cases))
    print(_summary(counts, args.shard, len(programs), len(found)), file=out, flush=True)
    code = emit(args, problems, summary=False)
    return EXIT_INPUT if counts["failed"] or code else EXIT_OK


def _my_share(
    text: str | None, programs: list[Path], world_of: Callable[[Path], Path | None]
) -> list[Path]:
    if text is None:
        return programs
    from navlang.goldens.shard import ShardError, parse_shard, shard

    try:
        k, n = parse_shard(text)
    except ShardError as exc:
        raise UsageError(f"--shard: {exc}") from None
    keys = [(_posix(world_of(p)), _posix(p)) for p in programs]
    return shard(programs, keys, k, n)


def _posix(path: Path | None) -> str:
    """A path as every CI job spells it: relative to the folder the job runs in."""
    if path is None:
        return ""
    try:
        return Path(os.path.relpath(path)).as_posix()
    except ValueError:  # another drive on Windows
        return path.as_posix()


def _report(result: Result, named: bool, out: TextIO, counts: dict[str, int]) -> Diagnostic | None:
    """Print one program's outcome and count it; the diagnostic it is an error with, if any."""
    from navlang.goldens.expected import Status, accept_hint

    program = result.program.as_posix()
    verdict = result.verdict
    if result.blessed:
        assert result.target is not None
        print(f"blessed {result.target.as_posix()}", file=out)
        counts["blessed"] += 1
        return None
    if verdict.status is Status.PASSED:
        counts["passed"] += 1
        return None
    if verdict.status is Status.MISSING:
        print(f"no expected file: {program}", file=out)
        # Each program is counted once: a named one fails, so it is not also "without".
        counts["failed" if named else "missing"] += 1
        return _no_expected(program) if named else None
    counts["failed"] += 1
    print(f"FAIL {program}", file=out)
    if verdict.status is Status.BROKEN:
        return verdict.problem
    print(verdict.diff, end="", file=out)
    print(f"= help: {accept_hint(program)}", file=out)
    return None


def _no_expected(program: str) -> Diagnostic:
    return error(
        "E092",
        f"`{program}` has no expected file (`.path.json` or `.stderr`) to test it against",
        file=program,
        help=f"write one from the current output with `navlang test --bless {program}`",
    )


def _summary(counts: dict[str, int], shard: str | None, share: int, total: int) -> str:
    parts = [f"{counts['passed']} passed", f"{counts['failed']} failed"]
    if counts["missing"]:
        parts.append(f"{counts['missing']} without expected file")
    if counts["blessed"]:
        parts.append(f"{counts['blessed']} blessed")
    line = ", ".join(parts)
    if shard is not None:
        line += f" (shard {shard}: {share} of {total} programs)"
    return line


def _junit_case(result: Result, problem: Diagnostic | None) -> Case:
    from navlang.goldens.expected import Status, accept_hint
    from navlang.goldens.junit import Case
    from navlang.report import render

    program = result.program.as_posix()
    folder, name = result.program.parent.as_posix(), result.program.name
    status = result.verdict.status
    if result.blessed or status is Status.PASSED:
        return Case(name, folder, "passed")
    if problem is not None:
        kind = "failed" if problem.code == "E092" else "error"
        return Case(name, folder, kind, problem.message, render([problem], "text"))
    if status is Status.MISSING:
        return Case(name, folder, "skipped", "no expected file")
    text = result.verdict.diff + f"help: {accept_hint(program)}\n"
    return Case(name, folder, "failed", "the output differs from the expected file", text)
