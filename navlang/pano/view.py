"""Looking around: rectilinear (pinhole) views of the sphere, and sampling a panorama image.

A view looks at `yaw` degrees to the right of camera 0's axis (yaw 90 looks along +x, the
panorama's u = 0.5) and `pitch` degrees up, with `fov` degrees across its width and square
pixels; its principal point is the image centre, with no roll.
"""

from __future__ import annotations

import math
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from navlang.pano import sphere

Image = npt.NDArray[Any]


def view_directions(
    yaw: float, pitch: float, fov: float, width: int, height: int
) -> npt.NDArray[np.float64]:
    """Unit directions (height, width, 3) in reference-camera coordinates of a view's pixels."""
    focal = (width / 2.0) / math.tan(math.radians(fov) / 2.0)
    x = (np.arange(width, dtype=np.float64) - (width - 1) / 2.0) / focal
    y = (np.arange(height, dtype=np.float64) - (height - 1) / 2.0) / focal
    xs, ys = np.meshgrid(x, y)
    rays = np.stack([xs, ys, np.ones_like(xs)], axis=-1)
    rays /= np.linalg.norm(rays, axis=-1, keepdims=True)
    a, b = math.radians(yaw), math.radians(pitch)
    # Pitch up turns +z towards −y (up); yaw right turns +z towards +x.
    tilt = np.array([[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]])
    turn = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    return np.asarray(rays @ (turn @ tilt).T, dtype=np.float64)


def sample_panorama(panorama: Image, directions: npt.NDArray[np.float64]) -> Image:
    """An equirectangular image (any size) looked up at directions (..., 3): bilinear, with
    longitude wrapping across the seam and latitude clamped at the poles."""
    height, width = panorama.shape[:2]
    u, v = sphere.texture_coords(directions)
    col, row = sphere.to_pixels(u, v, width, height)
    # One wrapped column on each side makes the seam interpolate like any other column.
    padded = np.concatenate([panorama[:, -1:], panorama, panorama[:, :1]], axis=1)
    out: Image = cv2.remap(
        padded,
        (col + 1.0).astype(np.float32),
        np.clip(row, 0.0, height - 1.0).astype(np.float32),
        interpolation=cv2.INTER_LINEAR,
        borderMode=cv2.BORDER_REPLICATE,
    )
    return out


def resize_panorama(panorama: Image, width: int) -> Image:
    """An equirectangular image resampled to width × width / 2 (area-averaged when smaller)."""
    height, current = panorama.shape[:2]
    if (current, height) == (width, width // 2):
        return panorama
    shrink = width < current
    out: Image = cv2.resize(
        panorama,
        (width, width // 2),
        interpolation=cv2.INTER_AREA if shrink else cv2.INTER_LINEAR,
    )
    return out
