"""Side-by-side lanes for path stretches that drive the same roadmap edge more than once.

The first traversal of an edge is drawn on the edge; later ones (a loop iteration, the way
back) are shifted sideways, alternately to either side of it and farther each time, so every
segment stays visible and the bundle stays centred on the edge (at most LANES wide, however
often a loop drives it). Offsets are in plane metres.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

from navlang.render.scene import Point

_MITER_LIMIT = 3.0
LANES = 5  # the edge and two either side; traversals beyond reuse them in turn


class Lanes:
    def __init__(self, spacing: float) -> None:
        self.spacing = spacing
        self._used: dict[tuple[int, int], int] = {}

    def offset(self, nodes: Sequence[int], points: Sequence[Point]) -> tuple[Point, ...]:
        """The polyline through `points` (at roadmap `nodes`), each edge moved to its next
        free lane; consecutive duplicates are dropped first."""
        kept_nodes: list[int] = []
        kept: list[Point] = []
        for node, point in zip(nodes, points, strict=True):
            if kept and math.dist(kept[-1], point) < 1e-9:
                continue
            kept_nodes.append(node)
            kept.append(point)
        if len(kept) < 2:
            return tuple(kept)
        shifts = []
        for a, b in itertools.pairwise(kept_nodes):
            key = (min(a, b), max(a, b))
            lane = self._used.get(key, 0) % LANES
            self._used[key] = lane + 1
            # lanes 0, 1, 2, 3, 4 ... sit at 0, +1, -1, +2, -2 ... spacings to the right of
            # the edge seen from its lower node id, whichever way this traversal drives it
            side = (lane + 1) // 2 * (1 if lane % 2 else -1)
            shifts.append(side * self.spacing * (1 if a < b else -1))
        return _shifted(kept, shifts)


def _shifted(points: list[Point], shifts: list[float]) -> tuple[Point, ...]:
    normals = []
    for (x0, y0), (x1, y1) in itertools.pairwise(points):
        length = math.hypot(x1 - x0, y1 - y0)
        normals.append(((y1 - y0) / length, -(x1 - x0) / length))  # right of travel
    out: list[Point] = []
    for i, (x, y) in enumerate(points):
        before = normals[i - 1] if i > 0 else None
        after = normals[i] if i < len(normals) else None
        d_before = shifts[i - 1] if i > 0 else 0.0
        d_after = shifts[i] if i < len(shifts) else 0.0
        if before is None or after is None:
            normal, d = (after or before), (d_after if before is None else d_before)
            assert normal is not None
            out.append((x + d * normal[0], y + d * normal[1]))
        elif d_before == d_after:
            out.append(_miter((x, y), before, after, d_before))
        else:
            out.append(
                (
                    x + (d_before * before[0] + d_after * after[0]) / 2,
                    y + (d_before * before[1] + d_after * after[1]) / 2,
                )
            )
    return tuple(out)


def _miter(point: Point, n0: Point, n1: Point, d: float) -> Point:
    """The corner of two lines shifted by `d` along unit normals n0, n1 (bevelled when the
    turn is so sharp that the corner would fly off)."""
    cos = n0[0] * n1[0] + n0[1] * n1[1]
    mx, my = n0[0] + n1[0], n0[1] + n1[1]
    if 1.0 + cos < 2.0 / (_MITER_LIMIT * _MITER_LIMIT):
        norm = math.hypot(mx, my) or 1.0
        return (point[0] + d * mx / norm, point[1] + d * my / norm)
    k = d / (1.0 + cos)
    return (point[0] + k * mx, point[1] + k * my)
