"""Path file writers: a golden file per format, and the properties each format promises."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import pytest
from compile_fixtures import go, left, loop, lower, make_roadmap, make_world, start, stop
from ruamel.yaml import YAML

from navlang.compile.execute import execute
from navlang.compile.path import CompiledPath, Waypoint
from navlang.compile.writers import SUFFIXES, WRITERS, WriteContext, headings, orientation

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "compile" / "formats"
CONTEXT = WriteContext("../programs/tour.nav", "../world/world.toml")


def tour() -> CompiledPath:
    # An L-shaped corridor with a side branch, off the grid so rounding shows.
    positions = [
        (0.0, 0.0, 0.0),
        (1.0 / 3.0, 0.0, 0.0),
        (1.0, 0.25, 0.0),
        (1.0, 1.5, 0.1),
        (2.0, 0.25, 0.0),
        (-1e-9, 2.0, 0.0),
    ]
    edges = [(0, 1), (1, 2), (2, 3), (2, 4), (3, 5)]
    roadmap = make_roadmap(positions, edges, [7, 3, 12, 40, 41, 5])
    world = make_world({"door": 7, "corner": 12, "lab": 40, "store": 41, "far": 5})
    program = [
        start("door"),
        go("corner"),
        left("corner"),
        go("lab"),
        loop(2, [go("store"), go("corner")]),
        stop("far"),
    ]
    result = execute(lower(program), world, roadmap)
    assert result.path is not None, result.diagnostics
    return result.path


@pytest.mark.parametrize("fmt", sorted(WRITERS))
def test_format_golden(fmt: str, golden) -> None:  # type: ignore[no-untyped-def]
    golden.check(GOLDEN / f"tour{SUFFIXES[fmt]}", WRITERS[fmt](tour(), CONTEXT))


@pytest.mark.parametrize("fmt", sorted(WRITERS))
def test_every_format_ends_with_one_newline_and_has_no_cr(fmt: str) -> None:
    text = WRITERS[fmt](tour(), CONTEXT)
    assert text.endswith("\n") and not text.endswith("\n\n") and "\r" not in text


def test_json_schema_and_rounding() -> None:
    text = WRITERS["json"](tour(), CONTEXT)
    data = json.loads(text)
    assert list(data) == [
        "format",
        "program",
        "world",
        "frame",
        "length",
        "duration",
        "waypoints",
        "segments",
        "actions",
    ]
    assert data["format"] == "navlang.path/2"
    assert data["program"] == "../programs/tour.nav" and data["world"] == "../world/world.toml"
    assert list(data["waypoints"][0]) == ["node", "position", "landmark"]
    assert list(data["segments"][0]) == [
        "command",
        "line",
        "column",
        "iterations",
        "landmark",
        "from",
        "to",
        "length",
        "duration",
    ]
    assert data["waypoints"][1]["position"] == [0.333333, 0.0, 0.0]
    # -1e-9 rounds to 0.0, never to -0.0.
    assert "-0.0" not in text
    segs = data["segments"]
    assert [s["command"] for s in segs][:2] == ["start at door", "go to corner"]
    assert segs[0]["from"] == segs[0]["to"] == 0 and segs[0]["length"] == 0.0
    assert [s["iterations"] for s in segs if s["command"] == "go to store"] == [[1], [2]]
    for s in segs:
        assert 0 <= s["from"] <= s["to"] < len(data["waypoints"])
    assert data["length"] == pytest.approx(sum(s["length"] for s in segs), abs=1e-5)


def test_csv_has_a_header_and_one_row_per_waypoint() -> None:
    path = tour()
    rows = list(csv.reader(io.StringIO(WRITERS["csv"](path, CONTEXT))))
    assert rows[0] == [
        "index",
        "node",
        "x",
        "y",
        "z",
        "landmark",
        "kind",
        "command",
        "line",
        "duration",
    ]
    assert len(rows) == len(path.waypoints) + 1
    assert rows[1][:7] == ["0", "7", "0.0", "0.0", "0.0", "door", "waypoint"]


def test_geojson_is_a_linestring_and_landmark_points_in_map_metres() -> None:
    path = tour()
    data = json.loads(WRITERS["geojson"](path, CONTEXT))
    assert data["type"] == "FeatureCollection"
    assert data["navlang"]["units"] == "m" and "not longitude" in data["navlang"]["coordinates"]
    line, *points = data["features"]
    assert line["geometry"]["type"] == "LineString"
    assert len(line["geometry"]["coordinates"]) == len(path.waypoints)
    assert {p["properties"]["name"] for p in points} == {"door", "corner", "lab", "store", "far"}


def test_nav2_yaml_faces_the_next_waypoint() -> None:
    path = tour()
    data = YAML(typ="safe").load(WRITERS["nav2-yaml"](path, CONTEXT))
    points = data["waypoints"]
    assert list(points) == [f"waypoint{i}" for i in range(len(path.waypoints))]
    for i in range(len(path.waypoints) - 1):
        w, x, y, z = points[f"waypoint{i}"]["orientation"]
        assert x == y == 0.0 and math.isclose(w * w + z * z, 1.0, abs_tol=1e-5)
        a, b = path.waypoints[i].position, path.waypoints[i + 1].position
        want = math.atan2(b[1] - a[1], b[0] - a[0])
        assert math.isclose(2 * math.atan2(z, w), want, abs_tol=1e-5) or math.isclose(
            abs(2 * math.atan2(z, w) - want), 2 * math.pi, abs_tol=1e-5
        )
        assert points[f"waypoint{i}"]["pose"] == [round(c, 6) + 0.0 for c in a]


def test_ros_path_is_a_nav_msgs_path() -> None:
    data = json.loads(WRITERS["ros-path"](tour(), CONTEXT))
    assert data["header"]["frame_id"] == "map"
    pose = data["poses"][0]
    assert pose["header"]["frame_id"] == "map"
    assert list(pose["pose"]) == ["position", "orientation"]
    assert list(pose["pose"]["orientation"]) == ["x", "y", "z", "w"]


def test_heading_of_a_path_that_never_moves_and_of_the_last_waypoint() -> None:
    up = (0.0, 0.0, 1.0)
    still = (Waypoint(1, (0.0, 0.0, 0.0), "a"), Waypoint(2, (0.0, 0.0, 5.0), None))
    assert headings(still, up) == [(1.0, 0.0, 0.0)] * 2  # a move along up is no heading
    moving = (*still, Waypoint(3, (0.0, 1.0, 0.0), "b"))
    assert headings(moving, up) == [(0.0, 1.0, 0.0)] * 3
    assert headings(still, (1.0, 0.0, 0.0)) == [(0.0, 0.0, 1.0)] * 2  # up x: the move counts
    parked = (Waypoint(1, (2.0, 0.0, 0.0), "a"), Waypoint(2, (7.0, 0.0, 0.0), None))
    assert headings(parked, (1.0, 0.0, 0.0)) == [(0.0, 1.0, 0.0)] * 2  # x is up: face +y


def _rotate(q: tuple[float, float, float, float], v: tuple[float, ...]) -> list[float]:
    w, x, y, z = q
    matrix = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return [sum(matrix[i][j] * v[j] for j in range(3)) for i in range(3)]


@pytest.mark.parametrize(
    "up", [(0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, -1.0)]
)
@pytest.mark.parametrize("angle", [0.0, 0.3, 1.5707963, 2.9, 3.14159265, -2.0])
def test_orientation_points_x_along_the_heading_and_z_up(
    up: tuple[float, float, float], angle: float
) -> None:
    # A heading in the plane perpendicular to up, at `angle` from some axis in that plane.
    a = (0.0, 1.0, 0.0) if abs(up[1]) < 0.5 else (1.0, 0.0, 0.0)
    b = (up[1] * a[2] - up[2] * a[1], up[2] * a[0] - up[0] * a[2], up[0] * a[1] - up[1] * a[0])
    heading = tuple(math.cos(angle) * p + math.sin(angle) * q for p, q in zip(a, b, strict=True))
    q = orientation(heading, up)  # type: ignore[arg-type]
    assert q[0] >= 0 and math.isclose(sum(c * c for c in q), 1.0, abs_tol=1e-5)
    assert _rotate(q, (1.0, 0.0, 0.0)) == pytest.approx(heading, abs=1e-5)
    assert _rotate(q, (0.0, 0.0, 1.0)) == pytest.approx(up, abs=1e-5)


def test_orientation_about_z_is_the_yaw() -> None:
    for yaw in (0.0, 0.5, -1.0, 2.5, -3.0, math.pi):
        q = orientation((math.cos(yaw), math.sin(yaw), 0.0), (0.0, 0.0, 1.0))
        assert q == pytest.approx((math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)), abs=1e-6)


def test_ros_path_in_a_y_up_world_turns_about_y() -> None:
    path = CompiledPath(
        "p.nav",
        "map",
        (Waypoint(1, (0.0, 0.0, 0.0), "a"), Waypoint(2, (0.0, 3.0, -2.0), "b")),
        (),
        (0.0, 1.0, 0.0),
    )
    data = json.loads(WRITERS["ros-path"](path, CONTEXT))
    o = data["poses"][0]["pose"]["orientation"]
    q = (o["w"], o["x"], o["y"], o["z"])
    assert _rotate(q, (1.0, 0.0, 0.0)) == pytest.approx([0.0, 0.0, -1.0], abs=1e-5)
    assert _rotate(q, (0.0, 0.0, 1.0)) == pytest.approx([0.0, 1.0, 0.0], abs=1e-5)


def test_empty_path_writes_valid_files() -> None:
    empty = CompiledPath("p.nav", "map", (), ())
    assert json.loads(WRITERS["json"](empty, CONTEXT))["waypoints"] == []
    assert YAML(typ="safe").load(WRITERS["nav2-yaml"](empty, CONTEXT)) == {"waypoints": {}}
    assert json.loads(WRITERS["ros-path"](empty, CONTEXT))["poses"] == []


def test_json_escapes_landmark_names_and_keeps_unicode() -> None:
    odd = CompiledPath(
        "p.nav",
        "map",
        (Waypoint(1, (0.1 + 0.2, -0.0, 1e-7), 'say "hi"'), Waypoint(2, (1.0, 2.0, 3.0), "café")),
        (),
    )
    text = WRITERS["json"](odd, CONTEXT)
    data = json.loads(text)
    assert [w["landmark"] for w in data["waypoints"]] == ['say "hi"', "café"]
    assert data["waypoints"][0]["position"] == [0.3, 0.0, 0.0]
    assert "café" in text and "-0.0" not in text
