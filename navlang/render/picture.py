"""The roadmap view of the paper (Figs. 6 and 8) as a scene: map, grid, roadmap, landmarks,
and optionally a compiled path coloured by command, with its legend."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from navlang.compile.path import CompiledPath, Segment
from navlang.compile.walls import crossing_steps
from navlang.lang.motion import Kind, MotionGraph, Node
from navlang.names import normal_name
from navlang.render import layout, palette
from navlang.render.lanes import Lanes
from navlang.render.layout import Row, Swatch
from navlang.render.project import Plane, known_extent, map_raster
from navlang.render.scene import RGB, Item, Line, Marker, Point, Polygon, Scene, Shape, View
from navlang.roadmap.crossings import pose_graph_crossings
from navlang.roadmap.model import ADDED, POSE_GRAPH, Roadmap
from navlang.world.model import World

Array = npt.NDArray[np.float64]
Key = tuple[int, int]  # (line, column) of a command
COLOURED = (Kind.GOTO, Kind.STOP)
PAD = 1.0  # metres of plane around everything drawn
MAX_COMMAND_ROWS = 24
PATH_WIDTH = 4.5
LANE_PX = PATH_WIDTH + 1.5  # sideways step between traversals of the same edge
ARROW_PX = 9.0
POSE_EDGE = Swatch(palette.POSE_GRAPH_EDGE, width=1.6)
ADDED_EDGE = Swatch(palette.ADDED_EDGE, width=1.2, dash=(5.0, 3.0))
START = Swatch(palette.TEXT, shape=Shape.CIRCLE, fill=palette.BACKGROUND, size=8.0)
STOP = Swatch(palette.TEXT, shape=Shape.SQUARE, fill=palette.TEXT, size=6.5)
LANDMARK = Swatch(palette.BACKGROUND, shape=Shape.DIAMOND, fill=palette.LANDMARK, size=5.0)
AVOID = Swatch(palette.AVOIDED, width=2.0, dash=(6.0, 4.0))
THROUGH_OBSTACLE = Swatch(palette.THROUGH_OBSTACLE, width=2.5, dash=(4.0, 3.0))
MIN_AVOID_RADIUS = 0.4  # metres: an `avoid` without `within` still gets a visible ring
ID_SIZE = 11.0  # px: node ids (`render --ids`), smaller than landmark names
ID_SPACING = 2.0  # px kept free around an id: digits are wider than the average letter


@dataclass(frozen=True)
class Command:
    """The executed segments of one source command and the colour they are drawn in."""

    line: int
    column: int
    text: str
    segments: tuple[Segment, ...]
    colour: RGB

    @property
    def moves(self) -> bool:
        return any(s.end != s.start for s in self.segments)

    def legend_text(self) -> str:
        text = f"{self.line}:{self.column} {self.text}"
        loops = [s.iterations for s in self.segments if s.iterations]
        if not loops:
            return text
        if len(loops) > 4:
            return f"{text} ({len(loops)} iterations)"
        shown = ", ".join(_iteration(it) for it in loops)
        return f"{text} (iteration{'s' if len(loops) > 1 else ''} {shown})"


@dataclass(frozen=True)
class Avoided:
    name: str
    centre: Point
    radius: float
    commands: tuple[tuple[Key, str], ...]  # position and legend text of each avoid it draws


def roadmap_scene(world: World, roadmap: Roadmap, *, title: str, ids: bool = False) -> Scene:
    """Fig. 6: the roadmap over the map, with the landmarks (and node ids with `ids`)."""
    return _scene(world, roadmap, None, None, title, ids)


def path_scene(
    world: World,
    roadmap: Roadmap,
    path: CompiledPath,
    *,
    title: str,
    graph: MotionGraph | None = None,
    ids: bool = False,
) -> Scene:
    """Fig. 8: the compiled path over the roadmap, one colour per command. With the program's
    `graph`, colours follow source order (as in the motion-graph picture) and the regions its
    `avoid`s keep the path out of are drawn. With `ids`, nodes are labelled with their ids."""
    return _scene(world, roadmap, path, graph, title, ids)


def command_colours(graph: MotionGraph | None, path: CompiledPath | None) -> dict[Key, RGB]:
    """The colour of each `go to`/`stop at`, by source position, so the path picture and the
    motion-graph picture agree. `start at` has none (the start marker shows it). Without the
    graph, the path's executed commands stand in for the program's."""
    if graph is not None:
        keys = {(n.span.line, n.span.column) for n in graph.nodes if n.kind in COLOURED}
    elif path is not None:
        keys = {(s.line, s.column) for s in path.segments if not _is_start(s)}
    else:
        keys = set()
    return {key: palette.segment_colour(i) for i, key in enumerate(sorted(keys))}


def commands(path: CompiledPath, colours: dict[Key, RGB]) -> list[Command]:
    """Segments grouped by their source command, in order of first execution."""
    groups: dict[Key, list[Segment]] = {}
    for segment in path.segments:
        groups.setdefault((segment.line, segment.column), []).append(segment)
    return [
        Command(
            line, column, group[0].command, tuple(group), colours.get((line, column), palette.TEXT)
        )
        for (line, column), group in groups.items()
    ]


def _scene(
    world: World,
    roadmap: Roadmap,
    path: CompiledPath | None,
    graph: MotionGraph | None,
    title: str,
    ids: bool = False,
) -> Scene:
    plane = Plane.facing(world.up)
    nodes = plane.project(roadmap.positions)
    waypoints = plane.project([w.position for w in path.waypoints] if path else [])
    avoided = avoided_rings(world, roadmap, graph, nodes)
    listed = commands(path, command_colours(graph, path)) if path is not None else []
    lo, hi = _bounds(world, plane, nodes, waypoints, avoided)
    step = layout.grid_step(layout.scale_for(lo, hi))
    # Path steps over pose-graph edges through obstacles (W521), drawn in a warning style.
    through = (
        {i for i, _, _ in crossing_steps(path, pose_graph_crossings(world))} if path else set()
    )
    rows = _legend_rows(world, roadmap, path, listed, title, avoided, step, len(through))
    page = layout.fit(lo, hi, layout.panel_height(rows))
    view = page.view

    items: list[Item] = [layout.grid(page, step)]
    if world.map is not None:
        items.append(map_raster(world.map, plane, view.scale))
    items.extend(_roadmap_items(roadmap, nodes))
    items.extend(_ring(a) for a in avoided)
    if path is not None:
        items.extend(_path_items(path, listed, waypoints, view, through))
    landmarks = _landmark_points(world, roadmap, nodes)
    if landmarks:
        items.append(_marker(LANDMARK, tuple(p for _, p in landmarks), "landmark", 1.5))
    ends = [_pt(waypoints[-1]), _pt(waypoints[0])] if len(waypoints) else []
    if ends:
        items.append(_marker(STOP, (ends[0],), "stop", 2.5))
        items.append(_marker(START, (ends[1],), "start", 2.5))
    labels = layout.Labels(
        page, [view.to_px(p) for _, p in landmarks] + [view.to_px(p) for p in ends]
    )
    items.extend(labels.place(p, name, layout.TEXT_SIZE, palette.LANDMARK) for name, p in landmarks)
    if ids:
        items.extend(_id_labels(labels, roadmap, nodes))
    items.extend(layout.scale_bar(page))
    items.extend(layout.legend(page, rows))
    return Scene(view, palette.BACKGROUND, tuple(items), title)


def _id_labels(labels: layout.Labels, roadmap: Roadmap, nodes: Array) -> list[Item]:
    """Node ids where they fit beside their node, lowest id first; the rest are left out so
    no two labels overlap (landmark names, placed before, keep their places)."""
    found: list[Item] = []
    for index in np.argsort(roadmap.ids, kind="stable").tolist():
        text = str(int(roadmap.ids[index]))
        label = labels.place_if_room(
            _pt(nodes[index]),
            text,
            ID_SIZE,
            palette.NODE,
            bold=False,
            role="node-id",
            spacing=ID_SPACING,
        )
        if label is not None:
            found.append(label)
    return found


def _pt(p: Array) -> Point:
    return (float(p[0]), float(p[1]))


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _iteration(iterations: tuple[int, ...]) -> str:
    return ".".join(str(i) for i in iterations)


def _is_start(segment: Segment) -> bool:
    return segment.command.startswith(Kind.START.value + " ")


def _bounds(
    world: World, plane: Plane, nodes: Array, waypoints: Array, avoided: list[Avoided]
) -> tuple[Point, Point]:
    chunks = [nodes, waypoints]
    if world.map is not None:
        extent = known_extent(world.map, plane)
        if extent is not None:
            chunks.append(extent)
    for a in avoided:
        (u, v), r = a.centre, a.radius
        chunks.append(np.array([[u - r, v - r], [u + r, v + r]]))
    points = np.vstack(chunks)
    if len(points) == 0:
        points = np.zeros((1, 2))
    return _pt(points.min(axis=0) - PAD), _pt(points.max(axis=0) + PAD)


def _roadmap_items(roadmap: Roadmap, nodes: Array) -> list[Item]:
    a, b, kinds = roadmap.edge_arrays()
    items: list[Item] = []
    for kind, swatch, role in ((ADDED, ADDED_EDGE, "added"), (POSE_GRAPH, POSE_EDGE, "pose-graph")):
        chosen = kinds == kind
        parts = tuple(
            (_pt(nodes[i]), _pt(nodes[j])) for i, j in zip(a[chosen], b[chosen], strict=True)
        )
        if parts:
            items.append(
                Line(parts, swatch.colour, swatch.width, dash=swatch.dash, role=f"roadmap-{role}")
            )
    if len(nodes):
        items.append(
            Marker(tuple(_pt(p) for p in nodes), Shape.CIRCLE, 2.2, palette.NODE, role="node")
        )
    return items


def _path_items(
    path: CompiledPath, listed: list[Command], waypoints: Array, view: View, through: set[int]
) -> list[Item]:
    """One line per executed segment in execution order, titled with its command and loop
    iteration, with an arrowhead halfway along; repeated edges get side-by-side lanes. The
    steps i -> i+1 for i in `through` cross an obstacle and get dashes over them."""
    colours = {(c.line, c.column): c.colour for c in listed}
    lanes = Lanes(LANE_PX / view.scale)
    lines: list[Item] = []
    arrows: list[Item] = []
    warnings: list[tuple[Point, Point]] = []
    for segment in path.segments:
        if segment.end == segment.start:
            continue
        colour = colours[(segment.line, segment.column)]
        span = range(segment.start, segment.end + 1)
        points = lanes.offset(
            [path.waypoints[i].node for i in span], [_pt(waypoints[i]) for i in span]
        )
        title = f"{segment.line}:{segment.column} {segment.command}"
        if segment.iterations:
            title += f" (iteration {_iteration(segment.iterations)})"
        lines.append(Line((points,), colour, PATH_WIDTH, title=title, role="segment"))
        warnings += [
            (points[i - segment.start], points[i - segment.start + 1])
            for i in span[:-1]
            if i in through
        ]
        arrow = _arrowhead([view.to_px(p) for p in points], colour)
        if arrow is not None:
            arrows.append(arrow)
    if warnings:
        swatch = THROUGH_OBSTACLE
        title = "drives through an obstacle of the map (W521)"
        lines.append(
            Line(
                tuple(warnings),
                swatch.colour,
                swatch.width,
                dash=swatch.dash,
                title=title,
                role="through-obstacle",
            )
        )
    return lines + arrows


def _arrowhead(points: list[Point], colour: RGB) -> Polygon | None:
    """A triangle at half the polyline's length (pixels), pointing the way it is driven."""
    lengths = [math.dist(a, b) for a, b in itertools.pairwise(points)]
    left = sum(lengths) / 2
    if left < 2 * ARROW_PX:
        return None
    edge = 0
    while edge < len(lengths) - 1 and left > lengths[edge]:
        left -= lengths[edge]
        edge += 1
    (x0, y0), (x1, y1), length = points[edge], points[edge + 1], lengths[edge]
    ux, uy = (x1 - x0) / length, (y1 - y0) / length
    x, y, r = x0 + ux * left, y0 + uy * left, ARROW_PX
    tip = (x + ux * r, y + uy * r)
    back_left = (x - ux * r - uy * r * 0.8, y - uy * r + ux * r * 0.8)
    back_right = (x - ux * r + uy * r * 0.8, y - uy * r - ux * r * 0.8)
    return Polygon((tip, back_left, back_right), colour, palette.BACKGROUND, 1.2, role="direction")


