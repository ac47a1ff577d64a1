"""The plan's 2-D lidar map as a ROS map_server map (`map.yaml` + `map.pgm`, trinary).

A cell is occupied where a box the robot would run into (one reaching below `OBSTACLE_TOP` and
above the floor) overlaps it at all, free inside the plan's interior, unknown elsewhere.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from navlang.samples.plan import FloorPlan

RESOLUTION = 0.05
MARGIN = 1.0  # metres of unknown around the building
OBSTACLE_TOP = 1.0  # a box starting above this (a sign, a lintel) does not block the robot
OBSTACLE_BOTTOM = 0.05
OCCUPIED, FREE, UNKNOWN = 0, 254, 205  # ROS map_saver's trinary grey levels


def rasterise(plan: FloorPlan) -> tuple[npt.NDArray[np.uint8], tuple[float, float]]:
    """The grid with row 0 the *bottom* row (cell (0, 0) at the returned origin), grey levels
    as map_saver writes them."""
    xs = [v for b in plan.boxes for v in (b.x0, b.x1)]
    ys = [v for b in plan.boxes for v in (b.y0, b.y1)]
    ox = round(math.floor((min(xs) - MARGIN) / RESOLUTION) * RESOLUTION, 6)
    oy = round(math.floor((min(ys) - MARGIN) / RESOLUTION) * RESOLUTION, 6)
    cols = math.ceil((max(xs) + MARGIN - ox) / RESOLUTION)
    rows = math.ceil((max(ys) + MARGIN - oy) / RESOLUTION)
    grid = np.full((rows, cols), UNKNOWN, dtype=np.uint8)

    def cells(x0: float, y0: float, x1: float, y1: float) -> tuple[slice, slice]:
        """Every cell the rectangle overlaps (a thin sign or door still marks its cells)."""
        c0 = max(math.floor(round((x0 - ox) / RESOLUTION, 9)), 0)
        c1 = min(math.ceil(round((x1 - ox) / RESOLUTION, 9)), cols)
        r0 = max(math.floor(round((y0 - oy) / RESOLUTION, 9)), 0)
        r1 = min(math.ceil(round((y1 - oy) / RESOLUTION, 9)), rows)
        return slice(r0, r1), slice(c0, c1)

    grid[cells(*plan.interior)] = FREE
    for box in plan.boxes:
        if box.z0 < OBSTACLE_TOP and box.z1 > OBSTACLE_BOTTOM:
            grid[cells(box.x0, box.y0, box.x1, box.y1)] = OCCUPIED
    return grid, (ox, oy)


def pgm_bytes(grid: npt.NDArray[np.uint8]) -> bytes:
    """Binary PGM (P5), image row 0 at the top, so the grid is flipped."""
    rows, cols = grid.shape
    return f"P5\n{cols} {rows}\n255\n".encode("ascii") + np.flipud(grid).tobytes()


def map_yaml(image: str, origin: tuple[float, float]) -> str:
    return (
        f"image: {image}\n"
        "mode: trinary\n"
        f"resolution: {RESOLUTION}\n"
        f"origin: [{origin[0]}, {origin[1]}, 0.0]\n"
        "negate: 0\n"
        "occupied_thresh: 0.65\n"
        "free_thresh: 0.196\n"
    )
