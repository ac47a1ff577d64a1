"""`navlang explain`: where a compiled program's time and distance go, one row per executed
statement (segments, `visit` legs, waits and actions in the order they ran) with the totals.
The language server's inlay hints show the same rows, so both read them from here.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from navlang.compile.path import CompiledPath, Segment
from navlang.compile.rounding import num

FORMAT = "navlang.explain/1"


@dataclass(frozen=True)
class Row:
    line: int
    column: int
    command: str
    iterations: tuple[int, ...]
    start: str  # where the robot is when the statement begins
    end: str  # where it is when it ends
    metres: float
    seconds: float
    cumulative: float


@dataclass(frozen=True)
class VisitOrder:
    """The order a `visit` chose, once per execution of the statement."""

    line: int
    column: int
    command: str
    iterations: tuple[int, ...]
    order: tuple[str, ...]


def rows(path: CompiledPath) -> list[Row]:
    out: list[Row] = []
    elapsed = 0.0
    for step in path.steps():
        elapsed += step.duration
        if isinstance(step, Segment):
            start, end, metres = _place(path, step.start), _place(path, step.end), step.length
        else:
            start = end = _place(path, step.waypoint)
            metres = 0.0
        out.append(
            Row(
                step.line,
                step.column,
                step.command,
                step.iterations,
                start,
                end,
                metres,
                step.duration,
                elapsed,
            )
        )
    return out


def visit_orders(path: CompiledPath) -> list[VisitOrder]:
    found: dict[tuple[int, int, tuple[int, ...]], VisitOrder] = {}
    for s in path.segments:
        if not s.command.startswith("visit "):
            continue
        key = (s.line, s.column, s.iterations)
        before = found.get(key)
        order = (*before.order, s.landmark) if before else (s.landmark,)
        found[key] = VisitOrder(s.line, s.column, s.command, s.iterations, order)
    return list(found.values())


def _place(path: CompiledPath, index: int) -> str:
    waypoint = path.waypoints[index]
    return waypoint.landmark if waypoint.landmark is not None else f"node {waypoint.node}"


def _iterations(iterations: tuple[int, ...]) -> str:
    return ".".join(str(i) for i in iterations)


def explain_text(path: CompiledPath) -> str:
    table = [("line", "command", "iteration", "from → to", "metres", "seconds", "cumulative")]
    for r in rows(path):
        table.append(
            (
                f"{r.line}:{r.column}",
                r.command,
                _iterations(r.iterations),
                f"{r.start} → {r.end}",
                f"{r.metres:.1f}",
                f"{r.seconds:.1f}",
                f"{r.cumulative:.1f}",
            )
        )
    widths = [max(len(row[i]) for row in table) for i in range(len(table[0]))]
    numeric = {0, 4, 5, 6}  # right-aligned columns
    lines = [
        "  ".join(
            cell.rjust(widths[i]) if i in numeric else cell.ljust(widths[i])
            for i, cell in enumerate(row)
        ).rstrip()
        for row in table
    ]
    for v in visit_orders(path):
        where = f" in iteration {_iterations(v.iterations)}" if v.iterations else ""
        lines.append(f"`{v.command}` at {v.line}:{v.column}{where} went " + " → ".join(v.order))
    segments, actions = len(path.segments), len(path.actions)
    lines.append(
        f"total: {path.length:.1f} m, {path.duration:.1f} s "
        f"({segments} segment{'s' if segments != 1 else ''}, "
        f"{actions} action{'s' if actions != 1 else ''})"
    )
    return "\n".join(lines) + "\n"


def explain_json(path: CompiledPath, program: str) -> str:
    data = {
        "format": FORMAT,
        "program": program,
        "length": num(path.length),
        "duration": num(path.duration),
        "rows": [
            {
                "line": r.line,
                "column": r.column,
                "command": r.command,
                "iterations": list(r.iterations),
                "from": r.start,
                "to": r.end,
                "metres": num(r.metres),
                "seconds": num(r.seconds),
                "cumulative": num(r.cumulative),
            }
            for r in rows(path)
        ],
        "visits": [
            {
                "line": v.line,
                "column": v.column,
                "command": v.command,
                "iterations": list(v.iterations),
                "order": list(v.order),
            }
            for v in visit_orders(path)
        ],
    }
    return json.dumps(data, ensure_ascii=False, indent=2) + "\n"
