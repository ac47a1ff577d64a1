"""Remap tables: for a grid of viewing directions, where each camera of the rig sees each one.

These are the paper's maps m_i^x(u, v), m_i^y(u, v), so that T(u, v) = I_i(m_i^x, m_i^y). They
depend only on the rig and the grid, so they are computed once and reused for every keyframe
(`panorama_maps` keeps the last few) and applied with cv2.remap.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from navlang.pano import camera as cam
from navlang.pano import sphere
from navlang.world.model import Camera, Rig

F32 = npt.NDArray[np.float32]
Index = npt.NDArray[np.intp]


@dataclass(frozen=True, eq=False)
class CameraView:
    """Where one camera sees the grid, kept only over the rows and columns it covers.
    `map_x`, `map_y` are pixel coordinates in its image (−1 where it does not see the texel,
    clamped to the image where it does, so bilinear sampling never reads past the border);
    `border` is the distance in pixels to the nearest image edge (0 where unseen), the
    feathering weight."""

    rows: Index
    cols: Index
    map_x: F32
    map_y: F32
    border: F32


@dataclass(frozen=True, eq=False)
class RigMaps:
    """`owner` (height, width) is the camera each texel takes (−1: none sees it): the one
    that sees it nearest its principal point, measured in normalised image units (the
    tangent of the angle off its axis), ties to the lower camera index."""

    shape: tuple[int, int]
    owner: npt.NDArray[np.int16]
    views: tuple[CameraView | None, ...]


def build_maps(rig: Rig, directions: npt.NDArray[np.float64]) -> RigMaps:
    """Tables for unit directions (height, width, 3) in reference-camera coordinates."""
    height, width = directions.shape[:2]
    flat = directions.reshape(-1, 3)
    best = np.full(height * width, np.inf)
    owner = np.full(height * width, -1, dtype=np.int16)
    views: list[CameraView | None] = []
    for index, camera in enumerate(rig.cameras):
        # Only directions inside the camera's cone can land in its image: projecting just
        # those makes the tables several times cheaper for a ring of cameras.
        near = np.flatnonzero(
            flat @ cam.axis(camera) >= cam.field_cosine(camera, rig.sphere_radius)
        )
        pixels, valid = cam.project(camera, flat[near] * rig.sphere_radius)
        seen = valid & cam.inside(camera, pixels)
        texels, pixels = near[seen], pixels[seen]
        if not texels.size:
            views.append(None)
            continue
        fx, fy, cx, cy = camera.K
        score = ((pixels[:, 0] - cx) / fx) ** 2 + ((pixels[:, 1] - cy) / fy) ** 2
        better = score < best[texels]
        best[texels[better]] = score[better]
        owner[texels[better]] = index
        views.append(_view(camera, texels, pixels, width))
    return RigMaps(shape=(height, width), owner=owner.reshape(height, width), views=tuple(views))


def _view(camera: Camera, texels: Index, pixels: npt.NDArray[np.float64], width: int) -> CameraView:
    row_of, col_of = np.divmod(texels, width)
    rows, cols = np.unique(row_of), np.unique(col_of)
    at = (np.searchsorted(rows, row_of), np.searchsorted(cols, col_of))
    x = np.clip(pixels[:, 0], 0.0, camera.width - 1.0)
    y = np.clip(pixels[:, 1], 0.0, camera.height - 1.0)
    edge = np.minimum(
        np.minimum(x + 0.5, camera.width - 0.5 - x), np.minimum(y + 0.5, camera.height - 0.5 - y)
    )
    map_x = np.full((rows.size, cols.size), -1.0, dtype=np.float32)
    map_y = np.full((rows.size, cols.size), -1.0, dtype=np.float32)
    border = np.zeros((rows.size, cols.size), dtype=np.float32)
    map_x[at], map_y[at], border[at] = x, y, edge
    return CameraView(rows=rows, cols=cols, map_x=map_x, map_y=map_y, border=border)


_CACHE: OrderedDict[tuple[int, int], tuple[Rig, RigMaps]] = OrderedDict()
_CACHE_SIZE = 4


def panorama_maps(rig: Rig, width: int) -> RigMaps:
    """Tables of the equirectangular panorama `width` × `width / 2` for this rig, computed
    once per (rig, width) in a process. The cache holds the rig itself, so an id is never
    reused for another rig while its entry lives."""
    key = (id(rig), width)
    hit = _CACHE.get(key)
    if hit is not None:
        _CACHE.move_to_end(key)
        return hit[1]
    maps = build_maps(rig, sphere.grid_directions(width, width // 2))
    _CACHE[key] = (rig, maps)
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return maps
