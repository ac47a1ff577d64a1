"""Landmark boxes: a panorama box mapped into the camera image that sees it (paper Sec. III-C).

A panorama box is (u0, v0, u1, v1) in texture coordinates; u0 > u1 means it wraps across the
seam (u = 0 / 1). Its edges are curves in a camera image, so the image box is the extent of
many points sampled along every edge (not only the corners), each mapped by the ray–plane
intersection of `camera.project`. A camera box is [x, y, w, h] in pixels and covers columns
x .. x + w − 1 and rows y .. y + h − 1 (pixel centres at integers).

Which camera: the one that sees the most of the box (ties: the one whose principal point is
nearest the box centre, then the lower index). If another camera sees a part the chosen one
does not, the box spans two cameras: an error (E611), never a silent split. A part that no
camera sees is clipped away with a warning (W610).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from navlang.diagnostics import Diagnostic, DiagnosticError, error, warning
from navlang.pano import camera as cam
from navlang.pano import sphere
from navlang.world.model import Camera, Rig

EDGE_SAMPLES = 257
# A box drawn exactly on an image border must not count as leaving that image because of
# rounding: a sample this many pixels outside still counts as seen (and is clipped).
EDGE_TOLERANCE = 0.5
INNER_SAMPLES = 33
Box = tuple[int, int, int, int]


@dataclass(frozen=True)
class PanoBox:
    u0: float
    v0: float
    u1: float
    v1: float

    @property
    def wraps(self) -> bool:
        return self.u0 > self.u1

    @property
    def u_end(self) -> float:
        """u1 unwrapped so that u0 < u_end."""
        return self.u1 + 1.0 if self.wraps else self.u1

    def problem(self) -> str | None:
        """Why the box is not a box inside the panorama, or None."""
        values = (self.u0, self.v0, self.u1, self.v1)
        if not all(math.isfinite(x) and 0.0 <= x <= 1.0 for x in values):
            return "is outside the panorama: u and v lie in 0..1"
        if self.v0 >= self.v1:
            return "is empty: v0 must be above (smaller than) v1"
        if self.u0 == self.u1:
            return "is empty: u0 equals u1"
        return None

    def grid(self, nu: int, nv: int) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        u = np.mod(np.linspace(self.u0, self.u_end, nu), 1.0)
        v = np.linspace(self.v0, self.v1, nv)
        uu, vv = np.meshgrid(u, v)
        return uu, vv

    def boundary(self, n: int) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Points along the four edges, corners included."""
        uu, vv = self.grid(n, n)
        mask = np.zeros((n, n), dtype=bool)
        mask[0, :] = mask[-1, :] = mask[:, 0] = mask[:, -1] = True
        return uu[mask], vv[mask]


@dataclass(frozen=True)
class CameraBox:
    camera: int
    bbox: Box


def pixel_box(xmin: float, ymin: float, xmax: float, ymax: float, camera: Camera) -> Box:
    """The pixels a continuous region overlaps, clipped to the image."""
    # Rounding first keeps a region that ends exactly on a pixel edge from taking the next pixel.
    xmin, ymin, xmax, ymax = (round(value, 6) for value in (xmin, ymin, xmax, ymax))
    x0 = max(0, math.floor(xmin + 0.5))
    y0 = max(0, math.floor(ymin + 0.5))
    x1 = min(camera.width - 1, math.ceil(xmax + 0.5) - 1)
    y1 = min(camera.height - 1, math.ceil(ymax + 0.5) - 1)
    return (x0, y0, x1 - x0 + 1, y1 - y0 + 1)


def _names(rig: Rig, indices: list[int]) -> str:
    named = [f"{i} (`{rig.cameras[i].name}`)" for i in indices]
    return named[0] if len(named) == 1 else ", ".join(named[:-1]) + " and " + named[-1]


