"""From frame coordinates to the picture plane: the plane perpendicular to `up`, seen from above.

With a map, `up` is +z (the world loader insists), so the plane is the frame's xy and the map's
cells land where the map's own transforms put them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from navlang.render import palette
from navlang.render.scene import Raster
from navlang.world.model import OccupancyMap
from navlang.world.occupancy import cell_to_world

Array = npt.NDArray[np.float64]

FREE, OCCUPIED, UNKNOWN = 0, 1, 2
OCCUPIED_FROM = 100  # as the collision check: what is drawn as an obstacle blocks


@dataclass(frozen=True, eq=False)
class Plane:
    """`axes` (2, 3): the picture's right and up-the-page directions in frame coordinates,
    orthonormal, with right x page-up = up (seen from above, never mirrored)."""

    axes: Array

    @classmethod
    def facing(cls, up: tuple[float, float, float]) -> Plane:
        normal = np.asarray(up, dtype=np.float64)
        normal = normal / np.linalg.norm(normal)
        # The frame axis closest to the plane becomes "right" (x for the usual z-up world).
        axis = np.eye(3)[int(np.argmin(np.abs(normal)))]
        right = axis - axis.dot(normal) * normal
        right /= np.linalg.norm(right)
        page_up = np.cross(normal, right)
        return cls(np.vstack([right, page_up]))

    def project(self, points: npt.ArrayLike) -> Array:
        """(n, 3) frame points -> (n, 2) plane metres."""
        return np.asarray(points, dtype=np.float64).reshape(-1, 3) @ self.axes.T

    def project_xy(self, points: npt.ArrayLike) -> Array:
        """(n, 2) map-frame points on the floor (z = 0) -> (n, 2) plane metres."""
        xy = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        return self.project(np.column_stack([xy, np.zeros(len(xy))]))


def cell_affine(occupancy: OccupancyMap, plane: Plane) -> Array:
    """(2, 3) matrix from (col, row, 1) to the plane point of that cell's centre, taken from
    the map's own `cell_to_world` (origin, resolution, yaw) evaluated at three cells."""
    centres = plane.project_xy(cell_to_world(occupancy, np.array([0, 0, 1]), np.array([0, 1, 0])))
    origin, along_col, along_row = centres[0], centres[1] - centres[0], centres[2] - centres[0]
    return np.column_stack([along_col, along_row, origin])


def map_raster(occupancy: OccupancyMap, plane: Plane, scale: float) -> Raster:
    """Obstacles and unknown cells; free cells are transparent so the grid shows through.
    Where a cell would be under a pixel wide at `scale` (pixels per metre), blocks of cells
    are merged first, an obstacle anywhere in a block winning, so thin walls stay visible."""
    grid = np.asarray(occupancy.grid)
    classes = np.full(grid.shape, FREE, dtype=np.uint8)
    classes[grid >= OCCUPIED_FROM] = OCCUPIED
    classes[grid < 0] = UNKNOWN
    a = cell_affine(occupancy, plane)
    block = max(1, math.ceil(1.0 / (occupancy.resolution * scale) - 1e-9))
    if block > 1:
        classes = _merge_blocks(classes, block)
        offset = (block - 1) / 2.0
        a = a @ np.array([[block, 0.0, offset], [0.0, block, offset], [0.0, 0.0, 1.0]])
    affine = (
        (float(a[0, 0]), float(a[0, 1]), float(a[0, 2])),
        (float(a[1, 0]), float(a[1, 1]), float(a[1, 2])),
    )
    return Raster(classes, (None, palette.OCCUPIED, palette.UNKNOWN), affine)


def _merge_blocks(classes: npt.NDArray[np.uint8], block: int) -> npt.NDArray[np.uint8]:
    """One cell per block x block cells: occupied if any is, else free if any is, else unknown
    (the grid is padded with unknown cells to whole blocks)."""
    rows, cols = classes.shape
    padded = np.full((-(-rows // block) * block, -(-cols // block) * block), UNKNOWN, np.uint8)
    padded[:rows, :cols] = classes
    blocks = padded.reshape(padded.shape[0] // block, block, padded.shape[1] // block, block)
    merged = np.full((blocks.shape[0], blocks.shape[2]), UNKNOWN, dtype=np.uint8)
    merged[(blocks == FREE).any(axis=(1, 3))] = FREE
    merged[(blocks == OCCUPIED).any(axis=(1, 3))] = OCCUPIED
    return merged


def known_extent(occupancy: OccupancyMap, plane: Plane) -> Array | None:
    """Plane corners (4, 2) of the bounding box of the map's known cells (None if all
    unknown), so a big mostly-unknown map does not shrink the picture."""
    grid = np.asarray(occupancy.grid)
    rows = np.flatnonzero((grid >= 0).any(axis=1))
    cols = np.flatnonzero((grid >= 0).any(axis=0))
    if rows.size == 0:
        return None
    r0, r1, c0, c1 = rows[0] - 0.5, rows[-1] + 0.5, cols[0] - 0.5, cols[-1] + 0.5
    corners = np.array([[c0, r0, 1.0], [c1, r0, 1.0], [c1, r1, 1.0], [c0, r1, 1.0]])
    return corners @ cell_affine(occupancy, plane).T
