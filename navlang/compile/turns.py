"""The geometry of `left at` / `right at`: the robot's heading and the angle of each exit.

Angles are measured in the plane perpendicular to the world's up vector, counter-clockwise
about it (DECISIONS: the heading is the last non-zero displacement of the path; neighbours at
zero distance are on neither side).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from navlang.roadmap.model import Roadmap

Vector = npt.NDArray[np.float64]

# Displacements shorter than this (metres, after projection) have no direction.
MIN_MOVE = 1e-9


def unit(v: Sequence[float]) -> Vector:
    arr = np.asarray(v, dtype=np.float64)
    return arr / float(np.linalg.norm(arr))


def project(v: Vector, up: Vector) -> Vector:
    """`v` without its component along the unit vector `up`."""
    return v - float(np.dot(v, up)) * up


def heading(roadmap: Roadmap, nodes: Sequence[int], up: Vector) -> Vector | None:
    """The last non-zero (projected) displacement along the path `nodes`."""
    positions = roadmap.positions
    for i in range(len(nodes) - 1, 0, -1):
        move = project(positions[nodes[i]] - positions[nodes[i - 1]], up)
        if float(np.linalg.norm(move)) > MIN_MOVE:
            return move
    return None


def exits(
    roadmap: Roadmap, at: int, direction: Vector, up: Vector
) -> list[tuple[int, float | None]]:
    """Each neighbour of `at` with its turn angle in degrees (None at zero distance)."""
    positions = roadmap.positions
    return [
        (int(n), turn_angle(direction, project(positions[n] - positions[at], up), up))
        for n in roadmap.neighbours(at).tolist()
    ]


def turn_angle(direction: Vector, move: Vector, up: Vector) -> float | None:
    """Signed angle from `direction` to `move`, counter-clockwise about `up`, in degrees."""
    if float(np.linalg.norm(move)) <= MIN_MOVE:
        return None
    h = [float(x) for x in direction]
    m = [float(x) for x in move]
    u = [float(x) for x in up]
    cross = (h[1] * m[2] - h[2] * m[1], h[2] * m[0] - h[0] * m[2], h[0] * m[1] - h[1] * m[0])
    sin = cross[0] * u[0] + cross[1] * u[1] + cross[2] * u[2]
    cos = h[0] * m[0] + h[1] * m[1] + h[2] * m[2]
    return math.degrees(math.atan2(sin, cos))


def on_side(angle: float, lo: float, hi: float, *, left: bool) -> bool:
    return lo <= angle <= hi if left else -hi <= angle <= -lo


def side(angle: float, lo: float, hi: float) -> str:
    if on_side(angle, lo, hi, left=True):
        return "left"
    if on_side(angle, lo, hi, left=False):
        return "right"
    return "ahead" if abs(angle) < lo else "behind"
