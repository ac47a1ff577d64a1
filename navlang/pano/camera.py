"""One rig camera: sphere points -> image pixels by the paper's ray–plane intersection, and back.

A point X on the stitching sphere (reference-camera coordinates) is seen by camera i where the
line L = C + (X − C)t from the camera centre C meets the image plane Π (normal N, through P):
I = C + (X − C)((P − C)·N)/((X − C)·N). We take Π at unit distance (P = C + N), so I − C in
camera coordinates is the normalised image point; OpenCV's lens model and K then give pixels.
"""

from __future__ import annotations

import math
from functools import cache

import cv2
import numpy as np
import numpy.typing as npt

from navlang.world.model import Camera

Array = npt.NDArray[np.float64]
Mask = npt.NDArray[np.bool_]


def centre(camera: Camera) -> Array:
    """Camera centre C in reference coordinates (X_i = R X_0 + t vanishes there)."""
    return np.asarray(-camera.R.T @ camera.t, dtype=np.float64)


def axis(camera: Camera) -> Array:
    """Optical axis N (the image plane's normal) in reference coordinates."""
    return np.asarray(camera.R[2], dtype=np.float64)


def ray_plane(c: Array, x: Array, p: Array, n: Array) -> tuple[Array, Mask]:
    """The paper's I = C + (X − C)((P − C)·N)/((X − C)·N) for points x (..., 3), and whether
    each X lies in front of the camera (only those meet the image on the right side)."""
    ray = x - c
    along = ray @ n
    front = along > 1e-12
    scale = np.divide(float((p - c) @ n), along, out=np.zeros_like(along), where=front)
    return c + ray * scale[..., np.newaxis], front


def _matrix(camera: Camera) -> Array:
    fx, fy, cx, cy = camera.K
    return np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])


def _distort(camera: Camera, xn: Array, yn: Array) -> tuple[Array, Array]:
    """OpenCV's radial-tangential model on normalised coordinates."""
    k = np.zeros(8)
    k[: len(camera.dist)] = camera.dist
    k1, k2, p1, p2, k3, k4, k5, k6 = k
    r2 = xn * xn + yn * yn
    radial = (1 + r2 * (k1 + r2 * (k2 + r2 * k3))) / (1 + r2 * (k4 + r2 * (k5 + r2 * k6)))
    xd = xn * radial + 2 * p1 * xn * yn + p2 * (r2 + 2 * xn * xn)
    yd = yn * radial + p1 * (r2 + 2 * yn * yn) + 2 * p2 * xn * yn
    return xd, yd


@cache
def _max_radius(
    k: tuple[float, float, float, float], dist: tuple[float, ...], width: int, height: int
) -> float:
    """Largest normalised radius the image shows. Beyond it a lens polynomial may fold back
    and put points from outside the field of view into the image, so those are rejected."""
    if not dist:
        return float("inf")
    edge = np.linspace(0.0, 1.0, 65)
    w, h = width - 1.0, height - 1.0
    border = np.concatenate(
        [
            np.stack([edge * w, np.zeros_like(edge)], 1),
            np.stack([edge * w, np.full_like(edge, h)], 1),
            np.stack([np.zeros_like(edge), edge * h], 1),
            np.stack([np.full_like(edge, w), edge * h], 1),
        ]
    )
    fx, fy, cx, cy = k
    matrix = np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])
    normal = cv2.undistortPoints(border.reshape(-1, 1, 2), matrix, np.array(dist)).reshape(-1, 2)
    return float(np.linalg.norm(normal, axis=1).max()) * 1.05


def field_cosine(camera: Camera, radius: float) -> float:
    """Cosine of the widest angle from the optical axis, seen from the rig origin, at which
    the camera can see a point of the stitching sphere: the image corners' angle plus the
    parallax of the camera's offset from the origin."""
    return _field_cosine(
        camera.K,
        camera.dist,
        camera.width,
        camera.height,
        float(np.linalg.norm(centre(camera))),
        radius,
    )


@cache
def _field_cosine(
    k: tuple[float, float, float, float],
    dist: tuple[float, ...],
    width: int,
    height: int,
    offset: float,
    radius: float,
) -> float:
    fx, fy, cx, cy = k
    corners = np.array(
        [[-0.5, -0.5], [width - 0.5, -0.5], [-0.5, height - 0.5], [width - 0.5, height - 0.5]]
    )
    if dist:
        reach = _max_radius(k, dist, width, height)
    else:
        reach = float(np.hypot((corners[:, 0] - cx) / fx, (corners[:, 1] - cy) / fy).max())
    angle = math.atan(reach) + math.asin(min(1.0, offset / radius)) + 1e-3
    return math.cos(min(math.pi, angle))


def project(camera: Camera, points: Array) -> tuple[Array, Mask]:
    """Pixel coordinates (..., 2) of reference-frame points (..., 3) in this camera, and a
    mask of the points it can see (in front, inside the lens model's range; not yet clipped
    to the image: see `inside`)."""
    c = centre(camera)
    n = axis(camera)
    hit, front = ray_plane(c, points, c + n, n)
    local = (hit - c) @ camera.R.T
    xn, yn = local[..., 0], local[..., 1]
    limit = _max_radius(camera.K, camera.dist, camera.width, camera.height)
    valid = front & (xn * xn + yn * yn <= limit * limit)
    if camera.dist:
        xn, yn = _distort(camera, xn, yn)
    fx, fy, cx, cy = camera.K
    return np.stack([fx * xn + cx, fy * yn + cy], axis=-1), valid


def inside(camera: Camera, pixels: Array, margin: float = 0.0) -> Mask:
    """Whether pixel coordinates fall on the image (pixel centres at integers, so the image
    spans −0.5 .. size − 0.5), widened by `margin` pixels on every side."""
    x, y = pixels[..., 0], pixels[..., 1]
    lo = -0.5 - margin
    return (x >= lo) & (x < camera.width - lo - 1) & (y >= lo) & (y < camera.height - lo - 1)


def to_sphere(camera: Camera, pixels: Array, radius: float) -> Array:
    """Points (..., 3) where the rays through these pixels meet the stitching sphere (centred
    at camera 0). Their directions are the panorama's (u, v) of those pixels."""
    flat = np.asarray(pixels, dtype=np.float64).reshape(-1, 1, 2)
    dist = np.array(camera.dist) if camera.dist else None
    normal = cv2.undistortPoints(flat, _matrix(camera), dist).reshape(-1, 2)
    rays = np.concatenate([normal, np.ones((normal.shape[0], 1))], axis=1) @ camera.R
    c = centre(camera)
    # Solve |c + s d| = r for the positive root; |c| < r is checked when the rig is loaded.
    a = np.einsum("ij,ij->i", rays, rays)
    b = rays @ c
    s = (-b + np.sqrt(b * b - a * (c @ c - radius * radius))) / a
    points = c + rays * s[:, np.newaxis]
    return points.reshape(*np.shape(pixels)[:-1], 3)
