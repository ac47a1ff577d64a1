"""`roadmap --near` and `roadmap --corners`: finding node ids from coordinates."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from navlang.cli import main
from navlang.roadmap.build import build_roadmap
from navlang.roadmap.lookup import corners, near
from navlang.world.config import load_config
from navlang.world.load import load_world
from navlang.world.nearest import nearest

OFFICE = Path(__file__).resolve().parents[2] / "programs" / "office"


def test_nearest_breaks_ties_by_id_and_reads_two_numbers_in_the_plane() -> None:
    ids = np.array([5, 2, 9], dtype=np.int64)
    positions = np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 0, 7.0]])
    assert nearest(ids, positions, (0.0, 0.0), 3) == [(9, 0.0), (2, 1.0), (5, 1.0)]
    assert nearest(ids, positions, (0.0, 0.0, 0.0), 1) == [(2, 1.0)]


def _l_shaped_world(folder: Path, spacing: float, jitter: float) -> Path:
    """A drive east along y = 0 for 4 m, then north for 4 m (a left turn at (4, 0)), at
    `spacing` metres with seeded sideways noise of `jitter` metres."""
    rng = np.random.default_rng(3)
    steps = round(4 / spacing)
    points = [(i * spacing, 0.0) for i in range(steps)] + [
        (4.0, i * spacing) for i in range(steps + 1)
    ]
    lines = []
    for vid, (x, y) in enumerate(points):
        dx, dy = rng.normal(0.0, jitter, 2) if jitter else (0.0, 0.0)
        lines.append(f"VERTEX_SE2 {vid} {x + dx:.4f} {y + dy:.4f} 0")
    for vid in range(len(points) - 1):
        lines.append(f"EDGE_SE2 {vid} {vid + 1} 0 0 0 1 0 0 1 0 1")
    folder.mkdir()
    (folder / "pg.g2o").write_text("\n".join(lines) + "\n")
    (folder / "world.toml").write_text('[world]\nposegraph = "pg.g2o"\n')
    return folder / "world.toml"


@pytest.mark.parametrize(("spacing", "jitter"), [(1.0, 0.0), (0.02, 0.004)])
def test_one_corner_where_the_drive_turns_left(
    tmp_path: Path, spacing: float, jitter: float
) -> None:
    # Closely spaced, noisy poses (a handheld camera) turn by more than 45° from one pose
    # to the next all the time; measured half a metre either side only the real turn counts.
    world = load_world(load_config(_l_shaped_world(tmp_path / "w", spacing, jitter)))
    found = corners(build_roadmap(world), world.up)
    assert len(found) == 1
    corner = found[0]
    assert math.dist(corner.position[:2], (4.0, 0.0)) < 0.1
    assert corner.turn is not None and 80 < corner.turn < 100  # positive: a left turn


def test_a_straight_drive_has_no_corners(tmp_path: Path) -> None:
    path = tmp_path / "w"
    path.mkdir()
    lines = [f"VERTEX_SE2 {i} {i * 0.5} 0 0" for i in range(10)]
    lines += [f"EDGE_SE2 {i} {i + 1} 0 0 0 1 0 0 1 0 1" for i in range(9)]
    (path / "pg.g2o").write_text("\n".join(lines) + "\n")
    (path / "world.toml").write_text('[world]\nposegraph = "pg.g2o"\n')
    world = load_world(load_config(path / "world.toml"))
    assert corners(build_roadmap(world), world.up) == []


def test_near_lists_degree_and_component() -> None:
    world = load_world(load_config(OFFICE / "world.toml"))
    roadmap = build_roadmap(world)
    places = near(roadmap, (3.0, 2.0), 3)
    assert [p.node for p in places] == [44, 43, 0]
    assert places[0].distance is not None and places[0].distance < 0.05
    assert all(p.component == 0 and p.degree >= 2 for p in places)


def test_the_office_corners_are_the_corridor_corners(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(OFFICE)
    assert main(["roadmap", "--corners", "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    # The corridor loop's corners: (2, 2), (2, 9.5), (17, 9.5), (17, 2), driven clockwise.
    assert [r["node"] for r in rows] == [0, 7, 22, 30]
    assert [r["side"] for r in rows[1:]] == ["right", "right", "right"]
    for row, (x, y) in zip(rows, [(2, 2), (2, 9.5), (17, 9.5), (17, 2)], strict=True):
        assert math.dist(row["position"][:2], (x, y)) < 0.1


def test_near_on_the_command_line(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(OFFICE)
    assert main(["roadmap", "--near", "3,2", "-n", "2"]) == 0
    captured = capsys.readouterr()
    text = captured.out + captured.err
    assert text.splitlines()[0] == "nodes nearest (3, 2):"
    assert text.splitlines()[2].split()[:3] == ["44", "0.02", "m"]
    with pytest.raises(SystemExit) as caught:
        main(["roadmap", "--near", "3,x"])
    assert caught.value.code == 2
    capsys.readouterr()
    assert main(["roadmap", "--corners", "--export", "r.geojson"]) == 2
    assert "run --export on its own" in capsys.readouterr().err
    assert not (OFFICE / "r.geojson").exists()


def _drive(
    folder: Path, points: list[tuple[float, float]], closures: list[tuple[int, int]]
) -> Path:
    """A pose graph driven through `points` in order, with extra `closures` edges."""
    lines = [f"VERTEX_SE2 {i} {x:.4f} {y:.4f} 0" for i, (x, y) in enumerate(points)]
    pairs = [(i, i + 1) for i in range(len(points) - 1)] + closures
    lines += [f"EDGE_SE2 {a} {b} 0 0 0 1 0 0 1 0 1" for a, b in pairs]
    folder.mkdir()
    (folder / "pg.g2o").write_text("\n".join(lines) + "\n")
    (folder / "world.toml").write_text('[world]\nposegraph = "pg.g2o"\n')
    return folder / "world.toml"


def test_loop_closures_do_not_hide_a_corner(tmp_path: Path) -> None:
    # Two laps of the L: the second lap's poses are joined to the first's (loop closures), so
    # every pose has more than two pose-graph edges; the drive is still the poses in id order.
    lap = [(x * 0.5, 0.0) for x in range(8)] + [(4.0, y * 0.5) for y in range(9)]
    back = list(reversed(lap))[1:]
    points = lap + back + lap[1:]
    closures = [(i, len(lap) + len(back) + i - 1) for i in range(1, len(lap))]
    world = load_world(load_config(_drive(tmp_path / "w", points, closures)))
    found = corners(build_roadmap(world), world.up)
    assert found and all(math.dist(c.position[:2], (4.0, 0.0)) < 0.1 for c in found)


def test_a_turn_round_is_no_corner(tmp_path: Path) -> None:
    points = [(x * 0.5, 0.0) for x in range(9)] + [(4.0 - x * 0.5, 0.05) for x in range(1, 9)]
    world = load_world(load_config(_drive(tmp_path / "w", points, [])))
    assert corners(build_roadmap(world), world.up) == []


def test_a_corner_spread_over_sparse_poses_is_found(tmp_path: Path) -> None:
    # Poses 4 m apart (a car park) round a corner in two steps of 45°: no single pose turns by
    # more than 45° between its neighbours, a step and a half either side does.
    points = [(x * 4.0, 0.0) for x in range(5)] + [(18.8, 2.8), (20.0, 6.0)]
    points += [(20.0, 6.0 + y * 4.0) for y in range(1, 5)]
    world = load_world(load_config(_drive(tmp_path / "w", points, [])))
    found = corners(build_roadmap(world), world.up)
    assert len(found) == 1 and found[0].turn is not None and found[0].turn > 45
