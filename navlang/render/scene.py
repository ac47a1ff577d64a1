"""A picture as pure data: what to draw, computed once, drawn by the PNG and SVG backends.

World items are in plane metres (the plane perpendicular to `up`, v pointing up the page);
screen items are in canvas pixels (y down). Sizes that should read the same at any map scale
(line widths, marker sizes, text) are always pixels. `View` is the one mapping between the two,
so both backends place everything at the same pixel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

Point = tuple[float, float]
RGB = tuple[int, int, int]


class Space(StrEnum):
    WORLD = "world"
    SCREEN = "screen"


class Shape(StrEnum):
    CIRCLE = "circle"
    SQUARE = "square"
    DIAMOND = "diamond"
    TRIANGLE = "triangle"


class Anchor(StrEnum):
    START = "start"
    MIDDLE = "middle"
    END = "end"


@dataclass(frozen=True)
class View:
    """Canvas pixel x = left + (u - u_min) * scale, y = top + (v_max - v) * scale. Pixel
    centres sit at integer coordinates (the OpenCV convention)."""

    width: int
    height: int
    scale: float
    u_min: float
    v_max: float
    left: float
    top: float

    def to_px(self, point: Point) -> Point:
        return (
            self.left + (point[0] - self.u_min) * self.scale,
            self.top + (self.v_max - point[1]) * self.scale,
        )

    def place(self, point: Point, space: Space) -> Point:
        return self.to_px(point) if space is Space.WORLD else point

    def text_origin(self, text: Text) -> Point:
        """The canvas point a text's anchor sits on: its place, moved by its offset."""
        x, y = self.place(text.at, text.space)
        return (x + text.offset[0], y + text.offset[1])

    def affine(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """The 2x3 matrix of `to_px`, for composing with a raster's cell transform."""
        s = self.scale
        return ((s, 0.0, self.left - self.u_min * s), (0.0, -s, self.top + self.v_max * s))


@dataclass(frozen=True, eq=False)
class Raster:
    """An occupancy grid. `classes` (rows, cols) uint8 indexes `colours` (None: transparent),
    row 0 the bottom row; `affine` maps (col, row, 1) to the plane point of that cell's
    centre, so cell (c, r) covers c +- 0.5, r +- 0.5."""

    classes: Any
    colours: tuple[RGB | None, ...]
    affine: tuple[tuple[float, float, float], tuple[float, float, float]]
    role: str = "map"


@dataclass(frozen=True)
class Line:
    """One or more polylines sharing a style. `dash` is (on, off) in pixels."""

    parts: tuple[tuple[Point, ...], ...]
    colour: RGB
    width: float
    space: Space = Space.WORLD
    dash: tuple[float, float] | None = None
    title: str | None = None
    role: str = ""


@dataclass(frozen=True)
class Polygon:
    points: tuple[Point, ...]
    fill: RGB | None
    outline: RGB | None = None
    outline_width: float = 1.0
    space: Space = Space.SCREEN
    role: str = ""


@dataclass(frozen=True)
class Marker:
    """The same symbol at each of `points`; `size` is the symbol's half-width in pixels."""

    points: tuple[Point, ...]
    shape: Shape
    size: float
    fill: RGB | None
    outline: RGB | None = None
    outline_width: float = 1.0
    space: Space = Space.WORLD
    title: str | None = None
    role: str = ""


@dataclass(frozen=True)
class Text:
    """`size` is the font's em in pixels; `at` is the baseline point, moved by `offset`
    pixels; `halo` draws a background-coloured outline so text stays readable over lines."""

    at: Point
    text: str
    size: float
    colour: RGB
    space: Space = Space.WORLD
    offset: Point = (0.0, 0.0)
    anchor: Anchor = Anchor.START
    halo: RGB | None = None
    bold: bool = False
    role: str = ""


Item = Raster | Line | Polygon | Marker | Text


@dataclass(frozen=True, eq=False)
class Scene:
    view: View
    background: RGB
    items: tuple[Item, ...]
    title: str = ""


# Text metrics are estimated, not measured, so the scene stays independent of any font
# engine; both backends use sans-serif faces of about this advance width.
CHAR_WIDTH = 0.52


def text_width(text: str, size: float) -> float:
    return CHAR_WIDTH * size * len(text)


def marker_outline(shape: Shape, size: float) -> tuple[Point, ...]:
    """The symbol's polygon around (0, 0) in pixels (y down); a circle has no polygon."""
    if shape is Shape.SQUARE:
        return ((-size, -size), (size, -size), (size, size), (-size, size))
    if shape is Shape.DIAMOND:
        r = size * math.sqrt(2.0)
        return ((0.0, -r), (r, 0.0), (0.0, r), (-r, 0.0))
    if shape is Shape.TRIANGLE:
        r = size * 1.3
        return tuple(
            (r * math.sin(a), -r * math.cos(a))
            for a in (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)
        )
    return ()
