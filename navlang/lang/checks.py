"""Structural checks that need no world: where `start at`/`stop at`/`budget` may stand, loop
counts, distances, durations, `visit` lists, empty blocks, and the executed-command budget
(counted, never run)."""

from __future__ import annotations

import math
from collections.abc import Iterator

from navlang.diagnostics import Diagnostic, Label, error, warning
from navlang.lang.ast import (
    Avoid,
    AvoidBlock,
    Budget,
    Command,
    Duration,
    Loop,
    Program,
    Statement,
    Visit,
    Wait,
    walk,
)
from navlang.lang.motion import MAX_VISIT, Kind
from navlang.names import normal_name
from navlang.source import Span
from navlang.textlimits import quoted

# More digits than this and a count is certainly beyond any budget (and `int()` may refuse it).
_MAX_COUNT_DIGITS = 18
# Step counts are capped here, so nested huge loops never build enormous integers.
_CAP = 10**18


def check_structure(program: Program, *, max_steps: int = 100_000) -> list[Diagnostic]:
    out = list(_placement(program))
    out += _budget_placement(program)
    out += _values(program)
    out += _visits(program)
    out += _budget(program, max_steps)
    return out


def _placement(program: Program) -> Iterator[Diagnostic]:
    top = program.statements
    if not top:
        yield error(
            "E100",
            "the program is empty",
            program.span if program.span.end > 0 else None,
            help="a program begins with `start at LANDMARK`",
            file=program.span.file,
        )
        return
    # A `budget` is a declaration about the whole program: it may come before `start at`.
    first = next((s for s in top if not isinstance(s, Budget)), top[0])
    begins = isinstance(first, Command) and first.kind is Kind.START
    if not begins:
        yield error(
            "E101",
            "the program must begin with `start at`",
            _head(first),
            "the first statement is not `start at`",
            help="begin with `start at LANDMARK`: the place the robot starts from",
        )
    stop_index = next(
        (
            i
            for i, s in enumerate(top)
            if isinstance(s, Command) and s.kind is Kind.STOP and i < len(top) - 1
        ),
        None,
    )
    if stop_index is not None:
        stop = top[stop_index]
        after = top[stop_index + 1]
        yield error(
            "E103",
            "statements after `stop at` never run",
            _head(after),
            "unreachable",
            secondary=[Label(stop.span, "the program ends here")],
            help="`stop at` must be the last statement",
        )
    for statement, depth in walk(top):
        if not isinstance(statement, Command):
            continue
        if statement.kind is Kind.START and not (statement is first and depth == 0):
            yield error(
                "E102",
                "`start at` can only be the first statement",
                statement.span,
                "a second `start at`" if begins else "`start at` after other statements",
                secondary=[Label(first.span, "the robot starts here")] if begins else [],
                help="use `go to` to move the robot",
            )
        elif statement.kind is Kind.STOP and depth > 0:
            yield error(
                "E104",
                "`stop at` cannot be inside a block",
                statement.span,
                "inside a block",
                help="use `go to` inside the block and put `stop at` at the end of the program",
            )


def _budget_placement(program: Program) -> Iterator[Diagnostic]:
    first: Budget | None = None
    for statement, depth in walk(program.statements):
        if not isinstance(statement, Budget):
            continue
        if depth > 0:
            yield error(
                "E122",
                "`budget` cannot be inside a block",
                statement.span,
                "inside a block",
                help="a budget is for the whole program: move it to the top level",
            )
        elif first is not None:
            yield error(
                "E121",
                "a program can have only one `budget`",
                statement.span,
                "a second budget",
                secondary=[Label(first.span, "the first budget")],
                help="keep one of them",
            )
        else:
            first = statement


def _duration_problem(duration: Duration, what: str) -> Diagnostic | None:
    number = duration.number
    if number.text.startswith("-"):
        return error(
            "E120",
            f"{what} must be a non-negative duration, found `{quoted(duration.text)}`",
            duration.span,
            "not a usable duration",
            help="write a duration like `5 s` or `1.5 min`",
        )
    if not math.isfinite(duration.seconds):
        return error(
            "E120",
            f"{what} duration is too large to be a number of seconds",
            duration.span,
            "beyond the largest number",
            help="write a duration like `5 s` or `1.5 min`",
        )
    return None


def _visits(program: Program) -> Iterator[Diagnostic]:
    for statement, _ in walk(program.statements):
        if not isinstance(statement, Visit):
            continue
        seen: dict[str, Span] = {}
        for name in statement.landmarks:
            key = normal_name(name.text)  # `café` with a combining accent is `café`
            if key in seen:
                yield error(
                    "E123",
                    f"`visit` lists `{name.text}` twice",
                    name.span,
                    "listed again here",
                    secondary=[Label(seen[key], "first listed here")],
                    help="list each landmark once: `visit` goes to every one of them",
                )
            else:
                seen[key] = name.span
        if len(statement.landmarks) > MAX_VISIT:
            extra = statement.landmarks[MAX_VISIT]
            yield error(
                "E124",
                f"`visit` lists {len(statement.landmarks)} landmarks, more than {MAX_VISIT}",
                Span(
                    extra.span.file,
                    extra.span.line,
                    extra.span.column,
                    statement.span.end_line,
                    statement.span.end_column,
                    extra.span.start,
                    statement.span.end,
                ),
                f"past the {MAX_VISIT}th landmark",
                notes=(
                    f"the best order is searched exactly, which grows as 2^n; {MAX_VISIT} "
                    "is the most that stays fast",
                ),
                help="split the list into two `visit` statements",
            )


