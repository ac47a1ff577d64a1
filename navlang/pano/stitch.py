"""Images through remap tables: the panorama T^k(u, v) or any other view of one keyframe.

Each texel takes the camera that owns it in the tables (nearest its principal point), or with
`blend` a feathered mean of every camera that sees it, weighted by the distance to that
camera's image border so seams fade out. Texels no camera sees stay black.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from navlang.pano.maps import RigMaps

Image = npt.NDArray[Any]


def _remap(image: Image, map_x: npt.NDArray[np.float32], map_y: npt.NDArray[np.float32]) -> Image:
    # Seen texels are clamped inside the image, unseen ones are at −1 and read the constant
    # border (black); interpolation never mixes the two because of the clamping.
    out: Image = cv2.remap(
        image, map_x, map_y, interpolation=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT
    )
    return out


def _blank(maps: RigMaps, images: Sequence[Image]) -> Image:
    first = images[0]
    return np.zeros((*maps.shape, *first.shape[2:]), dtype=first.dtype)


def sample(maps: RigMaps, images: Sequence[Image], *, blend: bool = False) -> Image:
    """The image of these tables from the rig's camera images (same order as the rig)."""
    if blend:
        return _feathered(maps, images)
    out = _blank(maps, images)
    for index, (view, image) in enumerate(zip(maps.views, images, strict=True)):
        if view is None:
            continue
        sub = np.ix_(view.rows, view.cols)
        mine = maps.owner[sub] == index
        if not mine.any():
            continue
        region = out[sub]
        region[mine] = _remap(image, view.map_x, view.map_y)[mine]
        out[sub] = region
    return out


def _feathered(maps: RigMaps, images: Sequence[Image]) -> Image:
    first = images[0]
    channels = first.shape[2:]
    total = np.zeros((*maps.shape, *channels), dtype=np.float64)
    weight = np.zeros(maps.shape, dtype=np.float64)
    for view, image in zip(maps.views, images, strict=True):
        if view is None:
            continue
        sub = np.ix_(view.rows, view.cols)
        w = view.border.astype(np.float64)
        sampled = _remap(image, view.map_x, view.map_y).astype(np.float64)
        total[sub] += sampled * (w.reshape(*w.shape, *([1] * len(channels))))
        weight[sub] += w
    covered = weight > 0
    scale = np.divide(1.0, weight, out=np.zeros_like(weight), where=covered)
    mean = total * scale.reshape(*scale.shape, *([1] * len(channels)))
    if np.issubdtype(first.dtype, np.integer):
        info = np.iinfo(first.dtype.type)
        return np.clip(np.rint(mean), info.min, info.max).astype(first.dtype)
    return mean.astype(first.dtype)
