"""Remap tables: for a grid of viewing directions, where each camera of the rig sees each one.

These are the paper's maps m_i^x(u, v), m_i^y(u, v), so that T(u, v) = I_i(m_i^x, m_i^y). They
depend only on the rig and the grid, so they are computed once and reused for every keyframe
(`panorama_maps` keeps the last few) and applied with cv2.remap.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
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


Rows = Callable[[int, int], npt.NDArray[np.float64]]
BAND_TEXELS = 1 << 20


def build_maps(rig: Rig, directions: npt.NDArray[np.float64]) -> RigMaps:
    """Tables for unit directions (height, width, 3) in reference-camera coordinates."""
    height, width = directions.shape[:2]
    return _build(rig, height, width, lambda r0, r1: directions[r0:r1])


def _build(rig: Rig, height: int, width: int, rows: Rows) -> RigMaps:
    """Tables over a grid whose directions `rows(r0, r1)` gives band by band, so large
    panoramas never hold every texel's temporaries at once."""
    best = np.full(height * width, np.inf, dtype=np.float32)
    owner = np.full(height * width, -1, dtype=np.int16)
    found: list[tuple[list[Index], list[npt.NDArray[np.float64]]]] = [([], []) for _ in rig.cameras]
    band = max(1, BAND_TEXELS // width)
    for r0 in range(0, height, band):
        flat = rows(r0, min(height, r0 + band)).reshape(-1, 3)
        offset = r0 * width
        for index, camera in enumerate(rig.cameras):
            # Only directions inside the camera's cone can land in its image: projecting
            # just those makes the tables several times cheaper for a ring of cameras.
            cone = cam.field_cosine(camera, rig.sphere_radius)
            near = np.flatnonzero(flat @ cam.axis(camera) >= cone)
            pixels, valid = cam.project(camera, flat[near] * rig.sphere_radius)
            seen = valid & cam.inside(camera, pixels)
            texels, pixels = near[seen] + offset, pixels[seen]
            fx, fy, cx, cy = camera.K
            score = ((pixels[:, 0] - cx) / fx) ** 2 + ((pixels[:, 1] - cy) / fy) ** 2
            better = score < best[texels]
            best[texels[better]] = score[better]
            owner[texels[better]] = index
            found[index][0].append(texels)
            found[index][1].append(pixels)
    views: list[CameraView | None] = []
    for camera, (texel_parts, pixel_parts) in zip(rig.cameras, found, strict=True):
        texels = np.concatenate(texel_parts)
        views.append(
            _view(camera, texels, np.concatenate(pixel_parts), width) if texels.size else None
        )
    return RigMaps(shape=(height, width), owner=owner.reshape(height, width), views=tuple(views))


def _view(camera: Camera, texels: Index, pixels: npt.NDArray[np.float64], width: int) -> CameraView:
    row_of, col_of = np.divmod(texels, width)
    rows, row_at = _compact(row_of, int(row_of.max()) + 1)
    cols, col_at = _compact(col_of, width)
    at = (row_at, col_at)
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


def _compact(values: Index, size: int) -> tuple[Index, Index]:
    """The distinct values (sorted) and each value's position among them, in linear time."""
    present = np.zeros(size, dtype=bool)
    present[values] = True
    position = np.cumsum(present) - 1
    return np.flatnonzero(present), position[values]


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
    u, v = sphere.grid(width, width // 2)
    maps = _build(
        rig, width // 2, width, lambda r0, r1: sphere.directions(*np.broadcast_arrays(u, v[r0:r1]))
    )
    _CACHE[key] = (rig, maps)
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return maps