def _landmark_points(world: World, roadmap: Roadmap, nodes: Array) -> list[tuple[str, Point]]:
    return [
        (world.landmarks[name].name, _pt(nodes[roadmap.index(world.landmarks[name].node)]))
        for name in sorted(world.landmarks)
        if roadmap.has_node(world.landmarks[name].node)
    ]


def avoided_rings(
    world: World, roadmap: Roadmap, graph: MotionGraph | None, nodes: Array
) -> list[Avoided]:
    """One ring per distinct (landmark, radius) the program avoids, sorted, naming the
    commands that avoid it."""
    if graph is None:
        return []
    found: dict[tuple[str, float], list[tuple[Key, str]]] = {}
    for node in graph.nodes:
        if node.kind in (Kind.AVOID, Kind.AVOID_BEGIN) and node.landmark is not None:
            landmark = world.landmarks.get(normal_name(node.landmark))
            if landmark is not None and roadmap.has_node(landmark.node):
                key = (normal_name(node.landmark), node.radius or 0.0)
                where = (node.span.line, node.span.column)
                found.setdefault(key, []).append((where, _avoid_text(node, graph)))
    return [
        Avoided(
            name,
            _pt(nodes[roadmap.index(world.landmarks[name].node)]),
            max(radius, MIN_AVOID_RADIUS),
            tuple(texts),
        )
        for (name, radius), texts in sorted(found.items())
    ]


