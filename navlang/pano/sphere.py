"""The panorama sphere: texture coordinates (u, v) <-> unit directions (paper Sec. III-C).

Directions are in reference-camera (camera 0) coordinates: x right, y down, z forward. The
paper relates the texture coordinate to the sphere by θ = vπ, φ = π(2u − 1) and
S = [r sinθ cosφ, −r cosθ, −r sinφ sinθ]. So v = 0 is straight up (y = −r), v = 0.5 the
horizon, and u = 0.25 (φ = −π/2) gives S = [0, 0, r]: camera 0's optical axis lands at
(u, v) = (0.25, 0.5). u = 0.5 is the right (+x), u = 0.75 behind, u = 0 / 1 the left (−x):
u grows to the right as one looks around from inside, so the texture is not mirrored.

Panorama pixel column c has u = (c + 0.5) / width and row r has v = (r + 0.5) / height
(pixel centres at integer coordinates, DECISIONS: Images and sample data); height = width / 2.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]


def directions(u: Array, v: Array) -> Array:
    """Unit directions (..., 3) of texture coordinates: the paper's S with r = 1."""
    theta = np.asarray(v, dtype=np.float64) * np.pi
    phi = np.pi * (2.0 * np.asarray(u, dtype=np.float64) - 1.0)
    sin_theta = np.sin(theta)
    return np.stack([sin_theta * np.cos(phi), -np.cos(theta), -np.sin(phi) * sin_theta], axis=-1)


def texture_coords(d: Array) -> tuple[Array, Array]:
    """(u, v) of directions (..., 3), any length; u in [0, 1), v in [0, 1]."""
    d = np.asarray(d, dtype=np.float64)
    norm = np.linalg.norm(d, axis=-1)
    v = np.arccos(np.clip(-d[..., 1] / norm, -1.0, 1.0)) / np.pi
    phi = np.arctan2(-d[..., 2], d[..., 0])
    u = np.mod((phi / np.pi + 1.0) / 2.0, 1.0)
    return u, v


def grid(width: int, height: int) -> tuple[Array, Array]:
    """u (1, width) and v (height, 1) of the pixel centres of a panorama of that size."""
    u = (np.arange(width, dtype=np.float64) + 0.5) / width
    v = (np.arange(height, dtype=np.float64) + 0.5) / height
    return u[np.newaxis, :], v[:, np.newaxis]


def grid_directions(width: int, height: int) -> Array:
    """Directions (height, width, 3) of every pixel centre of a panorama."""
    u, v = grid(width, height)
    return directions(*np.broadcast_arrays(u, v))


def to_pixels(u: Array, v: Array, width: int, height: int) -> tuple[Array, Array]:
    """Pixel coordinates (column, row) of texture coordinates, pixel centres at integers."""
    return np.asarray(u) * width - 0.5, np.asarray(v) * height - 0.5
