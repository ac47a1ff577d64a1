"""Draw a scene with OpenCV and encode it as PNG.

The canvas is drawn at twice the size and reduced by area averaging, which smooths the map's
cell edges and the Hershey text more than OpenCV's own anti-aliasing does alone. Everything
here is deterministic for the pinned OpenCV version (no threads' order matters).
"""

from __future__ import annotations

import itertools
import math

import cv2
import numpy as np
import numpy.typing as npt

from navlang.render.scene import (
    Anchor,
    Line,
    Marker,
    Point,
    Polygon,
    Raster,
    Scene,
    Shape,
    Text,
    View,
    marker_outline,
)

SUPERSAMPLE = 2
_SHIFT = 4  # OpenCV sub-pixel bits for point coordinates
_ONE = 1 << _SHIFT
_FONT = cv2.FONT_HERSHEY_SIMPLEX
_FONT_EM = 27.0  # OpenCV's sans face at scale 1: cap height 20 px, so about 27 px to the em
_HALO_STEPS = 12
_OUTSIDE = 255  # raster class of canvas pixels off the map

Image = npt.NDArray[np.uint8]


def render_png(scene: Scene) -> bytes:
    image = draw(scene)
    bgr = np.ascontiguousarray(image[:, :, ::-1])
    # OpenCV's default PNG settings favour speed; zlib level 6 makes files 3x smaller.
    ok, data = cv2.imencode(".png", bgr, [cv2.IMWRITE_PNG_COMPRESSION, 6])
    if not ok:  # pragma: no cover - OpenCV only fails here on an impossible image
        raise RuntimeError("opencv could not encode the picture as png")
    return bytes(data.tobytes())


def draw(scene: Scene) -> Image:
    """The picture as an (height, width, 3) RGB array."""
    view = scene.view
    s = SUPERSAMPLE
    big = np.empty((view.height * s, view.width * s, 3), dtype=np.uint8)
    big[:] = scene.background
    for item in scene.items:
        if isinstance(item, Raster):
            _draw_raster(big, scene.view, item)
        elif isinstance(item, Line):
            _draw_line(big, scene, item)
        elif isinstance(item, Polygon):
            _draw_polygon(big, [_big(scene.view.place(p, item.space)) for p in item.points], item)
        elif isinstance(item, Marker):
            _draw_marker(big, scene, item)
        else:
            _draw_text(big, scene, item)
    small = cv2.resize(big, (view.width, view.height), interpolation=cv2.INTER_AREA)
    return np.asarray(small, dtype=np.uint8)


def _big(point: Point) -> Point:
    # Pixel centre x of the final image is at SUPERSAMPLE * x + (SUPERSAMPLE - 1) / 2 here.
    offset = (SUPERSAMPLE - 1) / 2.0
    return (point[0] * SUPERSAMPLE + offset, point[1] * SUPERSAMPLE + offset)


def _fixed(points: list[Point]) -> npt.NDArray[np.int32]:
    return np.array([[round(x * _ONE), round(y * _ONE)] for x, y in points], dtype=np.int32)


def _width(width: float) -> int:
    return max(1, round(width * SUPERSAMPLE))


def _draw_raster(big: Image, view: View, raster: Raster) -> None:
    classes = np.asarray(raster.classes, dtype=np.uint8)
    rows = classes.shape[0]
    # (col, image_row) -> (col, row) -> plane -> canvas -> supersampled canvas
    flip = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, rows - 1.0], [0.0, 0.0, 1.0]])
    cell = np.vstack([np.array(raster.affine), [0.0, 0.0, 1.0]])
    canvas = np.vstack([np.array(view.affine()), [0.0, 0.0, 1.0]])
    s = float(SUPERSAMPLE)
    supersample = np.array([[s, 0.0, (s - 1) / 2], [0.0, s, (s - 1) / 2], [0.0, 0.0, 1.0]])
    matrix = (supersample @ canvas @ cell @ flip)[:2]
    height, width = big.shape[:2]
    warped = cv2.warpAffine(
        np.ascontiguousarray(classes[::-1]),  # image row 0 is the top cell row
        matrix,
        (width, height),
        flags=cv2.INTER_NEAREST,
        borderMode=cv2.BORDER_CONSTANT,
        borderValue=_OUTSIDE,
    )
    lookup = np.zeros((256, 3), dtype=np.uint8)
    opaque = np.zeros(256, dtype=bool)
    for value, rgb in enumerate(raster.colours):
        if rgb is not None:
            lookup[value], opaque[value] = rgb, True
    mask = opaque[warped]
    big[mask] = lookup[warped[mask]]


