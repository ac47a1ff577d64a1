"""Local image features for finding a landmark in other keyframes: SIFT keypoints and
descriptors, and the colour around each keypoint.

SIFT runs on the HSV value channel (the largest of B, G, R), not on grey: a saturated object
keeps the contrast of its texture there (a dark-blue door is ~85 of 255 in grey but ~200 in
value), and its low-contrast texture is what tells one place of it from another. The contrast
threshold is half of OpenCV's default for the same reason. Keyframe images are described at
half size and keep their 800 strongest keypoints, which bounds both the cold search (SIFT's
descriptors cost as much as its detection) and the cache entry a warm search reads; the
landmark's crop at full size, so it also meets the object seen closer than where it was
declared.

Each keypoint also gets a colour bin (rg chromaticity in steps of 0.05, darkened towards grey
so that black pixels have no hue): matches are only sought between keypoints of about the same
colour, which keeps a grey wall's texture from matching the same texture on a blue door.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

# Part of the cache key (see feature_cache): change it with any change to what is computed.
VERSION = "sift-value/2"
IMAGE_SCALE = 0.5
CROP_SCALE = 1.0
CONTRAST = 0.02
# The most keypoints kept (OpenCV keeps the strongest; 0 keeps all): per keyframe image, and
# per described copy of a crop.
IMAGE_FEATURES = 800
CROP_FEATURES = 120
CHROMA_STEP = 0.05
CHROMA_BINS = 32  # bins per chromaticity axis; r, g lie in 0 … 1
# Added to R + G + B before dividing, so dark pixels (noisy hue) fall near grey.
DARK = 30.0
COLOUR_WINDOW = 5
# The colour map: one colour bin per CELL × CELL pixels of the full-size image, for checking
# that a match covers the crop's colours (see recognise.colours_agree).
CELL = 8

Points = npt.NDArray[np.float32]


@dataclass(frozen=True, eq=False)
class Features:
    """`points` (n, 2) in pixels of the full-size image, `descriptors` (n, 128) float32,
    `colours` (n,) colour-bin index; in a fixed order (by position, then scale and angle).
    `colour_map` holds the colour bin of each CELL × CELL block of the image; `size` is the
    image's (width, height)."""

    points: Points
    descriptors: npt.NDArray[np.float32]
    colours: npt.NDArray[np.int16]
    colour_map: npt.NDArray[np.int16]
    size: tuple[int, int]

    def __len__(self) -> int:
        return int(self.points.shape[0])

    @cached_property
    def colour_cells(self) -> npt.NDArray[np.int64]:
        """How many cells of the colour map each colour bin has (one count per bin)."""
        bins = self.colour_map.astype(np.int64).ravel()
        return np.bincount(bins, minlength=CHROMA_BINS * CHROMA_BINS)


def colour_map(image: npt.NDArray[Any]) -> npt.NDArray[np.int16]:
    """The colour bin of each CELL × CELL block (a last partial block included)."""
    height, width = image.shape[:2]
    size = (max(1, -(-width // CELL)), max(1, -(-height // CELL)))
    blocks = cv2.resize(image, size, interpolation=cv2.INTER_AREA).astype(np.float32)
    return _bins(blocks.reshape(-1, 3)).reshape(size[1], size[0])


def describe(image: npt.NDArray[Any], scale: float, limit: int) -> Features:
    """Features of a BGR image, described at `scale` of its size: its `limit` strongest
    keypoints (all when 0)."""
    height, width = image.shape[:2]
    size = (max(1, round(width * scale)), max(1, round(height * scale)))
    small = image if scale == 1.0 else cv2.resize(image, size, interpolation=cv2.INTER_AREA)
    value = np.ascontiguousarray(small.max(axis=2))
    sift = cv2.SIFT.create(nfeatures=limit, contrastThreshold=CONTRAST)
    keypoints, descriptors = sift.detectAndCompute(value, None)
    blocks = colour_map(image)
    if descriptors is None or not keypoints:
        points = np.zeros((0, 2), np.float32)
        none = np.zeros((0, 128), np.float32)
        return Features(points, none, np.zeros(0, np.int16), blocks, (width, height))
    raw = np.array([(*k.pt, k.size, k.angle, k.response) for k in keypoints], np.float64)
    # OpenCV's threads may hand keypoints back in any order; sort so results never depend on it.
    order = np.lexsort((raw[:, 4], raw[:, 3], raw[:, 2], raw[:, 0], raw[:, 1]))
    points = raw[order, :2].astype(np.float32)
    colours = _colour_bins(small, points)
    factor = np.float32(size[0] / width), np.float32(size[1] / height)
    full = ((points + 0.5) / np.array(factor, np.float32) - 0.5).astype(np.float32)
    return Features(
        full, np.asarray(descriptors[order], np.float32), colours, blocks, (width, height)
    )


def _colour_bins(image: npt.NDArray[Any], points: Points) -> npt.NDArray[np.int16]:
    mean = cv2.blur(image, (COLOUR_WINDOW, COLOUR_WINDOW)).astype(np.float32)
    x = np.clip(np.rint(points[:, 0]).astype(np.int64), 0, image.shape[1] - 1)
    y = np.clip(np.rint(points[:, 1]).astype(np.int64), 0, image.shape[0] - 1)
    return _bins(mean[y, x])


def _bins(bgr: npt.NDArray[np.float32]) -> npt.NDArray[np.int16]:
    total = bgr.sum(axis=1) + DARK
    red = np.minimum(np.floor(bgr[:, 2] / total / CHROMA_STEP), CHROMA_BINS - 1)
    green = np.minimum(np.floor(bgr[:, 1] / total / CHROMA_STEP), CHROMA_BINS - 1)
    return (red * CHROMA_BINS + green).astype(np.int16)


def near_colours(colours: npt.NDArray[np.int16]) -> npt.NDArray[np.int16]:
    """Every colour bin within one step (on each axis) of one of `colours`, sorted."""
    grid = np.zeros((CHROMA_BINS + 2, CHROMA_BINS + 2), bool)  # a margin of one bin
    bins = colours.astype(np.int64)
    grid[bins // CHROMA_BINS + 1, bins % CHROMA_BINS + 1] = True
    near = np.zeros((CHROMA_BINS, CHROMA_BINS), bool)
    for dr in (0, 1, 2):
        for dg in (0, 1, 2):
            near |= grid[dr : dr + CHROMA_BINS, dg : dg + CHROMA_BINS]
    return np.flatnonzero(near).astype(np.int16)
