"""Write a scene as SVG text: one element per scene item, canvas pixels as user units.

Numbers are rounded to 0.01 px with trailing zeros dropped, so the text is stable and small.
The occupancy grid becomes one filled path per cell class, its cells merged into rectangles
and placed by a single transform (origin, resolution and yaw of the map).
"""

from __future__ import annotations

from xml.sax.saxutils import escape, quoteattr

import numpy as np

from navlang.render.scene import (
    RGB,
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

FONT_FAMILY = "DejaVu Sans, Helvetica, Arial, sans-serif"


def render_svg(scene: Scene) -> str:
    view = scene.view
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{view.width}" height="{view.height}"'
        f' viewBox="0 0 {view.width} {view.height}" font-family="{FONT_FAMILY}">',
    ]
    if scene.title:
        out.append(f"<title>{escape(scene.title)}</title>")
    out.append(
        f'<rect width="{view.width}" height="{view.height}" fill="{colour(scene.background)}"/>'
    )
    for item in scene.items:
        if isinstance(item, Raster):
            out.extend(_raster(item, view))
        elif isinstance(item, Line):
            out.append(_line(item, view))
        elif isinstance(item, Polygon):
            out.append(_polygon(item, view))
        elif isinstance(item, Marker):
            out.append(_marker(item, view))
        else:
            out.append(_text(item, view))
    out.append("</svg>")
    return "\n".join(out) + "\n"


def number(value: float) -> str:
    text = f"{value:.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def colour(rgb: RGB) -> str:
    return "#{:02x}{:02x}{:02x}".format(*rgb)


def _points(points: list[Point]) -> str:
    return " ".join(f"{number(x)},{number(y)}" for x, y in points)


def _class(role: str) -> str:
    return f" class={quoteattr(role)}" if role else ""


def _title(title: str | None) -> str:
    return f"<title>{escape(title)}</title>" if title else ""


def _element(tag: str, attributes: str, title: str | None) -> str:
    inner = _title(title)
    return f"<{tag}{attributes}>{inner}</{tag}>" if inner else f"<{tag}{attributes}/>"


def _line(line: Line, view: View) -> str:
    commands = "".join(
        "M"
        + "L".join(f"{number(x)} {number(y)}" for x, y in (view.place(p, line.space) for p in part))
        for part in line.parts
        if part
    )
    attributes = (
        f'{_class(line.role)} d="{commands}" fill="none" stroke="{colour(line.colour)}"'
        f' stroke-width="{number(line.width)}" stroke-linecap="round" stroke-linejoin="round"'
    )
    if line.dash is not None:
        attributes += f' stroke-dasharray="{number(line.dash[0])} {number(line.dash[1])}"'
    return _element("path", attributes, line.title)


def _paint(fill: RGB | None, outline: RGB | None, width: float) -> str:
    text = f' fill="{colour(fill)}"' if fill is not None else ' fill="none"'
    if outline is not None:
        text += f' stroke="{colour(outline)}" stroke-width="{number(width)}"'
    return text


def _polygon(polygon: Polygon, view: View) -> str:
    points = [view.place(p, polygon.space) for p in polygon.points]
    paint = _paint(polygon.fill, polygon.outline, polygon.outline_width)
    return f'<polygon{_class(polygon.role)} points="{_points(points)}"{paint}/>'


def _marker(marker: Marker, view: View) -> str:
    paint = _paint(marker.fill, marker.outline, marker.outline_width)
    outline = marker_outline(marker.shape, marker.size)
    shapes = []
    for point in marker.points:
        x, y = view.place(point, marker.space)
        if marker.shape is Shape.CIRCLE:
            shapes.append(f'<circle cx="{number(x)}" cy="{number(y)}" r="{number(marker.size)}"/>')
        else:
            shapes.append(
                f'<polygon points="{_points([(x + dx, y + dy) for dx, dy in outline])}"/>'
            )
    return f"<g{_class(marker.role)}{paint}>{_title(marker.title)}{''.join(shapes)}</g>"


def _text(text: Text, view: View) -> str:
    x, y = view.text_origin(text)
    attributes = (
        f'{_class(text.role)} x="{number(x)}" y="{number(y)}" font-size="{number(text.size)}"'
        f' fill="{colour(text.colour)}"'
    )
    if text.anchor is not Anchor.START:
        attributes += f' text-anchor="{text.anchor.value}"'
    if text.bold:
        attributes += ' font-weight="bold"'
    if text.halo is not None:
        halo = number(2 * max(1.0, text.size / 7))
        attributes += (
            f' stroke="{colour(text.halo)}" stroke-width="{halo}" stroke-linejoin="round"'
            ' paint-order="stroke"'
        )
    return f"<text{attributes}>{escape(text.text)}</text>"


def _raster(raster: Raster, view: View) -> list[str]:
    """Each opaque cell class as one path of rectangles, in the cells' own coordinates."""
    classes = np.asarray(raster.classes)
    canvas = np.vstack([np.array(view.affine()), [0.0, 0.0, 1.0]])
    cell = np.vstack([np.array(raster.affine), [0.0, 0.0, 1.0]])
    a, c, e = (canvas @ cell)[0]
    b, d, f = (canvas @ cell)[1]
    matrix = " ".join(number_fine(v) for v in (a, b, c, d, e, f))
    out = [f'<g{_class(raster.role)} transform="matrix({matrix})">']
    for value, rgb in enumerate(raster.colours):
        if rgb is None or not (classes == value).any():
            continue
        rects = "".join(
            f"M{number(c0 - 0.5)} {number(r0 - 0.5)}h{w}v{h}h-{w}z"
            for r0, c0, h, w in _rectangles(classes == value)
        )
        out.append(f'<path d="{rects}" fill="{colour(rgb)}"/>')
    out.append("</g>")
    return out


def number_fine(value: float) -> str:
    """Matrix entries need more digits than pixel positions (a 0.05 m cell is a few px)."""
    text = f"{value:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _rectangles(mask: np.ndarray) -> list[tuple[int, int, int, int]]:
    """Cover the true cells by rectangles (row, col, height, width): runs along each row,
    grown upward while the next row has the very same run."""
    done: list[tuple[int, int, int, int]] = []
    open_runs: dict[tuple[int, int], int] = {}  # (col, width) -> first row
    rows = mask.shape[0]
    for row in range(rows + 1):
        runs = set(_runs(mask[row])) if row < rows else set()
        for run in sorted(open_runs):
            if run not in runs:
                first = open_runs.pop(run)
                done.append((first, run[0], row - first, run[1]))
        for run in sorted(runs):
            open_runs.setdefault(run, row)
    return sorted(done)


def _runs(row: np.ndarray) -> list[tuple[int, int]]:
    padded = np.concatenate([[False], row.astype(bool), [False]])
    edges = np.flatnonzero(padded[1:] != padded[:-1])
    return [(int(s), int(e - s)) for s, e in zip(edges[::2], edges[1::2], strict=True)]
