"""Page layout shared by the pictures: the map box and the legend panel beside it, the metre
grid, the scale bar, the legend, and labels placed where they do not cover each other."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from navlang.render import palette
from navlang.render.scene import (
    RGB,
    Anchor,
    Item,
    Line,
    Marker,
    Point,
    Polygon,
    Shape,
    Space,
    Text,
    View,
    text_width,
)

MAP_MAX = (1100.0, 1000.0)  # the map box fits in this many pixels (width, height)
MAP_MIN = (780.0, 480.0)  # ... and is at least this big (so pictures are >= 1200 px wide)
MAX_SCALE = 120.0  # pixels per metre, for tiny worlds
MARGIN = 24
PANEL_WIDTH = 400
ROW = 26  # legend row height
TITLE_SIZE = 22.0
TEXT_SIZE = 16.0
SMALL_SIZE = 14.0
MIN_GRID_PX = 14.0
SCALE_BAR_PX = 170.0
_NICE = (1.0, 2.0, 5.0)

Box = tuple[float, float, float, float]  # x0, y0, x1, y1 in pixels


@dataclass(frozen=True)
class Page:
    view: View
    map_box: Box
    panel: Point  # top-left corner of the legend panel


def scale_for(lo: Point, hi: Point) -> float:
    """Pixels per metre that fit the plane box [lo, hi] into the map box."""
    width_m, height_m = max(hi[0] - lo[0], 1.0), max(hi[1] - lo[1], 1.0)
    return min(MAP_MAX[0] / width_m, MAP_MAX[1] / height_m, MAX_SCALE)


def fit(lo: Point, hi: Point, panel_height: float) -> Page:
    """Scale the plane box [lo, hi] (metres) into the map box and put the panel beside it;
    a small world is centred in a box of at least MAP_MIN pixels."""
    scale = scale_for(lo, hi)
    width_m = max(hi[0] - lo[0], MAP_MIN[0] / scale)
    height_m = max(hi[1] - lo[1], MAP_MIN[1] / scale)
    u_min = (lo[0] + hi[0]) / 2 - width_m / 2
    v_max = (lo[1] + hi[1]) / 2 + height_m / 2
    map_w, map_h = math.ceil(width_m * scale), math.ceil(height_m * scale)
    width = MARGIN + map_w + MARGIN + PANEL_WIDTH + MARGIN
    height = MARGIN + max(map_h, math.ceil(panel_height)) + MARGIN
    view = View(width, height, scale, u_min, v_max, MARGIN, MARGIN)
    box = (float(MARGIN), float(MARGIN), float(MARGIN + map_w), float(MARGIN + map_h))
    return Page(view, box, (float(MARGIN + map_w + MARGIN), float(MARGIN)))


def nice_step(minimum: float) -> float:
    """The smallest 1, 2, 5 x 10^k at or above `minimum`."""
    exponent = math.floor(math.log10(minimum)) if minimum > 0 else 0
    for power in (exponent, exponent + 1):
        for mantissa in _NICE:
            step = mantissa * 10.0**power
            if step >= minimum - 1e-12:
                return step
    return 10.0 ** (exponent + 1)  # pragma: no cover - the loop always returns


def nice_below(maximum: float) -> float:
    """The largest 1, 2, 5 x 10^k at or below `maximum`."""
    exponent = math.floor(math.log10(maximum))
    for mantissa in reversed(_NICE):
        if mantissa * 10.0**exponent <= maximum + 1e-12:
            return mantissa * 10.0**exponent
    return 10.0**exponent  # pragma: no cover - mantissa 1 always fits


def grid_step(scale: float) -> float:
    """1 m, unless 1 m cells would be too small to see (then 2, 5, 10 m ...)."""
    return max(1.0, nice_step(MIN_GRID_PX / scale))


def grid(page: Page, step: float) -> Line:
    view = page.view
    x0, y0, x1, y1 = page.map_box
    u_lo, v_hi = view.u_min, view.v_max
    u_hi = u_lo + (x1 - x0) / view.scale
    v_lo = v_hi - (y1 - y0) / view.scale
    parts: list[tuple[Point, ...]] = []
    for k in range(math.ceil(u_lo / step), math.floor(u_hi / step) + 1):
        parts.append(((k * step, v_lo), (k * step, v_hi)))
    for k in range(math.ceil(v_lo / step), math.floor(v_hi / step) + 1):
        parts.append(((u_lo, k * step), (u_hi, k * step)))
    return Line(tuple(parts), palette.GRID, 1.0, role="grid")


def scale_bar(page: Page) -> list[Item]:
    """A bar of a round length, bottom left in the map box, on a white card."""
    view = page.view
    metres = nice_below(SCALE_BAR_PX / view.scale)
    length = metres * view.scale
    label = f"{metres:g} m"
    x = page.map_box[0] + 14
    y = page.map_box[3] - 16
    card_w = max(length, text_width(label, SMALL_SIZE)) + 16
    card = Polygon(
        ((x - 8, y - 30), (x - 8 + card_w, y - 30), (x - 8 + card_w, y + 8), (x - 8, y + 8)),
        palette.BACKGROUND,
        palette.PANEL_EDGE,
        role="scale-bar",
    )
    bar = Line(
        (((x, y - 6), (x, y), (x + length, y), (x + length, y - 6)),),
        palette.TEXT,
        2.0,
        space=Space.SCREEN,
        role="scale-bar",
    )
    text = Text((x, y - 10), label, SMALL_SIZE, palette.TEXT, space=Space.SCREEN, role="scale-bar")
    return [card, bar, text]


@dataclass(frozen=True)
class Swatch:
    """What a legend row shows left of its text: a line sample or a marker."""

    colour: RGB
    width: float = 4.0
    dash: tuple[float, float] | None = None
    shape: Shape | None = None
    fill: RGB | None = None
    size: float = 6.0


@dataclass(frozen=True)
class Row:
    text: str
    swatch: Swatch | None = None  # None: a heading
    bold: bool = False


def panel_height(rows: list[Row]) -> float:
    return 2 * 14 + ROW * len(rows)


def legend(page: Page, rows: list[Row]) -> list[Item]:
    x, y = page.panel
    height = panel_height(rows)
    items: list[Item] = [
        Polygon(
            ((x, y), (x + PANEL_WIDTH, y), (x + PANEL_WIDTH, y + height), (x, y + height)),
            palette.PANEL,
            palette.PANEL_EDGE,
            role="legend",
        )
    ]
    room = PANEL_WIDTH - 64
    baseline = y + 14 + ROW * 0.72
    for row in rows:
        size = TITLE_SIZE if row.bold else TEXT_SIZE
        if row.swatch is None:
            text = fit_text(row.text, size, PANEL_WIDTH - 28)
            items.append(
                Text(
                    (x + 14, baseline),
                    text,
                    size,
                    palette.TEXT,
                    space=Space.SCREEN,
                    bold=row.bold,
                    role="legend",
                )
            )
        else:
            items.append(_swatch(row.swatch, (x + 16, baseline - 5)))
            items.append(
                Text(
                    (x + 54, baseline),
                    fit_text(row.text, size, room),
                    size,
                    palette.TEXT,
                    space=Space.SCREEN,
                    role="legend",
                )
            )
        baseline += ROW
    return items


def _swatch(swatch: Swatch, at: Point) -> Item:
    x, y = at
    if swatch.shape is None:
        return Line(
            (((x, y), (x + 28, y)),),
            swatch.colour,
            swatch.width,
            space=Space.SCREEN,
            dash=swatch.dash,
            role="legend",
        )
    return Marker(
        ((x + 14, y),),
        swatch.shape,
        swatch.size,
        swatch.fill,
        swatch.colour,
        2.0,
        space=Space.SCREEN,
        role="legend",
    )


def fit_text(text: str, size: float, room: float) -> str:
    """Cut `text` with "..." so it fits `room` pixels (estimated)."""
    if text_width(text, size) <= room:
        return text
    keep = max(1, int(room / text_width("m", size)) - 3)
    return text[:keep].rstrip() + "..."


class Labels:
    """Places short labels next to points, trying a few positions in a fixed order and
    taking the first that overlaps nothing placed before and stays inside the map box."""

    _TRIES: tuple[tuple[float, float, Anchor], ...] = (
        (10.0, -8.0, Anchor.START),
        (10.0, 20.0, Anchor.START),
        (-10.0, -8.0, Anchor.END),
        (-10.0, 20.0, Anchor.END),
        (0.0, -14.0, Anchor.MIDDLE),
        (0.0, 28.0, Anchor.MIDDLE),
    )

    def __init__(self, page: Page, obstacles: Iterable[Point], radius: float = 8.0) -> None:
        self.page = page
        self.taken: list[Box] = [
            (x - radius, y - radius, x + radius, y + radius) for x, y in obstacles
        ]

    def place(self, at: Point, text: str, size: float, colour: RGB) -> Text:
        """The label beside `at` where it overlaps nothing placed before, else at the first
        place tried: a landmark's name is always drawn."""
        label = self.place_if_room(at, text, size, colour, bold=True, role="label")
        if label is not None:
            return label
        dx, dy, anchor = self._TRIES[0]
        px = self.page.view.to_px(at)
        self.taken.append(self._box(px, dx, dy, anchor, text_width(text, size), size * 0.8))
        return self._text(at, text, size, colour, (dx, dy, anchor), bold=True, role="label")

    def place_if_room(
        self,
        at: Point,
        text: str,
        size: float,
        colour: RGB,
        *,
        bold: bool,
        role: str,
        spacing: float = 0.0,
    ) -> Text | None:
        """The label beside `at` where it overlaps nothing placed before (and keeps `spacing`
        pixels from it); None when there is no such place (so dense labels, such as node ids,
        thin themselves out)."""
        px = self.page.view.to_px(at)
        width = text_width(text, size) + 2 * spacing
        height = size * 0.8 + 2 * spacing
        for dx, dy, anchor in self._TRIES:
            box = self._box(px, dx, dy + spacing, anchor, width, height)
            if self._inside(box) and not any(_overlap(box, other) for other in self.taken):
                self.taken.append(box)
                return self._text(at, text, size, colour, (dx, dy, anchor), bold=bold, role=role)
        return None

    @staticmethod
    def _text(
        at: Point,
        text: str,
        size: float,
        colour: RGB,
        choice: tuple[float, float, Anchor],
        *,
        bold: bool,
        role: str,
    ) -> Text:
        dx, dy, anchor = choice
        return Text(
            at,
            text,
            size,
            colour,
            offset=(dx, dy),
            anchor=anchor,
            halo=palette.BACKGROUND,
            bold=bold,
            role=role,
        )

    @staticmethod
    def _box(px: Point, dx: float, dy: float, anchor: Anchor, width: float, height: float) -> Box:
        x = px[0] + dx
        if anchor is Anchor.MIDDLE:
            x -= width / 2
        elif anchor is Anchor.END:
            x -= width
        y = px[1] + dy
        return (x - 2, y - height - 2, x + width + 2, y + 4)

    def _inside(self, box: Box) -> bool:
        x0, y0, x1, y1 = self.page.map_box
        return box[0] >= x0 and box[1] >= y0 and box[2] <= x1 and box[3] <= y1


def _overlap(a: Box, b: Box) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]
