"""A y-up world (a TUM camera-frame trajectory, ORB-SLAM's fr2/desk keyframes) through every
2-D output: refused with the `map_from_world` line to add, then written in the floor plane
once that line is there."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from navlang.cli import main
from navlang.world.plane import map_from_world_line

TRAJECTORY = "posegraphs/trajectories/fr2_desk_ORB_kf_mono.txt"
PATH_FORMATS = {"geojson": "g.geojson", "nav2-yaml": "w.yaml", "ros-path": "r.json"}


def camera_world(folder: Path, trajectory: Path, *, plane: bool) -> Path:
    folder.mkdir()
    lines = [
        "[world]",
        f"posegraph = {json.dumps(trajectory.as_posix())}",
        'landmarks = "landmarks.yaml"',
        'up = "-y"',  # camera frame: y points down
    ]
    if plane:
        lines.append(map_from_world_line("-y"))
    # Keyframes are centimetres apart: a short radius keeps the path on the trajectory.
    lines += ["[roadmap]", "radius = 0.03"]
    (folder / "world.toml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (folder / "landmarks.yaml").write_text(
        "landmarks:\n  desk:\n    node: 0\n  chair:\n    node: 150\n", encoding="utf-8"
    )
    (folder / "run.nav").write_text("start at desk\ngo to chair\n", encoding="utf-8")
    return folder


@pytest.fixture
def trajectory(datasets: Path) -> Path:
    return datasets / TRAJECTORY


@pytest.mark.parametrize("fmt", sorted(PATH_FORMATS))
def test_path_formats_refuse_a_world_without_a_plane(
    trajectory: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], fmt: str
) -> None:
    world = camera_world(tmp_path / "w", trajectory, plane=False)
    out = tmp_path / PATH_FORMATS[fmt]
    code = main(["compile", str(world / "run.nav"), "--format", fmt, "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 1 and not out.exists()
    assert "error[E340]" in err and f"`--format {fmt}` is 2-D" in err
    assert map_from_world_line("-y") in err


def test_the_route_export_refuses_a_world_without_a_plane(
    trajectory: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = camera_world(tmp_path / "w", trajectory, plane=False)
    out = tmp_path / "route.geojson"
    assert main(["roadmap", "--world", str(world), "--export", str(out)]) == 1
    assert not out.exists()
    assert map_from_world_line("-y") in capsys.readouterr().err


def test_json_and_csv_need_no_plane(trajectory: Path, tmp_path: Path) -> None:
    world = camera_world(tmp_path / "w", trajectory, plane=False)
    for fmt in ("json", "csv"):
        out = tmp_path / f"p.{fmt}"
        assert main(["compile", str(world / "run.nav"), "--format", fmt, "-o", str(out)]) == 0


def _floor(trajectory: Path) -> np.ndarray:
    """The trajectory's (x, z): the floor plane of a camera frame whose y points down."""
    data = np.loadtxt(trajectory)
    return data[:, [1, 3]]


def test_every_2d_output_is_in_the_floor_plane_with_the_line(
    trajectory: Path, tmp_path: Path
) -> None:
    world = camera_world(tmp_path / "w", trajectory, plane=True)
    floor = _floor(trajectory)
    route = tmp_path / "route.geojson"
    assert main(["roadmap", "--world", str(world), "--export", str(route)]) == 0
    features = json.loads(route.read_text(encoding="utf-8"))["features"]
    nodes = {f["properties"]["id"]: f["geometry"]["coordinates"] for f in features[:157]}
    assert np.allclose([nodes[i] for i in range(157)], floor, atol=1e-12)
    for edge in features[157:]:
        (x1, y1), (x2, y2) = edge["geometry"]["coordinates"]
        assert edge["properties"]["cost"] == pytest.approx(math.hypot(x2 - x1, y2 - y1), 1e-12)

    outputs = {}
    for fmt, name in PATH_FORMATS.items():
        out = tmp_path / name
        assert main(["compile", str(world / "run.nav"), "--format", fmt, "-o", str(out)]) == 0
        outputs[fmt] = out.read_text(encoding="utf-8")
    line = json.loads(outputs["geojson"])["features"][0]["geometry"]["coordinates"]
    waypoints = yaml.safe_load(outputs["nav2-yaml"])["waypoints"]
    poses = json.loads(outputs["ros-path"])["poses"]
    assert len(line) == len(waypoints) == len(poses) > 2
    for i, (x, y) in enumerate(line):
        assert waypoints[f"waypoint{i}"]["pose"][:2] == [x, y]
        assert [poses[i]["pose"]["position"][k] for k in "xy"] == [x, y]
    start, end = line[0], line[-1]
    assert np.allclose(start, floor[0], atol=1e-6) and np.allclose(end, floor[150], atol=1e-6)
