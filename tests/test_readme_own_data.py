"""The README's "Your own data" section, run as written: its `world.toml` blocks, its tour and
its commands, from a pose graph to a Nav2 waypoint file. On a copied TUM trajectory and on
intel.g2o from ../shared/datasets (skipped when absent) and on a small generated world with a
ROS map (always)."""

from __future__ import annotations

import json
import math
import re
import shlex
import shutil
from pathlib import Path

import cv2
import numpy as np
import pytest
from ruamel.yaml import YAML

from navlang import cli
from navlang.world.toml_edit import with_world_key

ROOT = Path(__file__).resolve().parent.parent
DATASETS = ROOT.parent / "shared" / "datasets"
BLOCK = re.compile(r"^```[a-z]*\n(.*?)^```", re.S | re.M)


def _section() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("## Your own data\n")
    end = text.index("\n## ", start + 1)
    return text[start:end]


SECTION = _section()
BLOCKS = BLOCK.findall(SECTION)


def block(first_line: str) -> str:
    (found,) = [b for b in BLOCKS if b.startswith(first_line)]
    return found


WORLD_G2O = block("# world.toml for a g2o pose graph (")
WORLD_TUM = block("# world.toml for a TUM trajectory")
WORLD_MAP = block("# world.toml for a g2o pose graph with a ROS map")
LANDMARKS = block("# landmarks.yaml")
TOUR = block("# tour.nav")
(COMMANDS,) = [
    b.splitlines() for b in BLOCKS if all(line.startswith("navlang ") for line in b.splitlines())
]


def test_the_section_is_short() -> None:
    # At most five commands from a trajectory file to the Nav2 waypoint file.
    assert 1 < len(COMMANDS) <= 5
    assert COMMANDS[-1] == "navlang compile tour.nav --format nav2-yaml"


def run(folder: Path, commands: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    for line in commands:
        code = cli.main(shlex.split(line)[1:])
        captured = capsys.readouterr()
        assert code == 0, f"`{line}` in {folder} exited {code}\n{captured.err}"


def waypoints(folder: Path) -> list[list[float]]:
    data = YAML(typ="safe").load((folder / "tour.waypoints.yaml").read_text(encoding="utf-8"))
    return [w["pose"] for w in data["waypoints"].values()]


def follow_the_section(
    folder: Path, world_toml: str, monkeypatch: pytest.MonkeyPatch, capsys
) -> list[list[float]]:
    (folder / "world.toml").write_text(world_toml, encoding="utf-8")
    (folder / "tour.nav").write_text(TOUR, encoding="utf-8")
    monkeypatch.chdir(folder)
    run(folder, COMMANDS, capsys)
    assert (folder / "ids.png").exists()
    found = waypoints(folder)
    assert len(found) >= 3
    assert found[0] == found[-1]  # start at dock ... stop at dock
    return found


def copied(tmp_path: Path, source: Path, name: str) -> Path:
    if not source.exists():
        pytest.skip(f"{source} not present (../shared/datasets)")
    folder = tmp_path / "mine"
    folder.mkdir()
    shutil.copy(source, folder / name)
    return folder


def test_a_tum_trajectory_in_the_camera_frame(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    source = DATASETS / "posegraphs" / "trajectories" / "fr2_desk_ORB_kf_mono.txt"
    folder = copied(tmp_path, source, "trajectory.txt")
    found = follow_the_section(folder, WORLD_TUM, monkeypatch, capsys)
    # The map plane is the camera's x-z plane: a pose's height is minus its camera y.
    first = np.loadtxt(source, max_rows=1)
    assert np.allclose(found[0][:2], [first[1], first[3]], atol=1e-5)


def test_intel_g2o(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = copied(tmp_path, DATASETS / "posegraphs" / "intel.g2o", "posegraph.g2o")
    found = follow_the_section(folder, WORLD_G2O, monkeypatch, capsys)
    assert found[0][:2] == [0.0, 0.0]  # vertex 0 of intel.g2o sits at the origin


def _generated(folder: Path) -> list[tuple[float, float]]:
    """A 6 m x 4 m corridor loop around a block, driven at 0.4 m steps (50 keyposes), in a
    walled 10 m x 8 m map."""
    corners = [(0.0, 0.0), (6.0, 0.0), (6.0, 4.0), (0.0, 4.0)]
    points: list[tuple[float, float]] = []
    for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1], strict=True):
        steps = round(math.dist((x0, y0), (x1, y1)) / 0.4)
        points += [(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps) for i in range(steps)]
    lines = [f"VERTEX_SE2 {i} {x:.3f} {y:.3f} 0" for i, (x, y) in enumerate(points)]
    n = len(points)
    lines += [f"EDGE_SE2 {i} {(i + 1) % n} 0.4 0 0 1 0 0 1 0 1" for i in range(n)]
    folder.mkdir()
    (folder / "posegraph.g2o").write_text("\n".join(lines) + "\n")
    cells = np.full((160, 200), 254, dtype=np.uint8)  # 0.05 m cells, origin (-2, -2)
    cells[:4, :] = cells[-4:, :] = cells[:, :4] = cells[:, -4:] = 0
    cells[160 - 100 : 160 - 60, 60:100] = 0  # the block: x 1..3, y 1..3 (image rows flipped)
    cv2.imwrite(str(folder / "map.pgm"), cells)
    (folder / "map.yaml").write_text(
        "image: map.pgm\nresolution: 0.05\norigin: [-2.0, -2.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    return points


def test_a_generated_world_with_a_ros_map(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    points = _generated(tmp_path / "mine")
    found = follow_the_section(tmp_path / "mine", WORLD_MAP, monkeypatch, capsys)
    assert found[0][:2] == [0.0, 0.0]
    assert any(math.dist(p[:2], points[40]) < 1e-6 for p in found)


def test_the_hand_written_landmark_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "mine"
    points = _generated(folder)
    world = with_world_key(WORLD_MAP, "landmarks", "landmarks.yaml")
    (folder / "world.toml").write_text(world, encoding="utf-8")
    (folder / "landmarks.yaml").write_text(LANDMARKS, encoding="utf-8")
    (folder / "tour.nav").write_text(TOUR, encoding="utf-8")
    monkeypatch.chdir(folder)
    run(folder, [COMMANDS[-1]], capsys)
    found = waypoints(folder)
    assert any(math.dist(p[:2], points[40]) < 1e-6 for p in found)


def test_the_hand_written_json_pose_graph(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    text = SECTION.split("navlang JSON with positions instead of camera poses:\n", 1)[1]
    inline = " ".join(text.split("`")[1].split())
    (tmp_path / "posegraph.json").write_text(inline)
    (tmp_path / "world.toml").write_text('[world]\nposegraph = "posegraph.json"\n')
    monkeypatch.chdir(tmp_path)
    assert cli.main(["roadmap", "--near", "2.5,0", "-n", "1", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)[0]["node"] == 1
