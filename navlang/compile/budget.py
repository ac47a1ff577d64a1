"""`budget D`: the estimated duration of the whole program must be at most D (E531).

Both sides are compared as the outputs write them, rounded to 1e-6 s: float sums are not exact
(`0.1 s` three times is 0.30000000000000004 s, `0.57 min` is 34.199999999999996 s), and a
program whose path file says 0.3 s meets `budget 0.3 s`.
"""

from __future__ import annotations

from navlang.compile.path import Action, CompiledPath, Segment
from navlang.compile.rounding import num, plain
from navlang.diagnostics import Diagnostic, error
from navlang.lang.motion import Node

# How many of the largest contributors the error names.
SHOWN = 3
# Decimals the message may need to tell the time from the budget (the outputs' resolution).
_MOST_DECIMALS = 6


def over_budget(path: CompiledPath, budget: Node) -> Diagnostic | None:
    limit = float(budget.duration or 0.0)
    total = path.duration
    if num(total) <= num(limit):
        return None
    steps = path.steps()
    # Largest first; among equals, the one that ran first.
    largest = sorted(steps, key=lambda s: (-s.duration, s.step))[:SHOWN]
    notes = [f"{_describe(step)}: {_seconds(step.duration)} s" for step in largest]
    # A tenth of a second, as `explain` shows it, unless that would show the time equal to
    # the budget (`34.2 s, more than its budget of 34.2 s`).
    decimals = next(
        (d for d in range(1, _MOST_DECIMALS) if round(total, d) > round(limit, d)),
        _MOST_DECIMALS,
    )
    return error(
        "E531",
        f"the program takes about {_seconds(total, decimals)} s, more than its budget of "
        f"{plain(limit)} s",
        budget.span,
        f"over by {_seconds(total - limit, decimals)} s",
        notes=["the largest parts: " + "; ".join(notes)],
        help="raise the budget, or shorten the route, the waits or the loops",
    )


def _seconds(value: float, decimals: int = 1) -> str:
    # A time of many digits (a tiny `[robot] speed`) in scientific notation rather than as a
    # 300-digit number.
    return f"{value:.{decimals}f}" if value < 1e12 else f"{value:.3g}"


def _describe(step: Segment | Action) -> str:
    where = f"`{step.command}` at {step.line}:{step.column}"
    if isinstance(step, Segment) and step.command.startswith("visit"):
        where += f" (to `{step.landmark}`)"
    if step.iterations:
        where += " in iteration " + ".".join(str(i) for i in step.iterations)
    return where
