"""The motion-command graph M as a picture (the paper's Fig. 7), laid out without Graphviz.

Commands stand in one column in source order, joined by arrows down the column. An edge that
goes back (a loop's last command to its head) runs in a channel right of the column, one that
skips ahead (a loop's exit) in a channel left of it; channels are shared by edges whose rows do
not overlap. Boxes of `go to`/`stop at` wear the colour of their path segments in
`navlang render`.
"""

from __future__ import annotations

from dataclasses import dataclass

from navlang.lang.motion import Edge, Kind, MotionGraph, Node
from navlang.render import palette
from navlang.render.layout import SMALL_SIZE, TEXT_SIZE, TITLE_SIZE
from navlang.render.picture import command_colours
from navlang.render.scene import (
    RGB,
    Anchor,
    Item,
    Line,
    Marker,
    Point,
    Polygon,
    Scene,
    Shape,
    Space,
    Text,
    View,
    text_width,
)

MARGIN = 24.0
STEP = 72.0  # row pitch
BOX_H = 40.0
CHANNEL = 22.0
GAP = 26.0  # between the column and its first channel
ARROW = 7.0
PORT = 7.0  # side edges leave a box this far below its middle and enter this far above
DENT = 12.0  # how far the pointed sides of a block's head or end reach in
POINTED = (Kind.LOOP, Kind.AVOID_BEGIN, Kind.AVOID_END)
EDIT_FILL: RGB = (236, 236, 236)


@dataclass(frozen=True)
class _Route:
    edge: Edge
    side: int  # 0: straight down the column, 1: right channel (back), -1: left (ahead)
    channel: int
    label: str


def graph_scene(graph: MotionGraph, *, title: str) -> Scene:
    rows = {node.id: i for i, node in enumerate(graph.nodes)}
    routes = _routes(graph, rows)
    box_w = max([220.0] + [text_width(_box_text(n, graph), TEXT_SIZE) + 80 for n in graph.nodes])
    left = _side_width(routes, -1)
    right = _side_width(routes, 1)
    x0 = MARGIN + left
    top = MARGIN + TITLE_SIZE + 44
    width = round(max(x0 + box_w + right, MARGIN + text_width(title, TITLE_SIZE)) + MARGIN)
    height = round(top + max(len(graph.nodes), 1) * STEP + MARGIN)
    view = View(width, height, 1.0, 0.0, 0.0, 0.0, 0.0)
    items: list[Item] = [
        Text(
            (MARGIN, MARGIN + TITLE_SIZE),
            title,
            TITLE_SIZE,
            palette.TEXT,
            space=Space.SCREEN,
            bold=True,
            role="title",
        )
    ]
    if not graph.nodes:
        items.append(
            Text(
                (MARGIN, top + TEXT_SIZE),
                "empty program",
                TEXT_SIZE,
                palette.MUTED_TEXT,
                space=Space.SCREEN,
            )
        )
        return Scene(view, palette.BACKGROUND, tuple(items), title)
    colours = command_colours(graph, None)
    geometry = _Geometry(x0, top, box_w)
    if graph.entry is not None:
        y = geometry.top_of(rows[graph.entry])
        cx = geometry.centre_x
        items.append(
            Marker(
                ((cx, y - 20),), Shape.CIRCLE, 4.0, palette.TEXT, space=Space.SCREEN, role="entry"
            )
        )
        items.extend(_arrow([(cx, y - 20), (cx, y)], palette.TEXT))
    pointed = frozenset(n.id for n in graph.nodes if n.kind in POINTED)
    for route in routes:
        items.extend(_edge_items(route, rows, geometry, pointed))
    for node in graph.nodes:
        colour = colours.get((node.span.line, node.span.column))
        items.extend(_box(node, _box_text(node, graph), rows[node.id], geometry, colour))
    return Scene(view, palette.BACKGROUND, tuple(items), title)


@dataclass(frozen=True)
class _Geometry:
    x0: float
    top: float
    box_w: float

    @property
    def centre_x(self) -> float:
        return self.x0 + self.box_w / 2

    def top_of(self, row: int) -> float:
        return self.top + row * STEP

    def middle_of(self, row: int) -> float:
        return self.top_of(row) + BOX_H / 2

    def port_x(self, side: int, pointed: bool) -> float:
        """Where an edge at PORT px off a box's middle meets its side (1 right, -1 left)."""
        inset = DENT * PORT / (BOX_H / 2) if pointed else 0.0
        return self.x0 + self.box_w - inset if side > 0 else self.x0 + inset

    def channel_x(self, side: int, channel: int) -> float:
        if side > 0:
            return self.x0 + self.box_w + GAP + channel * CHANNEL
        return self.x0 - GAP - channel * CHANNEL


def _routes(graph: MotionGraph, rows: dict[int, int]) -> list[_Route]:
    """Each edge with its side and channel: shorter spans nearer the column."""
    straight, sides = [], []
    for edge in graph.edges:
        a, b = rows[edge.source], rows[edge.target]
        if b == a + 1:
            straight.append(_Route(edge, 0, 0, _label(edge, graph)))
        else:
            sides.append((abs(b - a), a, b, edge))
    taken: dict[int, list[list[tuple[int, int]]]] = {1: [], -1: []}
    placed = []
    for _, a, b, edge in sorted(sides, key=lambda s: (s[0], s[1], s[2])):
        side = 1 if b <= a else -1
        span = (min(a, b), max(a, b))
        channels = taken[side]
        number = next(
            (
                k
                for k, used in enumerate(channels)
                if all(span[1] < lo or hi < span[0] for lo, hi in used)
            ),
            len(channels),
        )
        if number == len(channels):
            channels.append([])
        channels[number].append(span)
        placed.append(_Route(edge, side, number, _label(edge, graph)))
    return straight + placed


