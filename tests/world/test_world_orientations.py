"""Keypose orientations: read from every format that gives them (unit quaternions qx qy qz qw
of the body frame, x forward), None where the format has none, clear errors for broken ones,
turned with `map_from_world` and kept by the cache of parsed graphs."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from navlang.cache_entry import pack
from navlang.cachedir import CacheFolder
from navlang.diagnostics import DiagnosticError
from navlang.world import graph_cache
from navlang.world.graph_cache import cached_posegraph
from navlang.world.load import load_world_file
from navlang.world.posegraph import (
    body_from_camera,
    forward_axes,
    framed_orientations,
    quaternions_from_rotations,
    read_posegraph,
)

# identity information matrices, upper triangle row by row
INFO2 = "1 0 0 1 0 1"
INFO3 = " ".join("1" if j == i else "0" for i in range(6) for j in range(i, 6))


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def yaws(q: np.ndarray) -> np.ndarray:
    """Yaw (radians) of orientations that turn about z only."""
    assert np.allclose(q[:, :2], 0.0)
    return 2.0 * np.arctan2(q[:, 2], q[:, 3])


def same_angle(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.allclose(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b)))), 0.0))


def same_rotation(p: np.ndarray, q: np.ndarray) -> bool:
    """q and -q are the same rotation."""
    return bool(np.allclose(np.abs(np.einsum("ij,ij->i", p, q)), 1.0))


def problems(path: Path) -> list[tuple[str, int | None, int | None, str]]:
    with pytest.raises(DiagnosticError) as caught:
        read_posegraph(path)
    return [
        (
            d.code,
            d.primary.span.line if d.primary else None,
            d.primary.span.column if d.primary else None,
            d.message,
        )
        for d in caught.value.diagnostics
    ]


# --- g2o --------------------------------------------------------------------------------------


def test_se2_theta_is_a_turn_about_z(tmp_path: Path) -> None:
    thetas = [0.0, 1.0, -2.5, math.pi, 7.0]
    text = "".join(f"VERTEX_SE2 {i} {i} 0 {t}\n" for i, t in enumerate(thetas))
    graph = read_posegraph(write(tmp_path, "pg.g2o", text))
    q = graph.orientations
    assert q.shape == (5, 4) and q.dtype == np.float64
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0)
    assert same_angle(yaws(q), thetas)
    # camera 0 looks along the body's x axis: (cos theta, sin theta, 0)
    forward = forward_axes(q)
    assert np.allclose(forward, np.column_stack([np.cos(thetas), np.sin(thetas), np.zeros(5)]))


def test_se3_quaternions_are_kept_normalised_in_file_order(tmp_path: Path) -> None:
    turned = Rotation.from_euler("xyz", [0.3, -0.2, 1.1]).as_quat()
    slightly_long = turned * 1.0005  # within the reader's 1e-3 tolerance
    text = (
        "VERTEX_SE2 5 0 0 0.5\n"
        f"VERTEX_SE3:QUAT 2 1 2 3 {' '.join(map(str, slightly_long))}\n"
        "VERTEX_SE2 9 1 1 -0.5\n"
        "VERTEX_SE3:QUAT 1 0 0 1 0 0 0 -1\n"
    )
    graph = read_posegraph(write(tmp_path, "pg.g2o", text))
    assert graph.ids.tolist() == [5, 2, 9, 1]
    q = graph.orientations
    assert np.allclose(q[1], turned) and np.isclose(np.linalg.norm(q[1]), 1.0, atol=1e-15)
    assert same_angle(yaws(q[[0, 2]]), [0.5, -0.5])
    assert q[3].tolist() == [0.0, 0.0, 0.0, -1.0]  # the file's sign is kept


def test_an_edges_only_graph_chains_its_orientations(tmp_path: Path) -> None:
    # Each step: 1 m forward, then a quarter turn left.
    text = "".join(f"EDGE_SE2 {i} {i + 1} 1 0 {math.pi / 2} {INFO2}\n" for i in range(4))
    graph = read_posegraph(write(tmp_path, "pg.g2o", text))
    assert np.allclose(graph.positions[:, :2], [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]])
    assert same_angle(yaws(graph.orientations), [0, math.pi / 2, math.pi, -math.pi / 2, 0])
    half = Rotation.from_euler("y", 0.5).as_quat()
    text = f"EDGE_SE3:QUAT 0 1 1 0 0 {' '.join(map(str, half))} {INFO3}\n"
    graph = read_posegraph(write(tmp_path, "pg3.g2o", text))
    assert same_rotation(graph.orientations, np.array([[0, 0, 0, 1.0], half]))


@pytest.mark.parametrize(
    ("quaternion", "code", "token", "message"),
    [
        ("0 0 nan 1", "E312", 7, "VERTEX_SE3:QUAT on line 2 has a value that is not finite"),
        ("0 inf 0 1", "E312", 6, "VERTEX_SE3:QUAT on line 2 has a value that is not finite"),
        ("0 0 0 0", "E315", 5, "vertex on line 2 has a quaternion of length 0, not 1"),
    ],
)
def test_a_broken_quaternion_is_one_error_at_its_line(
    tmp_path: Path, quaternion: str, code: str, token: int, message: str
) -> None:
    text = f"VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 {quaternion}\n"
    found = problems(write(tmp_path, "pg.g2o", text))
    columns = [m.start() + 1 for m in re.finditer(r"\S+", text.splitlines()[1])]
    assert found == [(code, 2, columns[token], message)]


def test_a_theta_that_is_not_finite_is_an_error(tmp_path: Path) -> None:
    text = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 -inf\n"
    [(code, line, _, message)] = problems(write(tmp_path, "pg.g2o", text))
    assert (code, line) == ("E312", 2) and "not finite" in message


# --- navlang JSON -----------------------------------------------------------------------------


def read_json(tmp_path: Path, keyposes: list[dict]) -> object:
    path = write(tmp_path, "pg.json", json.dumps({"keyposes": keyposes}, indent=1))
    return read_posegraph(path)


def test_json_r_gives_the_body_of_camera_0(tmp_path: Path) -> None:
    world_from_camera = Rotation.from_euler("zyx", [0.7, 0.2, -0.1]).as_matrix()
    rotation = world_from_camera.T  # R: world to camera
    graph = read_json(tmp_path, [{"id": 3, "R": rotation.tolist(), "t": [0, 0, 0]}])
    body = Rotation.from_quat(graph.orientations[0]).as_matrix()
    # body x = camera z (forward), body y = camera -x (left), body z = camera -y (up)
    assert np.allclose(body[:, 0], world_from_camera[:, 2])
    assert np.allclose(body[:, 1], -world_from_camera[:, 0])
    assert np.allclose(body[:, 2], -world_from_camera[:, 1])
    assert np.allclose(forward_axes(graph.orientations), world_from_camera[:, 2])
    assert np.isclose(np.linalg.norm(graph.orientations[0]), 1.0)


def test_json_yaw_and_quaternion_give_the_body(tmp_path: Path) -> None:
    turned = Rotation.from_euler("z", -0.4).as_quat()
    camera = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])  # looks along +x
    graph = read_json(
        tmp_path,
        [
            {"id": 0, "position": [0, 0], "yaw": 1.2},
            {"id": 1, "position": [1, 0], "quaternion": (turned * 1.0004).tolist()},
            {"id": 2, "R": camera.tolist(), "t": [0, 0, 0]},
        ],
    )
    assert same_angle(yaws(graph.orientations), [1.2, -0.4, 0.0])
    assert np.allclose(np.linalg.norm(graph.orientations, axis=1), 1.0)


def test_json_orientations_are_unknown_unless_every_keypose_gives_one(tmp_path: Path) -> None:
    graph = read_json(
        tmp_path,
        [{"id": 0, "position": [0, 0], "yaw": 1.2}, {"id": 1, "position": [1, 0]}],
    )
    assert graph.orientations is None
    assert read_json(tmp_path, [{"id": 0, "position": [0, 0]}]).orientations is None


@pytest.mark.parametrize(
    ("quaternion", "code", "message"),
    [
        ([0, 0, float("nan"), 1], "E312", "`quaternion` of keypose `1` is not finite"),
        ([0, 0, 0, 0], "E315", "keypose `1` has a quaternion of length 0, not 1"),
    ],
)
def test_a_broken_json_quaternion_is_an_error_at_its_line(
    tmp_path: Path, quaternion: list[float], code: str, message: str
) -> None:
    keyposes = [{"id": 0, "position": [0, 0]}, {"id": 1, "position": [1, 0], "quaternion": []}]
    text = json.dumps({"keyposes": keyposes}).replace("[]", json.dumps(quaternion))
    path = write(tmp_path, "pg.json", text.replace("{", "\n{"))
    [(found_code, line, _, found_message)] = problems(path)
    wanted = next(n for n, t in enumerate(path.read_text().splitlines(), 1) if "quaternion" in t)
    assert (found_code, line, found_message) == (code, wanted, message)


def test_tum_and_kitti_give_the_body_of_their_camera(tmp_path: Path) -> None:
    # Camera-to-world poses of camera 0: with no rotation the camera looks along world z
    # (its z axis), so the body's forward axis is world z; KITTI's second pose turns the
    # camera to look along world x (camera x -> -y, y -> -z, z -> x): the body is the world's.
    tum = write(tmp_path, "poses.txt", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n")
    kitti = write(tmp_path, "kitti.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n0 0 1 1 -1 0 0 0 0 -1 0 0\n")
    graph = read_posegraph(tum)
    assert graph.format == "tum" and graph.orientations is not None
    assert np.allclose(forward_axes(graph.orientations), [[0, 0, 1], [0, 0, 1]])
    turned = read_posegraph(kitti).orientations
    assert turned is not None
    assert np.allclose(forward_axes(turned), [[0, 0, 1], [1, 0, 0]])
    assert np.allclose(np.abs(turned[1]), [0, 0, 0, 1])  # the identity, either sign


# --- the helpers ------------------------------------------------------------------------------


def test_quaternions_from_rotations_is_exact_and_never_nan() -> None:
    rotations = Rotation.random(2000, random_state=4)
    # and the half turns, where a formula that divides by w breaks down
    half_turns = Rotation.from_rotvec(np.pi * np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1.0]]))
    every = Rotation.concatenate([rotations, half_turns, Rotation.identity()])
    q = quaternions_from_rotations(every.as_matrix())
    assert np.isfinite(q).all() and (q[:, 3] >= 0).all()
    assert same_rotation(q, every.as_quat())
    assert quaternions_from_rotations(np.zeros((0, 3, 3))).shape == (0, 4)
    assert body_from_camera(np.zeros((0, 3, 3))).shape == (0, 4)


def test_framed_orientations_need_a_rotation_up_to_scale() -> None:
    q = Rotation.random(50, random_state=5).as_quat()
    turn = Rotation.from_euler("x", 0.9)
    framed = framed_orientations(q, 2.5 * turn.as_matrix())  # a similarity: scale 2.5
    assert same_rotation(framed, (turn * Rotation.from_quat(q)).as_quat())
    assert framed_orientations(q, np.eye(3)) is q
    assert framed_orientations(None, np.eye(3)) is None
    assert framed_orientations(q, np.diag([1.0, -1.0, 1.0])) is None  # a mirror
    assert framed_orientations(q, np.diag([1.0, 2.0, 1.0])) is None  # an uneven scale
    assert framed_orientations(q, [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]) is None  # a shear
    # a rotation typed with 4 decimals: turned by the nearest rotation
    typed = np.round(turn.as_matrix(), 4)
    assert same_rotation(framed_orientations(q, typed), framed)


# --- the world's frame ------------------------------------------------------------------------


def test_map_from_world_turns_orientations_with_positions(tmp_path: Path) -> None:
    # A robot driving forward along its own x axis, in 3-D: after any rigid map_from_world,
    # each keypose's forward axis still points at the next keypose.
    rng = np.random.default_rng(7)
    turns = Rotation.from_rotvec(rng.normal(0, 0.3, size=(20, 3)))
    poses = [Rotation.identity()]
    for step in turns[:-1]:
        poses.append(poses[-1] * step)
    orientations = Rotation.concatenate(poses)
    positions = np.cumsum(np.vstack([[0, 0, 0], orientations[:-1].apply([1.0, 0, 0])]), axis=0)
    lines = [
        f"VERTEX_SE3:QUAT {i} {' '.join(map(str, p.tolist()))} {' '.join(map(str, q.tolist()))}"
        for i, (p, q) in enumerate(zip(positions, orientations.as_quat(), strict=True))
    ]
    write(tmp_path, "pg.g2o", "\n".join(lines) + "\n")
    frame = Rotation.from_euler("zyx", [2.0, -0.4, 0.3]).as_matrix()
    matrix = np.vstack([np.column_stack([frame, [5.0, -3.0, 1.0]]), [0, 0, 0, 1]])
    (tmp_path / "world.toml").write_text(
        f'[world]\nposegraph = "pg.g2o"\nmap_from_world = {json.dumps(matrix.tolist())}\n'
    )
    world = load_world_file(tmp_path / "world.toml")
    framed = world.posegraph
    assert np.allclose(framed.positions, positions @ frame.T + [5.0, -3.0, 1.0])
    steps = np.diff(framed.positions, axis=0)
    assert np.allclose(forward_axes(framed.orientations)[:-1], steps)  # 1 m steps
    assert np.allclose(np.linalg.norm(framed.orientations, axis=1), 1.0)


def test_a_mirroring_map_from_world_leaves_orientations_unknown(tmp_path: Path) -> None:
    write(tmp_path, "pg.g2o", "VERTEX_SE2 0 0 0 0.3\nVERTEX_SE2 1 1 0 0.3\n")
    (tmp_path / "world.toml").write_text(
        '[world]\nposegraph = "pg.g2o"\n'
        "map_from_world = [[1,0,0,0],[0,-1,0,0],[0,0,1,0],[0,0,0,1]]\n"
    )
    world = load_world_file(tmp_path / "world.toml")
    assert world.posegraph.positions[1].tolist() == [1.0, 0.0, 0.0]
    assert world.posegraph.orientations is None


# --- the cache of parsed graphs ---------------------------------------------------------------


def test_the_cache_keeps_orientations_and_their_absence(tmp_path: Path) -> None:
    cache = CacheFolder(tmp_path / "cache")
    for name, text in (
        ("pg.g2o", "VERTEX_SE2 0 0 0 0.25\nVERTEX_SE2 1 1 0 -1\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"),
        ("pg.txt", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n"),  # TUM
    ):
        path = write(tmp_path, name, text)
        read = read_posegraph(path)
        first = cached_posegraph(path, "auto", cache, read_posegraph)
        hit = cached_posegraph(path, "auto", cache, lambda *_: pytest.fail("not a hit"))
        for graph in (first, hit):
            if read.orientations is None:
                assert graph.orientations is None
            else:
                assert graph.orientations.dtype == np.float64
                assert np.array_equal(graph.orientations, read.orientations)


def test_an_entry_without_orientations_is_a_miss(tmp_path: Path) -> None:
    """An entry as the previous format wrote it (no orientations array), even found under this
    key, is not read as a graph without orientations."""
    path = write(tmp_path, "pg.g2o", "VERTEX_SE2 0 0 0 0.5\nVERTEX_SE2 1 1 0 0.5\n")
    cache = CacheFolder(tmp_path / "cache")
    key = graph_cache._key(path.read_bytes(), "auto")
    read = read_posegraph(path)
    arrays = {"ids": read.ids, "positions": read.positions, "edges": read.edges}
    meta = json.dumps({"format": "g2o", "indefinite_information": 0, "skipped": {}})
    for entry in (
        pack("navlang.posegraph-cache/2", key, meta, arrays),
        pack(graph_cache.FORMAT, key, meta, {**arrays, "orientations": np.zeros((0, 4))}),
    ):
        cache.folder.mkdir(exist_ok=True)
        cache.entry(graph_cache.KIND, key).write_bytes(entry)
        graph = cached_posegraph(path, "auto", cache, read_posegraph)
        assert graph.orientations is not None and same_angle(yaws(graph.orientations), [0.5] * 2)
    assert graph_cache.FORMAT != "navlang.posegraph-cache/2"


# --- real data --------------------------------------------------------------------------------


def test_real_pose_graphs_have_unit_orientations(datasets: Path) -> None:
    graphs = datasets / "posegraphs"
    found = sorted(graphs.glob("*.g2o"))
    assert found
    for path in found:
        graph = read_posegraph(path)
        q = graph.orientations
        assert q is not None and q.shape == (len(graph.ids), 4), path.name
        assert np.isfinite(q).all(), path.name
        assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12), path.name
        # what the file says, vertex by vertex
        lines = [line.split() for line in path.read_text().splitlines()]
        se2 = {int(t[1]): float(t[4]) for t in lines if t and t[0] == "VERTEX_SE2"}
        se3 = {
            int(t[1]): [float(v) for v in t[5:9]] for t in lines if t and t[0] == "VERTEX_SE3:QUAT"
        }
        rows = graph.index()
        if se2:
            at = [rows[i] for i in se2]
            assert same_angle(yaws(q[at]), list(se2.values())), path.name
        if se3:
            at = [rows[i] for i in se3]
            written = np.array(list(se3.values()))
            assert np.allclose(q[at], written / np.linalg.norm(written, axis=1)[:, None])
        if not se2 and not se3:  # CSAIL: chained from the edges
            assert path.name == "CSAIL.g2o"
    for path in sorted((graphs / "trajectories").glob("*")):
        q = read_posegraph(path).orientations  # TUM: the body of camera 0, from its quaternion
        assert q is not None and np.isfinite(q).all(), path.name
        assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12), path.name