def _draw_line(big: Image, scene: Scene, line: Line) -> None:
    parts = [[_big(scene.view.place(p, line.space)) for p in part] for part in line.parts]
    if line.dash is not None:
        on, off = line.dash[0] * SUPERSAMPLE, line.dash[1] * SUPERSAMPLE
        parts = [piece for part in parts for piece in _dashes(part, on, off)]
    polylines = [_fixed(part) for part in parts if len(part) >= 2]
    if polylines:
        cv2.polylines(
            big, polylines, False, line.colour, _width(line.width), cv2.LINE_AA, shift=_SHIFT
        )


def _dashes(points: list[Point], on: float, off: float) -> list[list[Point]]:
    """Cut a polyline into its dashes; the pattern continues across vertices."""
    pieces: list[list[Point]] = []
    current: list[Point] = [points[0]]
    drawing, left = True, on
    for (x0, y0), (x1, y1) in itertools.pairwise(points):
        length = math.hypot(x1 - x0, y1 - y0)
        at = 0.0
        while length - at > left:
            at += left
            t = at / length
            point = (x0 + (x1 - x0) * t, y0 + (y1 - y0) * t)
            if drawing:
                current.append(point)
                pieces.append(current)
            current = [point]
            drawing = not drawing
            left = on if drawing else off
        left -= length - at
        if drawing:
            current.append((x1, y1))
        else:
            current = [(x1, y1)]
    if drawing and len(current) >= 2:
        pieces.append(current)
    return pieces


def _draw_polygon(big: Image, points: list[Point], style: Polygon | Marker) -> None:
    fixed = _fixed(points)
    if style.fill is not None:
        cv2.fillPoly(big, [fixed], style.fill, cv2.LINE_AA, shift=_SHIFT)
    if style.outline is not None:
        width = _width(style.outline_width)
        cv2.polylines(big, [fixed], True, style.outline, width, cv2.LINE_AA, shift=_SHIFT)


def _draw_marker(big: Image, scene: Scene, marker: Marker) -> None:
    size = marker.size * SUPERSAMPLE
    outline = marker_outline(marker.shape, size)
    for point in marker.points:
        cx, cy = _big(scene.view.place(point, marker.space))
        if marker.shape is Shape.CIRCLE:
            centre = (round(cx * _ONE), round(cy * _ONE))
            radius = round(size * _ONE)
            if marker.fill is not None:
                cv2.circle(big, centre, radius, marker.fill, -1, cv2.LINE_AA, shift=_SHIFT)
            if marker.outline is not None:
                width = _width(marker.outline_width)
                cv2.circle(big, centre, radius, marker.outline, width, cv2.LINE_AA, shift=_SHIFT)
        else:
            _draw_polygon(big, [(cx + dx, cy + dy) for dx, dy in outline], marker)


def _draw_text(big: Image, scene: Scene, text: Text) -> None:
    x, y = _big(scene.view.text_origin(text))
    scale = text.size * SUPERSAMPLE / _FONT_EM
    weight = 2 if text.bold else 1  # OpenCV 5 draws a real font: thickness picks the weight
    (width, _), _ = cv2.getTextSize(text.text, _FONT, scale, weight)
    if text.anchor is Anchor.MIDDLE:
        x -= width / 2
    elif text.anchor is Anchor.END:
        x -= width
    if text.halo is not None:
        reach = max(2.0, text.size * SUPERSAMPLE / 7)
        for k in range(_HALO_STEPS):
            angle = 2 * math.pi * k / _HALO_STEPS
            at = (round(x + reach * math.cos(angle)), round(y + reach * math.sin(angle)))
            cv2.putText(big, text.text, at, _FONT, scale, text.halo, weight, cv2.LINE_AA)
    origin = (round(x), round(y))
    cv2.putText(big, text.text, origin, _FONT, scale, text.colour, weight, cv2.LINE_AA)
