"""Trajectory files as pose graphs: TUM and KITTI. Node ids are 0..n-1 in file order and the
edges chain consecutive poses.

TUM: `timestamp tx ty tz qx qy qz qw` -> position (tx, ty, tz).
KITTI: 12 numbers, the row-major 3x4 [R | t] -> position t.

Both give the pose of a camera (camera 0), camera-to-world: TUM's quaternion and KITTI's R turn
camera coordinates (z forward, x right, y down) into world ones. The body's orientation (x
forward along that camera's axis, docs/formats.md "Orientation conventions") follows from it as
for a navlang JSON keypose given by `R`, `t`, which is world-to-camera: the transpose.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from navlang.diagnostics import error
from navlang.world.model import PoseGraph
from navlang.world.posecheck import bad_rotations, check_quaternions, rotation_from_quaternions
from navlang.world.posegraph import body_from_camera
from navlang.world.table import MAX_PROBLEMS, Floats, Rows, TextTable


def read_tum(path: Path, table: TextTable) -> PoseGraph:
    rows = _data_rows(table, 8, "TUM pose")
    check_quaternions(table, rows, 4, "TUM pose", token_offset=0)
    table.stop()
    to_world = rotation_from_quaternions(rows.values[:, 4:8])
    return _chained(path, rows.values[:, 1:4], "tum", _bodies(to_world))


def read_kitti(path: Path, table: TextTable) -> PoseGraph:
    rows = _data_rows(table, 12, "KITTI pose")
    matrices = rows.values.reshape(-1, 3, 4)
    for row in bad_rotations(matrices[:, :, :3])[:MAX_PROBLEMS]:
        line = int(rows.lines[row])
        table.problem(
            error(
                "E315",
                f"KITTI pose on line {line} has a rotation that is not orthonormal with "
                "determinant 1",
                table.span(line),
                "the first 3 columns of each row form the rotation",
            )
        )
    table.stop()
    return _chained(path, matrices[:, :, 3].copy(), "kitti", _bodies(matrices[:, :, :3]))


def _data_rows(table: TextTable, columns: int, what: str) -> Rows:
    lines = (np.flatnonzero(~table.skippable()) + 1).astype(np.int64)
    rows = table.rows(lines, columns, what)
    table.stop()
    if len(rows.lines) == 0:
        table.problem(error("E316", "trajectory file has no poses", file=table.display))
        table.stop()
    return rows


def _bodies(camera_to_world: Floats) -> Floats:
    return body_from_camera(np.transpose(camera_to_world, (0, 2, 1)))


def _chained(path: Path, positions: Floats, fmt: str, orientations: Floats) -> PoseGraph:
    n = len(positions)
    ids = np.arange(n, dtype=np.int64)
    edges = np.column_stack((ids[:-1], ids[1:])) if n > 1 else np.zeros((0, 2), np.int64)
    return PoseGraph(
        source=path,
        ids=ids,
        positions=positions,
        edges=edges,
        orientations=orientations,
        format=fmt,
    )
