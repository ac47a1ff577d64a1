"""Pose-graph edges that cross obstacles of the map, named one by one.

The collision check keeps pose-graph edges (the robot drove them) and only counts those whose
segment touches a blocked cell. A pose graph misaligned with its map, or a map that changed
since, makes such edges common, and a path over one drives through a wall. This module names
each: its two vertex ids, the first blocked cell the segment meets going either way, and how
many blocked cells it touches — for the roadmap report, the compiler's
warning per path step, the route export's edge metadata and the picture.

The same blocked cells and the same supercover as the collision check (`collision.py`), so an
edge is listed here exactly when the check counted it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from navlang.roadmap.collision import Obstacles, cells_touched, obstacles, segments_blocked
from navlang.world.ids import rows_of
from navlang.world.model import World


@dataclass(frozen=True)
class Crossing:
    """`start` < `end` are vertex ids; `cell` the frame (x, y) of the centre of the first
    blocked cell met from `start`, `cell_from_end` of the first met from `end` (a path may
    drive the edge either way); `cells` how many blocked cells the segment touches."""

    start: int
    end: int
    cell: tuple[float, float]
    cells: int
    cell_from_end: tuple[float, float]

    def first_cell_from(self, node: int) -> tuple[float, float]:
        """The first blocked cell driving the edge away from vertex `node` (one of its ends)."""
        return self.cell if node == self.start else self.cell_from_end


# Worlds are loaded once per process and never change, so each one's answer is kept (a few).
_KEPT = 8
_CACHE: dict[int, tuple[World, tuple[Crossing, ...]]] = {}


def pose_graph_crossings(world: World) -> tuple[Crossing, ...]:
    """Every distinct pose-graph edge of `world` through a blocked cell, ordered by vertex
    ids; none without a map or with the collision check off."""
    kept = _CACHE.get(id(world))
    if kept is not None and kept[0] is world:
        return kept[1]
    found = _crossings(world)
    while len(_CACHE) >= _KEPT:
        del _CACHE[next(iter(_CACHE))]
    _CACHE[id(world)] = (world, found)
    return found


def _crossings(world: World) -> tuple[Crossing, ...]:
    params = world.config.roadmap
    if world.map is None or not params.collision_check:
        return ()
    graph = world.posegraph
    ids = np.asarray(graph.ids, dtype=np.int64)
    pairs = np.asarray(graph.edges, dtype=np.int64).reshape(-1, 2)
    if pairs.shape[0] == 0:
        return ()
    index, known = rows_of(ids, pairs)
    index = index[known.all(axis=1)]
    a, b = index.min(axis=1), index.max(axis=1)
    keep = a != b
    unique = np.unique(np.stack([a[keep], b[keep]], axis=1), axis=0)
    if unique.shape[0] == 0:
        return ()
    points = np.asarray(graph.positions, dtype=np.float64)
    obs = obstacles(world.map, params)
    hit = segments_blocked(obs, points[unique[:, 0]], points[unique[:, 1]])
    found = []
    for i, j in unique[hit].tolist():
        if ids[i] > ids[j]:  # walk from the smaller vertex id
            i, j = j, i
        first, last, count = _first_blocked(obs, points[i], points[j])
        found.append(Crossing(int(ids[i]), int(ids[j]), first, count, last))
    # Ordered by vertex id, whatever the file's row order, so outputs are stable.
    return tuple(sorted(found, key=lambda c: (c.start, c.end)))


def _first_blocked(
    obs: Obstacles, a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]
) -> tuple[tuple[float, float], tuple[float, float], int]:
    """The centres of the first blocked cell the segment a→b touches from a and from b, and how
    many it touches (over the map and its one-cell margin: beyond lie only unknown cells)."""
    from navlang.world.occupancy import cell_to_world

    rows, cols = obs.shape
    touched = sorted(cells_touched(obs, a, b, clip=True))
    blocked = [
        (r, c)
        for r, c in touched
        if (obs.blocked[r, c] if 0 <= r < rows and 0 <= c < cols else obs.outside_blocked)
    ]
    if not blocked:
        # Only with `unknown_is_obstacle`: the segment lies wholly off the map, where every
        # cell is unknown; each end is the first place it is blocked from there.
        return (float(a[0]), float(a[1])), (float(b[0]), float(b[1])), 0
    centres = cell_to_world(
        obs.occupancy, np.array([r for r, _ in blocked]), np.array([c for _, c in blocked])
    )
    along = (centres - a[:2]) @ (b[:2] - a[:2])
    (x, y), (u, v) = centres[int(np.argmin(along))], centres[int(np.argmax(along))]
    return (float(x), float(y)), (float(u), float(v)), len(blocked)


def crossing_pairs(crossings: tuple[Crossing, ...]) -> dict[tuple[int, int], Crossing]:
    """Crossings by their vertex-id pair, in both orders (for look-ups along a path)."""
    out: dict[tuple[int, int], Crossing] = {}
    for c in crossings:
        out[(c.start, c.end)] = c
        out[(c.end, c.start)] = c
    return out
