"""Floor plans of the sample worlds: solid axis-aligned boxes, the robot's drive, landmarks.

Everything in a plan is a vertical prism with a rectangular footprint ([x0, x1] × [y0, y1],
heights [z0, z1], metres, world up = +z): walls, doors, pillars, signs, ramp steps. Boxes keep
the ray caster, the occupancy rasteriser and the tests exact and simple.
"""

from __future__ import annotations

from dataclasses import dataclass

# Structure materials; every landmark's boxes use the landmark's own name as material, so each
# landmark has a colour no other surface has (see `raycast.MATERIALS`).
WALL = "wall"
CONCRETE = "concrete"
CURB = "curb"


@dataclass(frozen=True)
class Box:
    x0: float
    y0: float
    x1: float
    y1: float
    z0: float
    z1: float
    material: str


@dataclass(frozen=True)
class Leg:
    """Drive in a straight line to (x, y), placing `segments` evenly spaced keyposes on the way
    (the last one at the end point)."""

    x: float
    y: float
    segments: int


@dataclass(frozen=True)
class LandmarkSpec:
    """A landmark: its name (also its material), label, and the point its keyframe is nearest
    to; the keyframe's keypose is the landmark's roadmap node."""

    name: str
    label: str
    near: tuple[float, float]


@dataclass(frozen=True)
class FloorPlan:
    """`start` and `heading` (radians, counter-clockwise from +x) begin the drive along
    `legs`. `closure_radius`: keyposes this close but far apart in the drive get a loop
    closure. `interior` is the footprint a lidar would have mapped (free unless occupied)."""

    name: str
    boxes: tuple[Box, ...]
    start: tuple[float, float]
    legs: tuple[Leg, ...]
    landmarks: tuple[LandmarkSpec, ...]
    interior: tuple[float, float, float, float]
    ceiling: float
    camera_height: float
    closure_radius: float
    loop_closures_min_gap: int


def wall(
    x0: float,
    y0: float,
    x1: float,
    y1: float,
    thickness: float,
    height: float,
    gaps: tuple[tuple[float, float], ...] = (),
    material: str = WALL,
) -> list[Box]:
    """An axis-aligned wall from (x0, y0) to (x1, y1), centred on that line, with openings
    `gaps` given as (from, to) along its length axis."""
    horizontal = y0 == y1
    start, end = (min(x0, x1), max(x0, x1)) if horizontal else (min(y0, y1), max(y0, y1))
    half = thickness / 2
    pieces: list[tuple[float, float]] = []
    cursor = start
    for gap_start, gap_end in sorted(gaps):
        if gap_start > cursor:
            pieces.append((cursor, gap_start))
        cursor = max(cursor, gap_end)
    if cursor < end:
        pieces.append((cursor, end))
    if horizontal:
        return [Box(a, y0 - half, b, y0 + half, 0.0, height, material) for a, b in pieces]
    return [Box(x0 - half, a, x0 + half, b, 0.0, height, material) for a, b in pieces]