def _head(statement: Statement) -> Span:
    return statement.head if isinstance(statement, AvoidBlock | Loop) else statement.span


def _values(program: Program) -> Iterator[Diagnostic]:
    for statement, _ in walk(program.statements):
        if isinstance(statement, Loop):
            count = statement.count
            if not count.is_whole:
                yield error(
                    "E106",
                    f"loop count `{count.text}` is not a whole number",
                    count.span,
                    "expected a whole number of repetitions",
                )
            elif count.text.startswith("-") or count.text == "0":
                yield error(
                    "E107",
                    f"loop count must be at least 1, found `{count.text}`",
                    count.span,
                    "at least 1",
                    help="delete the block if it should not run",
                )
            elif count.text == "1":
                yield warning(
                    "W102",
                    "`loop 1` runs its body once",
                    statement.head,
                    "this loop does not repeat",
                    help="remove the `loop 1 <` and `>` around the body",
                )
        if isinstance(statement, Avoid | AvoidBlock) and statement.radius is not None:
            radius = statement.radius
            if radius.text.startswith("-") or not math.isfinite(radius.value):
                too_large = not radius.text.startswith("-")
                yield error(
                    "E108",
                    "avoid distance is too large to be a number of metres"
                    if too_large
                    else f"avoid distance must be a non-negative number of metres, found "
                    f"`{quoted(radius.text)}`",
                    radius.span,
                    "beyond the largest number" if too_large else "not a usable distance",
                )
        if isinstance(statement, Wait | Budget):
            what = "`wait`" if isinstance(statement, Wait) else "`budget`"
            problem = _duration_problem(statement.duration, what)
            if problem:
                yield problem
        if isinstance(statement, AvoidBlock | Loop) and not statement.body:
            yield warning(
                "W103",
                "empty block does nothing",
                statement.head,
                "this block has no statements",
                help="add statements between `<` and `>`, or delete the block",
            )


def _budget(program: Program, max_steps: int) -> list[Diagnostic]:
    """Count executed commands bottom-up without running anything, as the executor counts
    them: each search or edit command once per run, so a loop of count N costs N times its
    body and a scoped avoid what its body costs. Reports the innermost loops over the limit by
    themselves, else the whole program."""
    over: list[Diagnostic] = []
    cost: dict[int, int] = {}  # id(block) -> steps of one execution of the block
    over_ids: set[int] = set()  # blocks over the limit, by themselves or through a child
    blocks = [s for s, _ in walk(program.statements) if isinstance(s, AvoidBlock | Loop)]
    for block in reversed(blocks):  # a block's children come after it in `walk` order
        body = min(sum(cost.get(id(s), _steps(s)) for s in block.body), _CAP)
        total = _budget_count(block) * body if isinstance(block, Loop) else body
        cost[id(block)] = min(total, _CAP)
        if any(id(s) in over_ids for s in block.body):
            over_ids.add(id(block))
        elif total > max_steps:
            over_ids.add(id(block))
            if isinstance(block, Loop):
                over.append(_over_budget(block, total, max_steps))
    if over:
        return over
    total = 0
    for statement in program.statements:
        total += cost.get(id(statement), _steps(statement))
        if total > max_steps:
            return [
                error(
                    "E022",
                    f"the program would execute more than {max_steps} commands",
                    _head(statement),
                    f"the count passes {max_steps} here",
                    help="shorten the program, or raise the limit with `--max-steps`",
                )
            ]
    return []


def _steps(statement: Statement) -> int:
    """Executed commands of a statement that is not a block, as the executor counts them."""
    return 0 if isinstance(statement, Budget) else 1


def _budget_count(loop: Loop) -> int:
    """The count for the budget: 0 for invalid counts (reported elsewhere), the cap for
    counts too long to convert."""
    text = loop.count.text
    if not loop.count.is_whole or text.startswith("-"):
        return 0
    if len(text) > _MAX_COUNT_DIGITS:
        return _CAP
    return int(text)


def _over_budget(loop: Loop, cost: int, max_steps: int) -> Diagnostic:
    shown = str(cost) if cost < _CAP else "over 10^18"  # exact up to the cap
    count = loop.count.text if len(loop.count.text) <= 30 else loop.count.text[:27] + "..."
    return error(
        "E022",
        f"`loop {count}` would execute {shown} commands, more than the limit of {max_steps}",
        loop.head,
        "this loop",
        help="lower the count, or raise the limit with `--max-steps`",
    )