def map_box(rig: Rig, box: PanoBox) -> tuple[CameraBox, list[Diagnostic]]:
    """The camera image box of a panorama box; raises DiagnosticError (E610/E611/E612).
    The box must be valid (`PanoBox.problem()` is None): callers check the user's input."""
    problem = box.problem()
    if problem:
        raise ValueError(f"panorama box {box} {problem}")
    inner_u, inner_v = box.grid(INNER_SAMPLES, INNER_SAMPLES)
    edge_u, edge_v = box.boundary(EDGE_SAMPLES)
    u = np.concatenate([inner_u.ravel(), edge_u])
    v = np.concatenate([inner_v.ravel(), edge_v])
    points = sphere.directions(u, v) * rig.sphere_radius
    projected = [cam.project(camera, points) for camera in rig.cameras]
    seen = np.stack(
        [
            valid & cam.inside(c, xy, EDGE_TOLERANCE)
            for c, (xy, valid) in zip(rig.cameras, projected, strict=True)
        ]
    )
    counts = seen.sum(axis=1)
    if not counts.any():
        raise DiagnosticError([error("E610", "no camera of the rig sees this box")])
    centre = (
        sphere.directions(
            np.array([np.mod((box.u0 + box.u_end) / 2, 1.0)]), np.array([(box.v0 + box.v1) / 2])
        )
        * rig.sphere_radius
    )

    def off_axis(index: int) -> float:
        camera = rig.cameras[index]
        xy, valid = cam.project(camera, centre)
        fx, fy, cx, cy = camera.K
        return (
            float(((xy[0, 0] - cx) / fx) ** 2 + ((xy[0, 1] - cy) / fy) ** 2)
            if valid[0]
            else math.inf
        )

    best = min(range(len(rig.cameras)), key=lambda i: (-int(counts[i]), off_axis(i), i))
    missing = ~seen[best]
    others = [i for i in range(len(rig.cameras)) if i != best and (seen[i] & missing).any()]
    if others:
        share = [
            f"camera {i} (`{rig.cameras[i].name}`) sees {100 * counts[i] / seen.shape[1]:.0f}%"
            for i in [best, *others]
        ]
        raise DiagnosticError(
            [
                error(
                    "E611",
                    f"the box spans cameras {_names(rig, [best, *others])}: "
                    "no single camera sees all of it",
                    notes=(", ".join(share),),
                    help="draw the box inside one camera's view, or declare two landmarks",
                )
            ]
        )
    camera = rig.cameras[best]
    xy, valid = projected[best]
    edge = slice(inner_u.size, None)
    if not valid[edge].all():
        raise DiagnosticError(
            [
                error(
                    "E612",
                    f"part of the box lies behind camera {_names(rig, [best])} or beyond its lens",
                    help="draw a smaller box",
                )
            ]
        )
    outline = xy[edge]
    bbox = pixel_box(
        float(outline[:, 0].min()),
        float(outline[:, 1].min()),
        float(outline[:, 0].max()),
        float(outline[:, 1].max()),
        camera,
    )
    notes: list[Diagnostic] = []
    if missing.any():
        notes.append(
            warning(
                "W610",
                f"part of the box is outside what camera {_names(rig, [best])} sees; it is "
                "clipped to that image",
            )
        )
    return CameraBox(best, bbox), notes


def clip_camera_box(camera: Camera, x: int, y: int, w: int, h: int) -> tuple[Box, list[Diagnostic]]:
    """A user's camera box clipped to the image (W610 when clipped). The caller checks first
    that the box overlaps the image at all."""
    x0, y0 = max(0, x), max(0, y)
    x1, y1 = min(camera.width, x + w), min(camera.height, y + h)
    clipped = (x0, y0, x1 - x0, y1 - y0)
    if clipped == (x, y, w, h):
        return clipped, []
    return clipped, [
        warning(
            "W610",
            f"the box reaches outside camera `{camera.name}`'s "
            f"{camera.width}×{camera.height} image; it is clipped to it",
        )
    ]


def panorama_pixel_box(box: PanoBox, width: int, height: int) -> Box:
    """The pixels of an equirectangular image a panorama box covers. x + w may pass the
    image width when the box wraps across the seam."""
    x0 = math.floor(round(box.u0 * width, 6))
    x1 = math.ceil(round(box.u_end * width, 6)) - 1
    y0 = math.floor(round(box.v0 * height, 6))
    y1 = min(height - 1, math.ceil(round(box.v1 * height, 6)) - 1)
    x0 = min(x0, width - 1)
    return (x0, y0, max(1, x1 - x0 + 1), max(1, y1 - y0 + 1))


def crop(image: npt.NDArray[Any], bbox: Box, *, wrap: bool = False) -> npt.NDArray[Any]:
    """The pixels of a box; with `wrap`, columns past the right edge continue from the left
    (panorama keyframes)."""
    x, y, w, h = bbox
    rows = image[y : y + h]
    if not wrap:
        return rows[:, x : x + w]
    columns = np.arange(x, x + w) % image.shape[1]
    return rows[:, columns]