def _side_width(routes: list[_Route], side: int) -> float:
    mine = [r for r in routes if r.side == side]
    if not mine:
        return 0.0
    channels = max(r.channel for r in mine) + 1
    label = max(text_width(r.label, SMALL_SIZE) for r in mine)
    return GAP + (channels - 1) * CHANNEL + (label + 10 if label else 0) + 6


def _label(edge: Edge, graph: MotionGraph) -> str:
    parts = []
    if edge.condition is not None:
        c = edge.condition
        subject = "visits" if c.node == edge.source else f"visits({_where(graph.node(c.node))})"
        parts.append(f"{subject} {c.op.value} {c.value}")
    if edge.resets:
        parts.append("reset " + ", ".join(_where(graph.node(n)) for n in edge.resets))
    return "; ".join(parts)


def _where(node: Node) -> str:
    return f"{node.span.line}:{node.span.column}"


def _box_text(node: Node, graph: MotionGraph) -> str:
    if node.kind is Kind.AVOID_END and node.scope is not None:
        return f"end of avoid {graph.node(node.scope).landmark}"
    return node.text


def _edge_items(
    route: _Route, rows: dict[int, int], g: _Geometry, pointed: frozenset[int]
) -> list[Item]:
    a, b = rows[route.edge.source], rows[route.edge.target]
    items: list[Item] = []
    if route.side == 0:
        cx = g.centre_x
        items.extend(_arrow([(cx, g.top_of(a) + BOX_H), (cx, g.top_of(b))], palette.MUTED_TEXT))
        if route.label:
            at = (cx + 8, (g.top_of(a) + BOX_H + g.top_of(b)) / 2 + SMALL_SIZE / 3)
            items.append(_small(at, route.label, Anchor.START))
        return items
    x = g.channel_x(route.side, route.channel)
    start = (g.port_x(route.side, route.edge.source in pointed), g.middle_of(a) + PORT)
    end = (g.port_x(route.side, route.edge.target in pointed), g.middle_of(b) - PORT)
    items.extend(_arrow([start, (x, start[1]), (x, end[1]), end], palette.MUTED_TEXT))
    if route.label:
        mid = (start[1] + end[1]) / 2 + SMALL_SIZE / 3
        anchor = Anchor.START if route.side > 0 else Anchor.END
        items.append(_small((x + 6 * route.side, mid), route.label, anchor))
    return items


def _small(at: Point, text: str, anchor: Anchor) -> Text:
    return Text(
        at,
        text,
        SMALL_SIZE,
        palette.MUTED_TEXT,
        space=Space.SCREEN,
        anchor=anchor,
        halo=palette.BACKGROUND,
        role="condition",
    )


def _arrow(points: list[Point], colour: RGB) -> list[Item]:
    """A polyline ending in an arrowhead at its last point."""
    (x0, y0), (x1, y1) = points[-2], points[-1]
    length = max(((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5, 1e-9)
    ux, uy = (x1 - x0) / length, (y1 - y0) / length
    back = (x1 - ux * ARROW * 1.6, y1 - uy * ARROW * 1.6)
    head = (
        (x1, y1),
        (back[0] - uy * ARROW * 0.8, back[1] + ux * ARROW * 0.8),
        (back[0] + uy * ARROW * 0.8, back[1] - ux * ARROW * 0.8),
    )
    shaft = (*points[:-1], back)
    return [
        Line((shaft,), colour, 1.6, space=Space.SCREEN, role="edge"),
        Polygon(head, colour, role="edge"),
    ]


def _box(node: Node, text: str, row: int, g: _Geometry, colour: RGB | None) -> list[Item]:
    x0, y0 = g.x0, g.top_of(row)
    x1, y1 = x0 + g.box_w, y0 + BOX_H
    if node.kind in POINTED:
        outline: tuple[Point, ...] = (
            (x0 + DENT, y0),
            (x1 - DENT, y0),
            (x1, (y0 + y1) / 2),
            (x1 - DENT, y1),
            (x0 + DENT, y1),
            (x0, (y0 + y1) / 2),
        )
    else:
        outline = ((x0, y0), (x1, y0), (x1, y1), (x0, y1))
    if colour is not None:
        fill, edge, width = _tint(colour), colour, 3.0
    elif node.kind.is_search:
        fill, edge, width = palette.BACKGROUND, palette.TEXT, 2.0
    elif node.kind in (Kind.AVOID, Kind.AVOID_BEGIN, Kind.AVOID_END):
        fill, edge, width = palette.BACKGROUND, palette.AVOIDED, 2.0
    else:
        fill, edge, width = EDIT_FILL, palette.MUTED_TEXT, 1.5
    baseline = (y0 + y1) / 2 + TEXT_SIZE * 0.35
    return [
        Polygon(outline, fill, edge, width, role=f"node {node.kind.name.lower()}"),
        Text(
            (x0 + 18, baseline), text, TEXT_SIZE, palette.TEXT, space=Space.SCREEN, role="command"
        ),
        Text(
            (x1 - 16, baseline),
            _where(node),
            SMALL_SIZE,
            palette.MUTED_TEXT,
            space=Space.SCREEN,
            anchor=Anchor.END,
            role="position",
        ),
    ]


def _tint(colour: RGB) -> RGB:
    """The colour mixed with four parts white: a fill the black text reads on."""
    r, g, b = colour
    return ((r + 4 * 255) // 5, (g + 4 * 255) // 5, (b + 4 * 255) // 5)
