"""Pictures drawn from an in-memory world: what lands at which pixel, and both backends
drawing the same scene."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
import render_fixtures as F

from navlang.lang.motion import Edge, Kind, MotionGraph, Node
from navlang.render import palette
from navlang.render.lanes import Lanes
from navlang.render.picture import command_colours, path_scene, roadmap_scene
from navlang.render.png import draw, render_png
from navlang.render.project import Plane, map_raster
from navlang.render.scene import Line, Scene, Text
from navlang.render.svg import number, render_svg
from navlang.roadmap.build import build_from_arrays
from navlang.source import Span
from navlang.world.model import OccupancyMap, PoseGraph
from navlang.world.settings import RoadmapParams


def _scene(**kwargs: object) -> Scene:
    world = F.world(**kwargs)  # type: ignore[arg-type]
    return path_scene(world, F.roadmap(world), F.path(world), title="demo.nav")


def _near(image: np.ndarray, xy: tuple[float, float], colour: tuple[int, int, int]) -> bool:
    """Whether some pixel within 2 px of `xy` has exactly `colour`."""
    x, y = round(xy[0]), round(xy[1])
    patch = image[y - 2 : y + 3, x - 2 : x + 3].reshape(-1, 3)
    return bool((patch == np.array(colour, dtype=np.uint8)).all(axis=1).any())


def test_same_input_gives_the_same_bytes() -> None:
    assert render_png(_scene()) == render_png(_scene())
    assert render_svg(_scene()) == render_svg(_scene())


def test_picture_size_is_readme_sized() -> None:
    scene = _scene()
    image = draw(scene)
    assert image.shape == (scene.view.height, scene.view.width, 3)
    assert 1200 <= scene.view.width <= 1600
    png = render_png(scene)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert (width, height) == (scene.view.width, scene.view.height)


def test_segments_are_drawn_in_their_command_colours_where_the_waypoints_are() -> None:
    world = F.world()
    path = F.path(world)
    scene = path_scene(world, F.roadmap(world), path, title="demo.nav")
    image = draw(scene)
    colours = command_colours(None, path)
    plane = Plane.facing(world.up)
    first_leg = path.segments[1]  # go to pillar, iteration 1: drawn on the roadmap edges
    colour = colours[(first_leg.line, first_leg.column)]
    for index in (3, 7, 11):
        a = plane.project(path.waypoints[index].position)[0]
        b = plane.project(path.waypoints[index + 1].position)[0]
        middle = scene.view.to_px(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2))
        assert _near(image, middle, colour), index
    sign_leg = path.segments[2]
    a = plane.project(path.waypoints[20].position)[0]
    assert _near(image, scene.view.to_px((a[0], a[1])), colours[(sign_leg.line, sign_leg.column)])
    assert colours[(sign_leg.line, sign_leg.column)] != colour


def test_map_cells_honour_origin_resolution_and_yaw() -> None:
    scene = _scene()
    image = draw(scene)
    assert _near(image, scene.view.to_px(F.OBSTACLE), palette.OCCUPIED)
    # The unknown band is the bottom rows of the rotated grid: at the map's own lower-left
    # corner, 0.4 m into the grid along its rotated axes.
    corner = (
        F.ORIGIN[0] + 2.0 * np.cos(F.YAW) - 0.4 * np.sin(F.YAW),
        F.ORIGIN[1] + 2.0 * np.sin(F.YAW) + 0.4 * np.cos(F.YAW),
    )
    assert _near(image, scene.view.to_px(corner), palette.UNKNOWN)
    # A free cell between the corridor and the obstacle stays white.
    assert _near(image, scene.view.to_px((4.0, 5.5)), palette.FREE)


def test_svg_has_one_element_per_segment_with_its_command_as_title() -> None:
    world = F.world()
    path = F.path(world)
    text = render_svg(path_scene(world, F.roadmap(world), path, title="demo.nav"))
    titles = re.findall(r'<path class="segment" [^>]*><title>([^<]*)</title></path>', text)
    moving = [s for s in path.segments if s.end != s.start]
    assert titles == [
        f"{s.line}:{s.column} {s.command} (iteration {s.iterations[0]})" for s in moving
    ]
    assert text.count('class="segment"') == len(moving)
    assert text.startswith('<?xml version="1.0" encoding="UTF-8"?>\n<svg ')
    assert text.endswith("</svg>\n")
    assert 'class="map" transform="matrix(' in text


def test_roadmap_only_draws_roadmap_and_landmarks_but_no_path() -> None:
    world = F.world()
    scene = roadmap_scene(world, F.roadmap(world), title="demo roadmap")
    roles = {item.role for item in scene.items}
    assert {"roadmap-pose-graph", "roadmap-added", "node", "landmark", "label"} <= roles
    assert not roles & {"segment", "start", "stop", "direction"}
    labels = sorted(item.text for item in scene.items if item.role == "label")  # type: ignore[union-attr]
    assert labels == sorted(world.landmarks)
    text = render_svg(scene)
    assert 'stroke-dasharray="5 3"' in text  # added edges look different from pose-graph ones


def test_without_a_map_the_picture_frames_the_roadmap() -> None:
    scene = _scene(with_map=False)
    assert not any(item.role == "map" for item in scene.items)
    assert scene.view.u_min == pytest.approx(-1.0)  # 1 m of margin around the nodes


@pytest.mark.parametrize(
    ("up", "right", "page_up"),
    [
        ((0.0, 0.0, 1.0), (1, 0, 0), (0, 1, 0)),
        ((0.0, 0.0, -1.0), (1, 0, 0), (0, -1, 0)),
        ((0.0, -1.0, 0.0), (1, 0, 0), (0, 0, 1)),
    ],
)
def test_the_plane_is_seen_from_above(
    up: tuple[float, float, float], right: tuple, page_up: tuple
) -> None:
    plane = Plane.facing(up)
    assert plane.axes.tolist() == [list(map(float, right)), list(map(float, page_up))]
    assert np.cross(plane.axes[0], plane.axes[1]).tolist() == list(up)


def test_height_is_dropped_in_a_y_up_world() -> None:
    plane = Plane.facing((0.0, 1.0, 0.0))
    assert plane.project([(3.0, 5.0, 7.0)]).tolist() == [[3.0, -7.0]]


def test_later_traversals_of_an_edge_get_their_own_lane() -> None:
    lanes = Lanes(0.5)
    first = lanes.offset([1, 2, 3], [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)])
    back = lanes.offset([3, 2], [(2.0, 0.0), (1.0, 0.0)])
    again = lanes.offset([2, 3], [(1.0, 0.0), (2.0, 0.0)])
    assert first == ((0.0, 0.0), (1.0, 0.0), (2.0, 0.0))
    # right of the edge seen from node 2 (south), then left of it (north)
    assert back == ((2.0, -0.5), (1.0, -0.5))
    assert again == ((1.0, 0.5), (2.0, 0.5))


def test_svg_numbers_are_short_and_stable() -> None:
    assert [number(v) for v in (1.0, -0.0001, 2.345, 10.5, -3.2)] == [
        "1",
        "0",
        "2.35",
        "10.5",
        "-3.2",
    ]


def test_thin_walls_survive_a_small_scale() -> None:
    """A one-cell wall in a 100 m map drawn at a few pixels per metre: blocks of cells are
    merged with obstacles winning, so the wall still darkens the pixels it runs through."""
    grid = np.zeros((2000, 2000), dtype=np.int8)
    grid[:, 1001] = 100  # a wall 5 cm thick at x = 50.05 m
    occupancy_map = OccupancyMap(Path("big.yaml"), Path("big.pgm"), 0.05, (0.0, 0.0, 0.0), grid)
    raster = map_raster(occupancy_map, Plane.facing((0.0, 0.0, 1.0)), 10.0)
    assert raster.classes.shape == (1000, 1000)  # 0.5 px cells: merged two by two
    assert (raster.classes[:, 500] == 1).all() and (raster.classes[:, 501] == 0).all()
    affine = np.array(raster.affine)
    assert affine @ [500, 0, 1] == pytest.approx([50.05, 0.05])  # centre of cells 1000-1001

    world = dataclasses.replace(F.world(with_map=False), map=occupancy_map)
    scene = roadmap_scene(world, F.roadmap(world), title="big")
    image = draw(scene).astype(int)
    for v in (10.0, 30.0, 70.0):
        x, y = scene.view.to_px((50.05, v))
        row = image[round(y), round(x) - 2 : round(x) + 3].sum(axis=1)
        assert row.min() < 3 * 200, v  # darker than the free background (white)


def test_a_much_driven_edge_stays_within_five_lanes() -> None:
    lanes = Lanes(1.0)
    ys = {lanes.offset([1, 2], [(0.0, 0.0), (1.0, 0.0)])[0][1] for _ in range(50)}
    assert ys == {0.0, 1.0, -1.0, 2.0, -2.0}


def test_avoided_landmarks_get_a_ring_and_a_legend_row() -> None:
    world = F.world()
    span = Span("demo.nav", 2, 1, 2, 11, 14, 24)
    graph = MotionGraph(
        "demo.nav",
        0,
        (
            Node(0, Kind.START, Span("demo.nav", 1, 1, 1, 14, 0, 13), "start at door", "door"),
            Node(1, Kind.AVOID, span, "avoid sign", "sign"),
        ),
        (Edge(0, 1),),
    )
    scene = path_scene(world, F.roadmap(world), F.path(world), title="demo.nav", graph=graph)
    rings = [i for i in scene.items if isinstance(i, Line) and i.role == "avoid"]
    assert [r.title for r in rings] == ["2:1 avoid sign (next move)"]
    centre = world.posegraph.positions[26][:2]  # the sign's node
    radii = {round(float(np.hypot(u - centre[0], v - centre[1])), 9) for u, v in rings[0].parts[0]}
    assert radii == {0.4}
    legend = [i.text for i in scene.items if isinstance(i, Text) and i.role == "legend"]
    assert "2:1 avoid sign (next move)" in legend


@pytest.mark.parametrize("length", [0.0, 3.0, 400.0])
def test_pictures_of_any_world_size_are_readme_sized(length: float) -> None:
    """A single node, a short corridor and a 400 m one all give 1200-1600 px wide pictures."""
    ids = np.array([1, 2], dtype=np.int64)
    positions = np.array([[0.0, 0.0, 0.0], [0.0, length, 0.0]])
    world = dataclasses.replace(
        F.world(with_map=False),
        posegraph=PoseGraph(Path("p.g2o"), ids, positions, np.array([[1, 2]])),
        landmarks={},
    )
    roadmap = build_from_arrays(ids, positions, np.array([[1, 2]]), RoadmapParams())
    scene = roadmap_scene(world, roadmap, title="corridor")
    assert 1200 <= scene.view.width <= 1600
    assert scene.view.height <= 1100
