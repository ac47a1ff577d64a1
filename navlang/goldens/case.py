"""One golden test: compile a program, compare with its expected file, bless on request. The
one sequence behind `navlang test` and the pytest plugin's items."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from navlang.diagnostics import Diagnostic
from navlang.goldens.expected import Status, Verdict, bless, compare
from navlang.goldens.outputs import GoldenCompiler, UnreadableProgram


@dataclass(frozen=True)
class Result:
    """`target` and `actual` are None when the program could not be read."""

    program: Path
    verdict: Verdict
    target: Path | None = None
    actual: str | None = None
    blessed: bool = False
    warnings: tuple[Diagnostic, ...] = ()  # of a program that compiles, which its path file lacks


def run_case(compiler: GoldenCompiler, program: Path, *, bless_it: bool = False) -> Result:
    """Test `program`; with `bless_it`, a stale, missing or non-UTF-8 expected file is rewritten
    (raises `WriteError` when it cannot be). One that cannot be read at all (a folder, no
    permission) is left for the user to look at."""
    try:
        outcome = compiler.outcome(program)
    except UnreadableProgram as exc:
        return Result(program, Verdict(Status.BROKEN, problem=exc.problem))
    target, actual, warnings = outcome.target, outcome.text, outcome.warnings
    verdict = compare(program, target, actual)
    rewritable = verdict.status in (Status.FAILED, Status.MISSING) or (
        verdict.problem is not None and verdict.problem.code == "E090"
    )
    if bless_it and rewritable:
        bless(program, target, actual)
        return Result(program, verdict, target, actual, blessed=True, warnings=warnings)
    return Result(program, verdict, target, actual, warnings=warnings)
