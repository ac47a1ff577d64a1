"""Pose-graph reading: format detection and dispatch to the readers, and the orientation
helpers they share.

Position conventions (the contract, also in docs/formats.md):
g2o `VERTEX_SE2 id x y theta` -> (x, y, 0); `VERTEX_SE3:QUAT id x y z qx qy qz qw` -> (x, y, z);
TUM `timestamp tx ty tz qx qy qz qw` -> (tx, ty, tz), ids 0..n-1; KITTI 3x4 [R|t] -> t, ids
0..n-1; navlang JSON keypose (R, t world-to-camera) -> -R^T t.

Orientation conventions (`PoseGraph.orientations`): unit quaternions (qx, qy, qz, qw) taking the
keypose's body frame (x forward, y left, z up, as ROS's REP 103) into world coordinates. g2o
`VERTEX_SE2` theta -> a turn by theta about +z; `VERTEX_SE3:QUAT` -> its quaternion, normalised;
an edges-only g2o file -> the rotations chained with its positions; navlang JSON `R`, `t` (camera
0's world-to-camera pose) -> R^T @ `CAMERA_TO_BODY`.T (camera 0 looks along the body's x axis,
its image's right is the body's -y, down is -z); JSON `yaw` -> a turn about +z, `quaternion` ->
itself, normalised; TUM's quaternion and KITTI's R (camera 0's camera-to-world rotation C) ->
as JSON's R with R = C^T.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from navlang.diagnostics import DiagnosticError, error
from navlang.world.files import POSEGRAPH_LIMIT, display_name, read_bytes
from navlang.world.model import PoseGraph

FORMATS = ("g2o", "tum", "kitti", "navlang-json")
UTF8_BOM = b"\xef\xbb\xbf"
_BY_SUFFIX = {".g2o": "g2o", ".json": "navlang-json"}


def read_posegraph(path: Path, fmt: str = "auto") -> PoseGraph:
    """Read a pose graph. Raises `DiagnosticError` naming file and line for bad input."""
    display = display_name(path)
    # A byte-order mark (Windows editors write one) is no part of the first line, as in every
    # other world file (`navlang.world.files.read_text`); line numbers stay the same.
    data = read_bytes(path, display, POSEGRAPH_LIMIT).removeprefix(UTF8_BOM)
    chosen = detect_format(path, data) if fmt == "auto" else fmt
    if chosen == "navlang-json":
        from navlang.world.posejson import read_navlang_json

        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            raise DiagnosticError(
                [error("E300", f"`{display}` is not UTF-8 text", file=display)]
            ) from None
        return read_navlang_json(path, text, display)

    from navlang.world.table import TextTable

    table = TextTable(data, display)
    if chosen == "g2o":
        from navlang.world.g2o import read_g2o

        return read_g2o(path, table)
    from navlang.world.trajectory import read_kitti, read_tum

    return read_tum(path, table) if chosen == "tum" else read_kitti(path, table)


def detect_format(path: Path, data: bytes) -> str:
    """By extension (`.g2o`, `.json`), else by the first data line: a `VERTEX_`/`EDGE_` tag
    is g2o, `{` JSON, 8 numbers TUM, 12 numbers KITTI."""
    by_suffix = _BY_SUFFIX.get(path.suffix.lower())
    if by_suffix:
        return by_suffix
    display = display_name(path)
    for number, raw in enumerate(data[: 1 << 16].splitlines(), start=1):
        line = raw.split(b"#", 1)[0].strip()
        if not line:
            continue
        if line.startswith((b"VERTEX_", b"EDGE_")):
            return "g2o"
        if line.startswith(b"{"):
            return "navlang-json"
        count = len(line.split())
        if count == 8:
            return "tum"
        if count == 12:
            return "kitti"
        raise DiagnosticError(
            [
                error(
                    "E310",
                    f"cannot tell the pose graph format of `{display}`",
                    file=display,
                    notes=[
                        f"its first data line (line {number}) has {count} values: not g2o, "
                        "TUM (8) or KITTI (12)"
                    ],
                    help="set `posegraph_format` in `world.toml` (g2o, tum, kitti, navlang-json)",
                )
            ]
        )
    raise DiagnosticError([error("E316", f"pose graph `{display}` is empty", file=display)])


# Camera-0 coordinates (x right, y down, z forward: navlang/world/rig.py) of the body frame's
# axes (x forward, y left, z up): the rows are the body's x, y, z axes in camera 0's frame, so
# `CAMERA_TO_BODY @ v` takes a camera-0 vector into body coordinates.
CAMERA_TO_BODY = ((0.0, 0.0, 1.0), (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0))
# How far (relative spread of its singular values) `map_from_world`'s linear part may be from
# a rotation times a scale for orientations to be turned by its nearest rotation: the 1e-3 the
# readers allow a quaternion's length, so a matrix typed with 4 decimals still keeps them.
SIMILAR_TOLERANCE = 1e-3


def unit_quaternions(q: Any) -> Any:
    """(n, 4) quaternions scaled to length 1 (the readers have checked they are near it)."""
    q = np.asarray(q, dtype=np.float64).reshape(-1, 4)
    return q / np.sqrt(np.einsum("ij,ij->i", q, q))[:, None]


def quaternions_about_z(angles: Any) -> Any:
    """(n, 4) quaternions (qx, qy, qz, qw) of turns by `angles` (radians) about +z."""
    half = np.asarray(angles, dtype=np.float64).reshape(-1) * 0.5
    out = np.zeros((len(half), 4))
    out[:, 2], out[:, 3] = np.sin(half), np.cos(half)
    return out


def quaternions_from_rotations(rotations: Any) -> Any:
    """(n, 3, 3) rotation matrices -> (n, 4) unit quaternions (qx, qy, qz, qw), w >= 0.

    Shepperd's method: each row is computed from the largest of w, x, y, z, so no division
    by a small number (and no NaN) for any proper rotation."""
    r = np.asarray(rotations, dtype=np.float64).reshape(-1, 3, 3)
    m00, m11, m22 = r[:, 0, 0], r[:, 1, 1], r[:, 2, 2]
    # 4 w^2, 4 x^2, 4 y^2, 4 z^2 - 1 (trace forms); the largest picks the formula
    candidates = np.stack(
        (m00 + m11 + m22, m00 - m11 - m22, m11 - m00 - m22, m22 - m00 - m11), axis=1
    )
    pick = np.argmax(candidates, axis=1)
    big = np.sqrt(np.maximum(candidates[np.arange(len(r)), pick] + 1.0, 1e-300)) * 2.0
    d21, d02, d10 = r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]
    s21, s02, s10 = r[:, 2, 1] + r[:, 1, 2], r[:, 0, 2] + r[:, 2, 0], r[:, 1, 0] + r[:, 0, 1]
    # (x, y, z, w) * big for each choice of the largest component
    choices = np.stack(
        (
            np.stack((d21, d02, d10, big * big / 4.0), axis=1),
            np.stack((big * big / 4.0, s10, s02, d21), axis=1),
            np.stack((s10, big * big / 4.0, s21, d02), axis=1),
            np.stack((s02, s21, big * big / 4.0, d10), axis=1),
        ),
        axis=1,
    )
    q = unit_quaternions(choices[np.arange(len(r)), pick] / big[:, None])
    return np.where(q[:, 3:4] < 0, -q, q)


def body_from_camera(rotations: Any) -> Any:
    """(n, 4) body orientations of keyposes given by camera 0's world-to-camera rotations R
    (n, 3, 3): the body-to-world rotation is R^T @ CAMERA_TO_BODY^T."""
    r = np.asarray(rotations, dtype=np.float64).reshape(-1, 3, 3)
    to_body = np.asarray(CAMERA_TO_BODY)
    return quaternions_from_rotations(np.einsum("nji,kj->nik", r, to_body))


def rotate_quaternions(rotation: Any, q: Any) -> Any:
    """(n, 4) orientations turned by one rotation matrix (3, 3): the Hamilton product p * q
    with p the quaternion of `rotation`, as one 4 x 4 matrix product (unit stays unit)."""
    px, py, pz, pw = (float(v) for v in quaternions_from_rotations(rotation)[0])
    left = np.array([[pw, -pz, py, px], [pz, pw, -px, py], [-py, px, pw, pz], [-px, -py, -pz, pw]])
    return np.asarray(q, dtype=np.float64).reshape(-1, 4) @ left.T


def framed_orientations(q: Any, linear: Any) -> Any:
    """Orientations in frame coordinates after `map_from_world`'s linear part `linear` (3, 3):
    turned by its rotation when it is a rotation times a positive scale (within
    SIMILAR_TOLERANCE, the nearest rotation), else None (a shear, an uneven scale or a mirror
    leaves no rotation to express them with); None stays None."""
    matrix = np.asarray(linear, dtype=np.float64)
    if q is None or not np.isfinite(matrix).all():
        return None
    if np.array_equal(matrix, np.eye(3)):
        return q
    u, spread, vt = np.linalg.svd(matrix)
    if not (np.linalg.det(matrix) > 0 and spread[-1] > 0):
        return None
    if spread[0] / spread[-1] - 1.0 > SIMILAR_TOLERANCE:
        return None
    return rotate_quaternions(u @ vt, q)


def forward_axes(q: Any) -> Any:
    """(n, 3) body x axes (forward; camera 0's optical axis) of (n, 4) orientations."""
    q = np.asarray(q, dtype=np.float64).reshape(-1, 4)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.column_stack((1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)))
