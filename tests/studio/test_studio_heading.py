"""A keypose's heading (the way camera 0 looks) comes from the pose graph's own orientation,
projected into the picture plane; the direction the robot drove on is only the fallback for a
graph without orientations. Hand-made worlds where that fallback is wrong by 90° or 180°."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from navlang.roadmap.build import build_roadmap
from navlang.roadmap.model import Roadmap
from navlang.studio.looking import heading, neighbours
from navlang.world.load import load_world_file
from navlang.world.model import World

EDGE = "1 0 0 1 0 1"  # an identity information matrix, after the measurement


def g2o_world(folder: Path, vertices: list[tuple[float, float, float]]) -> tuple[World, Roadmap]:
    """Vertices 0..n-1 at (x, y, theta), chained by edges in file order."""
    lines = [f"VERTEX_SE2 {i} {x} {y} {theta}" for i, (x, y, theta) in enumerate(vertices)]
    lines += [f"EDGE_SE2 {i} {i + 1} 0 0 0 {EDGE}" for i in range(len(vertices) - 1)]
    (folder / "pg.g2o").write_text("\n".join(lines) + "\n")
    (folder / "world.toml").write_text('[world]\nposegraph = "pg.g2o"\n')
    world = load_world_file(folder / "world.toml")
    return world, build_roadmap(world)


def degrees(world: World, roadmap: Roadmap, node: int) -> float:
    return math.degrees(heading(world, roadmap, node))


def guessed(world: World) -> World:
    """The same world without orientations: what the studio guessed before it read them."""
    return dataclasses.replace(
        world, posegraph=dataclasses.replace(world.posegraph, orientations=None)
    )


def turn(a: float, b: float) -> float:
    """|a - b| in degrees, the short way round."""
    return abs((a - b + 180.0) % 360.0 - 180.0)


def arrows(world: World, roadmap: Roadmap, node: int, with_images: set[int]) -> dict[int, float]:
    return {a["node"]: a["yaw"] for a in neighbours(world, roadmap, node, with_images)}


def test_a_robot_driving_backwards_looks_behind_its_drive(tmp_path: Path) -> None:
    # Along +x, facing -x: the robot reverses down the corridor.
    world, roadmap = g2o_world(tmp_path, [(float(i), 0.0, math.pi) for i in range(5)])
    for node in range(5):
        assert turn(degrees(world, roadmap, node), 180.0) < 1e-6
        assert turn(degrees(guessed(world), roadmap, node), 0.0) < 1e-6  # 180° wrong
    # From keypose 2, keypose 0 (at -x) is straight ahead in the panorama, 4 (at +x) behind.
    ahead = {node: abs(yaw) for node, yaw in arrows(world, roadmap, 2, {0, 4}).items()}
    assert ahead == {0: 0.0, 4: 180.0}
    old = {node: abs(yaw) for node, yaw in arrows(guessed(world), roadmap, 2, {0, 4}).items()}
    assert old == {0: 180.0, 4: 0.0}


def test_a_keypose_before_a_turn_in_place_faces_the_way_it_came(tmp_path: Path) -> None:
    # Along +x to the corner (1, 0), keypose 1 taken there, then a turn in place and on +y.
    corner = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, math.pi / 2)]
    world, roadmap = g2o_world(tmp_path, corner)
    assert turn(degrees(world, roadmap, 1), 0.0) < 1e-6
    assert turn(degrees(guessed(world), roadmap, 1), 90.0) < 1e-6  # 90° wrong
    # Keypose 2 lies to the left (+y) of a robot facing +x: a negative yaw, 90° left.
    assert arrows(world, roadmap, 1, {2}) == {2: pytest.approx(-90.0, abs=1e-6)}
    assert arrows(guessed(world), roadmap, 1, {2}) == {2: 0.0}


def test_a_turn_in_place_at_the_end_of_the_drive(tmp_path: Path) -> None:
    vertices = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0), (2.0, 0.0, math.pi / 2)]
    world, roadmap = g2o_world(tmp_path, vertices)
    assert turn(degrees(world, roadmap, 3), 90.0) < 1e-6
    assert turn(degrees(guessed(world), roadmap, 3), 0.0) < 1e-6  # 90° wrong
    # Facing +y, keypose 1 (at -x) is 90° to the left.
    assert arrows(world, roadmap, 3, {1}) == {1: pytest.approx(-90.0, abs=1e-6)}


def test_the_next_vertex_in_the_file_may_be_a_jump(tmp_path: Path) -> None:
    # Two drives in one file: the vertex after 1 starts the second drive, far away.
    vertices = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (10.0, 10.0, -math.pi / 2)]
    vertices += [(10.0, 9.0, -math.pi / 2)]
    world, roadmap = g2o_world(tmp_path, vertices)
    assert turn(degrees(world, roadmap, 1), 0.0) < 1e-6
    assert turn(degrees(guessed(world), roadmap, 1), 0.0) > 40.0  # towards (10, 10): 48°
    assert turn(degrees(world, roadmap, 2), -90.0) < 1e-6


CAMERA_SLAM_FRAME = "[[1,0,0,0],[0,0,1,0],[0,-1,0,0],[0,0,0,1]]"  # -y up onto +z


@pytest.mark.parametrize("framed", [False, True], ids=["up -y", "map_from_world"])
def test_a_camera_pose_graph_looks_along_camera_0(tmp_path: Path, framed: bool) -> None:
    # Visual SLAM keyposes (R, t world-to-camera of camera 0), y down: up is -y. The robot
    # moves along +x while camera 0 looks along -x (image right is +z, down is +y).
    world_from_camera = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    rotation = world_from_camera.T
    keyposes = [
        {"id": i, "R": rotation.tolist(), "t": (-rotation @ [float(i), 0.0, 0.0]).tolist()}
        for i in range(4)
    ]
    edges = [[i, i + 1] for i in range(3)]
    (tmp_path / "pg.json").write_text(json.dumps({"keyposes": keyposes, "edges": edges}))
    frame = f"map_from_world = {CAMERA_SLAM_FRAME}\n" if framed else ""
    (tmp_path / "world.toml").write_text(f'[world]\nposegraph = "pg.json"\nup = "-y"\n{frame}')
    world = load_world_file(tmp_path / "world.toml")
    roadmap = build_roadmap(world)
    assert world.posegraph.positions[:, 0].tolist() == [0.0, 1.0, 2.0, 3.0]
    for node in range(4):
        assert turn(degrees(world, roadmap, node), 180.0) < 1e-6
        assert turn(degrees(guessed(world), roadmap, node), 0.0) < 1e-6


def test_a_heading_along_up_falls_back_to_the_drive(tmp_path: Path) -> None:
    # A camera looking straight up (R = I in a z-up world) has no heading in the floor plane.
    keyposes = [{"id": i, "R": np.eye(3).tolist(), "t": [-float(i), 0.0, 0.0]} for i in range(3)]
    (tmp_path / "pg.json").write_text(json.dumps({"keyposes": keyposes, "edges": [[0, 1]]}))
    (tmp_path / "world.toml").write_text('[world]\nposegraph = "pg.json"\n')
    world = load_world_file(tmp_path / "world.toml")
    roadmap = build_roadmap(world)
    assert world.posegraph.orientations is not None
    assert turn(degrees(world, roadmap, 1), 0.0) < 1e-6  # towards keypose 2, along +x


def test_the_office_sample_looks_where_its_robot_looked() -> None:
    # The sample's keyframes were rendered from the true poses (navlang/samples/drive.py): a
    # keypose faces the way the robot drove to reach it, so at each corner the direction to the
    # next keypose is the turn already made.
    from navlang.samples.drive import keyposes
    from navlang.samples.office import office

    root = Path(__file__).resolve().parents[2]
    world = load_world_file(root / "programs" / "office" / "world.toml")
    roadmap = build_roadmap(world)
    truth = np.degrees(keyposes(office())[:, 2])
    ids = world.posegraph.ids.tolist()
    assert ids == list(range(len(truth)))
    new = [turn(degrees(world, roadmap, node), truth[node]) for node in ids]
    old = [turn(degrees(guessed(world), roadmap, node), truth[node]) for node in ids]
    assert max(new) < 2.0  # the vertices' noise is 0.005 rad
    assert sum(error > 45.0 for error in old) >= 3  # the corners of the lap
