"""The time model (docs/language.md: Time): how long each stretch of the path takes.

A move along a roadmap edge takes its length divided by `[robot] speed`; each change of heading
at a waypoint takes |angle| / `[robot] turn_rate`, where the heading is the last non-zero move
projected on the plane perpendicular to `up` (as for turns) and the first move of the path
turns from nothing. A turn is charged to the move that leaves the waypoint, so it belongs to
the segment that starts there. `wait` and `do` add their own durations where the robot stands.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from navlang.compile.turns import MIN_MOVE
from navlang.world.settings import RobotParams

FloatArray = npt.NDArray[np.float64]


def turn_angles(positions: FloatArray, up: Sequence[float]) -> FloatArray:
    """|heading change| in degrees before each move i (waypoint i -> i + 1); 0 for a move
    without direction and for the first move with one."""
    moves = np.diff(np.asarray(positions, dtype=np.float64), axis=0)
    if moves.shape[0] == 0:
        return np.zeros(0)
    axis = np.asarray(up, dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    flat = moves - np.outer(moves @ axis, axis)
    moving = np.linalg.norm(flat, axis=1) > MIN_MOVE
    # The heading before move i is the last moving move before it (forward fill).
    index = np.where(moving, np.arange(len(flat)), -1)
    last = np.maximum.accumulate(index)
    before = np.concatenate([[-1], last[:-1]])
    has_turn = moving & (before >= 0)
    previous = flat[np.maximum(before, 0)]
    cross = np.cross(previous, flat) @ axis
    dot = np.einsum("ij,ij->i", previous, flat)
    angles = np.degrees(np.abs(np.arctan2(cross, dot)))
    return np.where(has_turn, angles, 0.0)


def segment_durations(
    positions: FloatArray,
    up: Sequence[float],
    spans: Sequence[tuple[int, int, float]],
    robot: RobotParams,
) -> list[float]:
    """Seconds of each segment given as (first waypoint, last waypoint, length in metres)."""
    turns = turn_angles(positions, up) / robot.turn_rate
    # Prefix sums make each segment's share of the turns one subtraction.
    summed = np.concatenate([[0.0], np.cumsum(turns)])
    return [
        length / robot.speed + float(summed[end] - summed[start]) for start, end, length in spans
    ]
