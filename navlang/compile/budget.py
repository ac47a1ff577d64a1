"""`budget D`: the estimated duration of the whole program must be at most D (E531)."""

from __future__ import annotations

from navlang.compile.path import Action, CompiledPath, Segment
from navlang.diagnostics import Diagnostic, error
from navlang.lang.motion import Node

# How many of the largest contributors the error names.
SHOWN = 3


def over_budget(path: CompiledPath, budget: Node) -> Diagnostic | None:
    limit = float(budget.duration or 0.0)
    total = path.duration
    if total <= limit:
        return None
    steps = path.steps()
    # Largest first; among equals, the one that ran first.
    largest = sorted(steps, key=lambda s: (-s.duration, s.step))[:SHOWN]
    notes = [f"{_describe(step)}: {_seconds(step.duration)} s" for step in largest]
    return error(
        "E531",
        f"the program takes about {_seconds(total)} s, more than its budget of {limit:g} s",
        budget.span,
        f"over by {_seconds(total - limit)} s",
        notes=["the largest parts: " + "; ".join(notes)],
        help="raise the budget, or shorten the route, the waits or the loops",
    )


def _seconds(value: float) -> str:
    # A tenth of a second, as `explain` shows it; a time of many digits (a tiny `[robot]
    # speed`) in scientific notation rather than as a 300-digit number.
    return f"{value:.1f}" if value < 1e12 else f"{value:.3g}"


def _describe(step: Segment | Action) -> str:
    where = f"`{step.command}` at {step.line}:{step.column}"
    if isinstance(step, Segment) and step.command.startswith("visit"):
        where += f" (to `{step.landmark}`)"
    if step.iterations:
        where += " in iteration " + ".".join(str(i) for i in step.iterations)
    return where
