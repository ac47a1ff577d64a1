"""load_world: landmarks checked against the pose graph and rig, frames, caching."""

from __future__ import annotations

import os
from collections import OrderedDict
from pathlib import Path

import cv2
import numpy as np
import pytest

from navlang.diagnostics import DiagnosticError
from navlang.world import load
from navlang.world.config import load_config
from navlang.world.load import load_world, load_world_file

G2O = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 5 1 2 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
RIG = """cameras:
  - name: front
    width: 640
    height: 480
    K: [500, 500, 319.5, 239.5]
    R: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    t: [0, 0, 0]
  - name: back
    width: 320
    height: 240
    K: [250, 250, 159.5, 119.5]
    R: [[-1, 0, 0], [0, 1, 0], [0, 0, -1]]
    t: [0, 0, 0]
"""


def make_world(
    folder: Path,
    landmarks: str = "landmarks:\n  door: {keyframe: 1}\n",
    extra: str = "",
    *,
    rig: bool = False,
    grid: bool = False,
) -> Path:
    (folder / "pg.g2o").write_text(G2O)
    (folder / "lm.yaml").write_text(landmarks)
    lines = ["[world]", 'posegraph = "pg.g2o"', 'landmarks = "lm.yaml"']
    if rig:
        (folder / "rig.yaml").write_text(RIG)
        lines.append('rig = "rig.yaml"')
    if grid:
        cv2.imwrite(str(folder / "m.png"), np.full((20, 20), 254, np.uint8))
        (folder / "map.yaml").write_text("image: m.png\nresolution: 0.5\norigin: [-5, -5, 0]\n")
        lines.append('map = "map.yaml"')
    path = folder / "world.toml"
    path.write_text("\n".join(lines) + "\n" + extra)
    return path


def problems(path: Path) -> list[tuple[str, str, int | None, str]]:
    with pytest.raises(DiagnosticError) as caught:
        load_world_file(path)
    return [
        (
            d.code,
            Path(d.path).name if d.path else "",
            d.primary.span.line if d.primary else None,
            d.message,
        )
        for d in caught.value.diagnostics
    ]


def test_landmarks_get_their_nodes(tmp_path: Path) -> None:
    world = load_world_file(
        make_world(
            tmp_path,
            "landmarks:\n  door: {keyframe: 1, label: front door}\n"
            "  pillar: {keyframe: 99, node: 5}\n  sign: {node: 0}\n",
        )
    )
    assert {n: (lm.node, lm.keyframe, lm.line) for n, lm in world.landmarks.items()} == {
        "door": (1, 1, 2),
        "pillar": (5, 99, 3),
        "sign": (0, None, 4),
    }
    assert list(world.landmarks) == ["door", "pillar", "sign"]
    assert world.landmarks["door"].label == "front door"
    assert world.posegraph.positions.tolist() == [[0, 0, 0], [1, 0, 0], [1, 2, 0]]
    assert world.up == (0.0, 0.0, 1.0) and world.map is None and world.warnings == []


def test_unknown_keyframe_and_node(tmp_path: Path) -> None:
    path = make_world(tmp_path, "landmarks:\n  door: {keyframe: 7}\n  sign:\n    node: 8\n")
    assert problems(path) == [
        ("E335", "lm.yaml", 2, "keyframe `7` of landmark `door` is not a pose-graph vertex"),
        ("E335", "lm.yaml", 4, "node `8` of landmark `sign` is not in the pose graph"),
    ]


def test_every_file_reports_at_once(tmp_path: Path) -> None:
    path = make_world(tmp_path, "landmarks:\n  door: {keyframe: one}\n")
    (tmp_path / "pg.g2o").write_text("VERTEX_SE2 0 0 0\n")
    assert [(c, f, line) for c, f, line, _ in problems(path)] == [
        ("E332", "lm.yaml", 2),
        ("E311", "pg.g2o", 1),
    ]


