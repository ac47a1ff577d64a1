"""The roadmap as files: a Nav2 Route Server graph (GeoJSON) and Graphviz DOT.

Nav2 route graph (DECISIONS: Positions, spans, ids), for nav2_route's GeoJSON graph loader: a
FeatureCollection with the `crs` member of Nav2's sample graphs. One Point feature per node
with `id` (the pose graph's vertex id), `frame`, `metadata.vertex` (the id again, where route
tools look for data) and, on landmark nodes, `name` and `metadata.landmark`/`landmarks`. One
LineString feature per edge *direction* with `id`, `startid`, `endid`, `cost` (the planar
length between the two written points, as the route server's distance scorer measures it),
`metadata.kind` (`pose-graph` or `added`) and `metadata.collision` (`free`, `blocked` for a
pose-graph edge through an obstacle, `unchecked`). Nodes and edges share one id space: edges
are numbered from max(node id) + 1 in CSR order (by start node, then end node). Coordinates
are x, y in the map plane (`navlang.world.plane`). Nav2 reads ids as unsigned 32-bit
integers, so every id must fit in 0..2^32-1.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from navlang.diagnostics import DiagnosticError, error
from navlang.roadmap.crossings import Crossing
from navlang.roadmap.model import EDGE_KINDS, Roadmap
from navlang.source import Span
from navlang.world.plane import GEOJSON_CRS

NAV2_MAX_ID = 2**32 - 1
# Beyond this DOT is unreadable and Graphviz takes minutes; GeoJSON has no such limit.
DOT_MAX_NODES = 5000
# Graphviz positions are in points: 72 points per metre draws 1 m as 1 inch.
_POINTS_PER_METRE = 72.0


def _number(value: float) -> str:
    """Shortest round-trip decimal, and never `-0` (which JSON readers handle differently)."""
    return repr(float(value) + 0.0)


def _numbers(values: npt.NDArray[np.float64]) -> list[Any]:
    """`_number` of every element (rows of a 2-D array become lists)."""
    cleaned: list[Any] = (values + 0.0).tolist()
    if values.ndim == 1:
        return [repr(v) for v in cleaned]
    return [[repr(v) for v in row] for row in cleaned]


def nav2_geojson(
    roadmap: Roadmap,
    frame: str,
    *,
    landmarks: Mapping[int, Sequence[str]] | None = None,
    crossings: Sequence[Crossing] = (),
    checked: bool = False,
    ids_from: Span | None = None,
) -> str:
    """The Nav2 route graph text; DiagnosticError when ids do not fit Nav2's range (E403) or
    there is no edge (E404), which Nav2's loader refuses.
    `landmarks` names the landmarks on each vertex id (in landmark-file order); `crossings`
    are the pose-graph edges through obstacles; `checked` says the collision check ran;
    `ids_from` is where the world names the pose graph the ids come from (E403 points there)."""
    ids = roadmap.ids
    first_edge = int(ids.max()) + 1 if ids.size else 0
    last_id = first_edge + roadmap.indices.shape[0] - 1
    if ids.size and (int(ids.min()) < 0 or last_id > NAV2_MAX_ID):
        raise DiagnosticError(
            [
                error(
                    "E403",
                    "the roadmap cannot be a Nav2 route graph: its ids do not fit 0..4294967295",
                    ids_from,
                    "the vertex ids come from this pose graph",
                    notes=[
                        f"vertex ids run from {int(ids.min())} to {int(ids.max())}; edge ids "
                        f"would run from {first_edge} to {last_id}"
                    ],
                )
            ]
        )
    if roadmap.indices.shape[0] == 0:
        # Nav2's GeoJsonGraphFileLoader refuses a graph without nodes or edges as malformed.
        raise DiagnosticError(
            [
                error(
                    "E404",
                    "the roadmap has no edges, and a Nav2 route graph needs at least one",
                    ids_from,
                    f"this pose graph gives {ids.size} node{'s' if ids.size != 1 else ''} "
                    "and no edge",
                    help="a larger `radius` or `k` in `[roadmap]` adds nearest-neighbour edges",
                )
            ]
        )
    frame_text = json.dumps(frame)
    # Each node's coordinate pair is formatted once and reused by every edge touching it.
    points = [f"[{x}, {y}]" for x, y in _numbers(roadmap.positions[:, :2])]
    names = [str(v) for v in ids.tolist()]
    named = landmarks or {}
    features = [
        f'{{"type": "Feature", "geometry": {{"type": "Point", "coordinates": {point}}}, '
        f'"properties": {{"id": {name}, "frame": {frame_text}{_landmark(named.get(int(name)))}, '
        f'"metadata": {{"vertex": {name}{_landmarks(named.get(int(name)))}}}}}}}'
        for name, point in zip(names, points, strict=True)
    ]
    kinds = [json.dumps(EDGE_KINDS[k]) for k in range(len(EDGE_KINDS))]
    # The route server scores an edge by the planar distance between its end nodes; a cost
    # from the 3-D weight would disagree with the drawn length wherever heights differ.
    xy = roadmap.positions[:, :2]
    costs = _numbers(np.hypot(*(xy[roadmap.indices] - xy[roadmap.rows]).T))
    blocked = {(c.start, c.end) for c in crossings} | {(c.end, c.start) for c in crossings}
    unblocked = '"free"' if checked else '"unchecked"'
    features += [
        f'{{"type": "Feature", "geometry": {{"type": "LineString", "coordinates": '
        f'[{points[a]}, {points[b]}]}}, "properties": {{"id": {edge}, "startid": {names[a]}, '
        f'"endid": {names[b]}, "cost": {cost}, "metadata": {{"kind": {kinds[kind]}, '
        f'"collision": {_collision(blocked, int(names[a]), int(names[b]), unblocked)}}}}}}}'
        for edge, a, b, cost, kind in zip(
            range(first_edge, first_edge + len(costs)),
            roadmap.rows.tolist(),
            roadmap.indices.tolist(),
            costs,
            roadmap.kinds.tolist(),
            strict=True,
        )
    ]
    head = (
        f'{{"type": "FeatureCollection", "name": "navlang roadmap", '
        f'"crs": {json.dumps(GEOJSON_CRS)}, "features": [\n'
    )
    return head + ",\n".join(features) + "\n]}\n"


def _landmark(names: Sequence[str] | None) -> str:
    """`, "name": ...` on a landmark node: the first of its landmarks, as route tools show it."""
    return f', "name": {json.dumps(names[0], ensure_ascii=False)}' if names else ""


def _landmarks(names: Sequence[str] | None) -> str:
    if not names:
        return ""
    shown = json.dumps(list(names), ensure_ascii=False)
    return f', "landmark": {json.dumps(names[0], ensure_ascii=False)}, "landmarks": {shown}'


def _collision(blocked: set[tuple[int, int]], a: int, b: int, unblocked: str) -> str:
    """What the collision check judged: `blocked` (a pose-graph edge through an obstacle, kept
    because the robot drove it), `free`, or `unchecked` (no map, or the check is off)."""
    return '"blocked"' if (a, b) in blocked else unblocked


def dot(roadmap: Roadmap) -> str:
    """Undirected DOT with node positions (for `neato -n`), edge lengths and kinds; added
    edges dashed. UsageError-worthy sizes are refused by the caller (`DOT_MAX_NODES`)."""
    ids = roadmap.ids.tolist()
    lines = ["graph roadmap {", "  node [shape=point];"]
    scaled = (roadmap.positions[:, :2] * _POINTS_PER_METRE).tolist()
    for vid, (x, y) in zip(ids, scaled, strict=True):
        lines.append(f'  {vid} [pos="{_number(x)},{_number(y)}!"];')
    a, b, kinds = roadmap.edge_arrays()
    upper = roadmap.rows < roadmap.indices
    for i, j, kind, w in zip(
        a.tolist(), b.tolist(), kinds.tolist(), roadmap.weights[upper].tolist(), strict=True
    ):
        style = ', style="dashed"' if EDGE_KINDS[kind] == "added" else ""
        lines.append(
            f'  {ids[i]} -- {ids[j]} [kind="{EDGE_KINDS[kind]}", length={_number(w)}{style}];'
        )
    lines.append("}")
    return "\n".join(lines) + "\n"


def too_big_for_dot(roadmap: Roadmap) -> bool:
    return roadmap.node_count > DOT_MAX_NODES
