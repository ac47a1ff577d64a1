"""`landmark show`: the panorama with a landmark's region coloured, outlined and labelled.

As in the paper, the region inside the box in I_i^k is mapped to the texture through the maps:
a texel belongs to it when camera i sees it inside the box. For panorama keyframes the box is
already in panorama pixels (scaled to the output width).
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from navlang.pano import camera as cam
from navlang.pano import sphere
from navlang.pano.labels import label_font
from navlang.world.model import Rig

Mask = npt.NDArray[np.bool_]
Image = npt.NDArray[Any]
Region = tuple[float, float, float, float]
TINT = (0, 200, 255)  # BGR amber: stands out on indoor greys, walls and sky alike
ALPHA = 0.45
LABEL_SIZE = 40  # px of the label's font on a 2048-wide panorama (scaled with the width)


def camera_region(rig: Rig, camera: int, bbox: Region, width: int) -> Mask:
    """Texels (width / 2, width) whose direction camera `camera` sees inside `bbox`."""
    chosen = rig.cameras[camera]
    points = sphere.grid_directions(width, width // 2) * rig.sphere_radius
    xy, valid = cam.project(chosen, points)
    x, y, w, h = bbox
    return np.asarray(
        valid
        & (xy[..., 0] >= x - 0.5)
        & (xy[..., 0] < x + w - 0.5)
        & (xy[..., 1] >= y - 0.5)
        & (xy[..., 1] < y + h - 0.5)
    )


def panorama_region(bbox: Region, source: tuple[int, int], width: int) -> Mask:
    """Texels (width / 2, width) inside a box given in pixels of a panorama image of
    `source` = (height, width); columns wrap at the seam."""
    source_height, source_width = source
    u, v = sphere.grid(width, width // 2)
    col, row = sphere.to_pixels(u[0], v[:, 0], source_width, source_height)
    x, y, w, h = bbox
    cols = np.mod(col - (x - 0.5), source_width) < w
    rows = (row >= y - 0.5) & (row < y + h - 0.5)
    return np.asarray(rows[:, np.newaxis] & cols[np.newaxis, :])


def _label_anchor(mask: Mask) -> tuple[int, int]:
    """Left end of the region's top row, read circularly so a region across the seam starts
    at its true left edge rather than at column 0."""
    columns = mask.any(axis=0)
    top = int(np.flatnonzero(mask.any(axis=1))[0])
    if columns.all():
        return 0, top
    starts = np.flatnonzero(columns & ~np.roll(columns, 1))
    return int(starts[0]), top


def highlight(panorama: Image, mask: Mask, text: str) -> Image:
    """A copy of the panorama with the region tinted, outlined and labelled."""
    out = panorama.copy()
    if not mask.any():
        return out
    tint = np.array(TINT, dtype=np.float64)
    region = out[mask].astype(np.float64)
    out[mask] = np.rint(region * (1 - ALPHA) + tint * ALPHA).astype(np.uint8)
    contours, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    cv2.drawContours(out, contours, -1, TINT, thickness=2)
    font, _ = label_font()
    size = max(14, round(LABEL_SIZE * panorama.shape[1] / 2048))
    height, width = out.shape[:2]
    # (x, y, w, h) of the inked box relative to the baseline origin; y is above it (< 0).
    _, rise, tw, th = cv2.getTextSize((width, height), text, (0, 0), font, size)
    left, top = _label_anchor(mask)
    left = max(0, min(left, width - tw - 4))
    y = top - 6 - (th + rise) if top - th - 6 >= 0 else top + 6 - rise
    cv2.rectangle(out, (left, y + rise - 2), (left + tw + 4, y + rise + th + 2), (0, 0, 0), -1)
    cv2.putText(out, text, (left + 2, y), TINT, font, size)
    return out
