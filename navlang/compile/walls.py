"""Warnings for path steps over pose-graph edges that cross obstacles of the map (W521).

The roadmap keeps such edges (the robot drove them, unless `drop_pose_edges_through_obstacles`
drops them), so a path may use one and, on the map, drive through a wall. Each statement whose
path does gets one warning per such edge, at the statement, with the edge's ids, the first
blocked cell in the direction the statement drives it (for each direction it does) and how many
cells it crosses; the number of times it is driven is a note.
"""

from __future__ import annotations

from navlang.compile.path import CompiledPath, Segment
from navlang.diagnostics import Diagnostic, warning
from navlang.lang.motion import MotionGraph
from navlang.roadmap.crossings import Crossing, crossing_pairs
from navlang.source import Span


def path_steps(path: CompiledPath) -> list[tuple[int, Segment]]:
    """(i, segment) for every step i -> i+1 of the path, with the segment it belongs to."""
    steps = []
    for segment in path.segments:
        steps += [(i, segment) for i in range(segment.start, segment.end)]
    return steps


def crossing_steps(
    path: CompiledPath, crossings: tuple[Crossing, ...]
) -> list[tuple[int, Segment, Crossing]]:
    """The steps of the path that drive a crossing edge, in path order."""
    if not crossings:
        return []
    pairs = crossing_pairs(crossings)
    nodes = [w.node for w in path.waypoints]
    found = []
    for i, segment in path_steps(path):
        crossing = pairs.get((nodes[i], nodes[i + 1]))
        if crossing is not None:
            found.append((i, segment, crossing))
    return found


def wall_warnings(
    path: CompiledPath,
    graph: MotionGraph | None,
    crossings: tuple[Crossing, ...],
) -> list[Diagnostic]:
    """One W521 per (statement, crossing edge) the path drives. Its note names the first
    blocked cell in the direction the statement drives the edge, once per direction driven."""
    driven: dict[tuple[int, int, int, int], list[tuple[int, Segment]]] = {}
    for i, segment, crossing in crossing_steps(path, crossings):
        key = (segment.line, segment.column, crossing.start, crossing.end)
        driven.setdefault(key, []).append((i, segment))
    spans = _statement_spans(graph)
    by_edge = {(c.start, c.end): c for c in crossings}
    out = []
    for (line, column, start, end), steps in driven.items():
        crossing = by_edge[(start, end)]
        command = steps[0][1].command
        span = spans.get((line, column)) or Span(
            path.program, line, column, line, column + len(command)
        )
        cells = f"{crossing.cells} blocked cell{'s' if crossing.cells != 1 else ''}"
        notes = []
        # One note per direction, in the order the statement first drives it.
        for i in _first_step_each_way(path, steps):
            origin = path.waypoints[i].node
            x, y = (round(v, 6) + 0.0 for v in crossing.first_cell_from(origin))
            notes.append(
                f"the first blocked cell from node {origin} is at ({x:g}, {y:g}) in `{path.frame}`"
            )
        if len(steps) > 1:
            notes.append(f"this statement drives that edge {len(steps)} times")
        out.append(
            warning(
                "W521",
                f"`{command}` drives pose-graph edge {start} - {end} through an obstacle of the "
                "map",
                span,
                f"edge {start} - {end} crosses {cells}",
                notes=notes,
                help="the map and the pose graph may be misaligned (check `map_from_world` and "
                "the map's `origin`); to plan around such edges, set "
                "`drop_pose_edges_through_obstacles = true` in `[roadmap]`",
            )
        )
    return out


def _first_step_each_way(path: CompiledPath, steps: list[tuple[int, Segment]]) -> list[int]:
    """Of the steps over one edge, the first that leaves each of its two ends."""
    found: dict[int, int] = {}
    for i, _ in steps:
        found.setdefault(path.waypoints[i].node, i)
    return list(found.values())


def _statement_spans(graph: MotionGraph | None) -> dict[tuple[int, int], Span]:
    """Each command's span by where it starts: a segment knows only its line and column."""
    if graph is None:
        return {}
    return {(n.span.line, n.span.column): n.span for n in graph.nodes}