def _avoid_text(node: Node, graph: MotionGraph) -> str:
    """`5:1 avoid sign (next move)`, or for a block `4:1 avoid object within 3 m (lines 4-9)`."""
    where = f"{node.span.line}:{node.span.column} {node.text}"
    if node.kind is Kind.AVOID:
        return f"{where} (next move)"
    end = next(n for n in graph.nodes if n.kind is Kind.AVOID_END and n.scope == node.id)
    return f"{where} (lines {node.span.line}-{end.span.line})"


def _ring(avoided: Avoided) -> Line:
    steps = 64
    (u, v), r = avoided.centre, avoided.radius
    ring = tuple(
        (u + r * math.cos(2 * math.pi * k / steps), v + r * math.sin(2 * math.pi * k / steps))
        for k in range(steps + 1)
    )
    title = "; ".join(text for _, text in avoided.commands)
    return Line((ring,), AVOID.colour, AVOID.width, dash=AVOID.dash, title=title, role="avoid")


def _marker(swatch: Swatch, points: tuple[Point, ...], role: str, width: float) -> Marker:
    shape = swatch.shape or Shape.CIRCLE
    return Marker(points, shape, swatch.size, swatch.fill, swatch.colour, width, role=role)


def _legend_rows(
    world: World,
    roadmap: Roadmap,
    path: CompiledPath | None,
    listed: list[Command],
    title: str,
    avoided: list[Avoided],
    grid_step: float,
    through: int = 0,
) -> list[Row]:
    rows = [Row(title, bold=True)]
    pose = int(np.count_nonzero(roadmap.kinds == POSE_GRAPH) // 2)
    added = int(np.count_nonzero(roadmap.kinds == ADDED) // 2)
    rows.append(Row(f"{_count(roadmap.node_count, 'node')}, {_count(roadmap.edge_count, 'edge')}"))
    if path is not None:
        rows.append(Row(path.summary()))
        for command in listed[:MAX_COMMAND_ROWS]:
            still = _is_start(command.segments[0]) and not command.moves
            swatch = START if still else Swatch(command.colour)
            rows.append(Row(command.legend_text(), swatch))
        if len(listed) > MAX_COMMAND_ROWS:
            rows.append(Row(f"... and {len(listed) - MAX_COMMAND_ROWS} more commands"))
        if not any(row.swatch is START for row in rows):
            rows.append(Row("start", START))
        rows.append(Row("stop", STOP))
        if through:
            rows.append(Row(f"through an obstacle ({_count(through, 'step')})", THROUGH_OBSTACLE))
    rows.append(Row(f"pose-graph edge ({pose})", POSE_EDGE))
    rows.append(Row(f"added edge ({added})", ADDED_EDGE))
    if world.landmarks:
        rows.append(Row("landmark", LANDMARK))
    rows.extend(Row(text, AVOID) for _, text in sorted(c for a in avoided for c in a.commands))
    if world.map is not None:
        rows.append(Row("obstacle", Swatch(palette.OCCUPIED, width=8.0)))
    rows.append(Row(f"grid {grid_step:g} m", Swatch(palette.GRID, width=1.0)))
    return rows