def test_camera_and_box_checked_against_the_rig(tmp_path: Path) -> None:
    path = make_world(
        tmp_path,
        "landmarks:\n"
        "  a: {keyframe: 1, camera: 1, bbox: [30, 10, 300, 20]}\n"
        "  b: {keyframe: 1, camera: 2}\n"
        "  c: {keyframe: 1, bbox: [600, 10, 41, 20]}\n"
        "  d: {keyframe: 1, camera: 0, bbox: [600, 10, 40, 470]}\n",
        rig=True,
    )
    assert problems(path) == [
        ("E337", "lm.yaml", 2, "box of landmark `a` is outside the 320 x 240 image of camera 1"),
        ("E336", "lm.yaml", 3, "camera 2 of landmark `b` is not in the rig, which has 2 cameras"),
        ("E337", "lm.yaml", 4, "box of landmark `c` is outside the 640 x 480 image of camera 0"),
    ]


def test_map_from_world_and_up(tmp_path: Path) -> None:
    extra = 'up = "-y"\nmap_from_world = [[1,0,0,10],[0,0,1,0],[0,-1,0,0],[0,0,0,1]]\n'
    text = make_world(tmp_path, grid=True).read_text().replace("[world]\n", "[world]\n" + extra)
    (tmp_path / "world.toml").write_text(text)
    world = load_world_file(tmp_path / "world.toml")
    # (x, y, z) -> (x + 10, z, -y)
    assert world.posegraph.positions.tolist() == [[10, 0, 0], [11, 0, 0], [11, 0, -2]]
    assert world.up == (0.0, 0.0, 1.0)
    assert world.map is not None and world.map.grid.shape == (20, 20)


def test_up_must_map_to_z_with_a_map(tmp_path: Path) -> None:
    path = make_world(tmp_path, grid=True)
    path.write_text(path.read_text().replace("[world]\n", '[world]\nup = "-y"\n'))
    [(code, name, line, message)] = problems(path)
    assert (code, name, line) == ("E340", "world.toml", 2)  # the `up` line
    assert message.startswith("`map_from_world` takes the up axis `-y` to (0, -1, 0), not to +z")
    path.write_text(
        path.read_text().replace(
            'up = "-y"\n', "map_from_world = [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n"
        )
    )
    [(code, name, line, message)] = problems(path)
    assert (code, name, line) == ("E340", "world.toml", 2)
    assert message.startswith("`map_from_world` must be rigid")


def test_without_a_map_up_is_carried_into_the_frame(tmp_path: Path) -> None:
    path = make_world(tmp_path, extra="")
    path.write_text(path.read_text().replace("[world]\n", '[world]\nup = "-y"\n'))
    assert load_world_file(path).up == (0.0, -1.0, 0.0)


def test_one_load_per_world(tmp_path: Path) -> None:
    path = make_world(tmp_path)
    first = load_world(load_config(path))
    assert load_world(load_config(path)) is first
    assert load_world_file(tmp_path / ".." / tmp_path.name / "world.toml") is first
    (tmp_path / "lm.yaml").write_text("landmarks:\n  exit: {keyframe: 5}\n")
    stat = (tmp_path / "lm.yaml").stat()
    os.utime(tmp_path / "lm.yaml", ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    again = load_world(load_config(path))
    assert again is not first and list(again.landmarks) == ["exit"]


def test_the_memo_is_bounded_by_its_worlds_bytes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(load, "_CACHE", OrderedDict())
    paths = []
    for name in ("a", "b", "c", "d"):
        (tmp_path / name).mkdir()
        paths.append(make_world(tmp_path / name, grid=True))
    worlds = [load_world(load_config(path)) for path in paths[:3]]
    assert all(load_world(load_config(p)) is w for p, w in zip(paths, worlds, strict=False))
    monkeypatch.setattr(load, "CACHE_MB", 1e-6)  # below one world's arrays
    newest = load_world(load_config(paths[3]))
    assert list(load._CACHE.values()) == [newest]  # the newest stays, whatever its size
    assert load_world(load_config(paths[0])) is not worlds[0]


def test_warnings_are_carried(tmp_path: Path) -> None:
    path = make_world(tmp_path)
    (tmp_path / "pg.g2o").write_text(G2O + "FIX 0\n")
    assert [w.code for w in load_world_file(path).warnings] == ["W311"]
