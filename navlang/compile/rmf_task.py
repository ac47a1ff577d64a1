"""`navlang compile --format rmf-task`: the path as an Open-RMF `dispatch_task_request` holding
a `compose` task, valid against rmf_api_msgs' and rmf_fleet_adapter's JSON schemas.

RMF would plan its own shortest route to a `go_to_place`; to drive navlang's path instead, every
waypoint of the path is its own `go_to_place`. Consecutive waypoints are the two ends of one
roadmap edge, which is one lane of the navigation graph that `navlang roadmap --export` writes,
and no route between them is shorter than that straight lane, so RMF drives exactly the lanes
of the path. The places are the graph's vertex names (`WriteContext.places`). The robot first
goes to the path's first waypoint (where `start at` puts it); then each segment that moves (a
`visit` has one per leg) and each `wait` and `do` is one phase: a `sequence` of `go_to_place`
for a move (its display category the navlang command), a `perform_action` for `do` (category
the action's `rmf_category`, else its name) and for `wait` (category `wait`), with
`unix_millis_action_duration_estimate` from the time model.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

from navlang.compile.path import Action, CompiledPath, Segment
from navlang.compile.rounding import plain

if TYPE_CHECKING:
    from navlang.compile.writers import WriteContext

WAIT_CATEGORY = "wait"


def write_rmf_task(path: CompiledPath, ctx: WriteContext) -> str:
    places = ctx.places or {}

    def place(index: int) -> str:
        node = path.waypoints[index].node
        return places.get(node, f"n{node}")

    phases: list[object] = []
    if path.waypoints:
        phases.append(_phase([_go(place(0))], f"go to the start, {place(0)}", "start"))
    for step in path.steps():
        if isinstance(step, Segment):
            moves = [_go(place(i)) for i in range(step.start + 1, step.end + 1)]
            if moves:
                phases.append(_phase(moves, step.command, _where(step)))
        else:
            phases.append(_phase([_action(step)], step.command, _where(step)))
    request = {
        "type": "dispatch_task_request",
        "request": {
            "category": "compose",
            "description": {"category": "navlang", "detail": ctx.program, "phases": phases},
            "labels": ["navlang", f"program={ctx.program}"],
        },
    }
    return json.dumps(request, ensure_ascii=False, indent=2) + "\n"


def _where(step: Segment | Action) -> str:
    where = f"line {step.line}, column {step.column}"
    if step.iterations:
        where += ", iteration " + ".".join(str(i) for i in step.iterations)
    return where


def _go(name: str) -> dict[str, object]:
    return {"category": "go_to_place", "description": {"waypoint": name}}


def _action(action: Action) -> dict[str, object]:
    if action.kind == "wait":
        category, detail = WAIT_CATEGORY, f"wait {plain(action.duration)} s"
    else:
        category = action.category or action.name or ""
        detail = action.description or action.name or ""
    return {
        "category": "perform_action",
        "description": {
            "category": category,
            "description": {"navlang": action.command, "detail": detail},
            "unix_millis_action_duration_estimate": round(action.duration * 1000),
        },
    }


def _phase(activities: list[dict[str, object]], category: str, detail: str) -> dict[str, object]:
    sequence = {"activities": activities, "category": category, "detail": detail}
    return {"activity": {"category": "sequence", "description": sequence}}
