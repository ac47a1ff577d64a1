"""The camera rig file (`rig.yaml`): intrinsics and extrinsics of every camera of the robot.

`R`, `t` take reference-camera (camera 0) coordinates into this camera's: X_i = R X_0 + t, with
x right, y down, z forward in every camera. Every problem is reported with its line, in one run.
Codes are registered in `navlang/pano/codes.py` (the world package may not import `pano`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import YAMLError

from navlang.diagnostics import Diagnostic, DiagnosticError, error, suggestion_help
from navlang.source import Span
from navlang.textlimits import quoted
from navlang.world.files import display_name, read_text
from navlang.world.model import Camera, Rig
from navlang.world.yaml_bounds import bounded_yaml, yaml_problem

CAMERA_KEYS = ("name", "width", "height", "K", "dist", "R", "t")
TOP_KEYS = ("cameras", "sphere_radius")
DEFAULT_SPHERE_RADIUS = 5.0
# Rotations written with 6 decimals are orthonormal to about 1e-6; this leaves room for that
# while still catching a mistyped entry.
ORTHONORMAL_TOLERANCE = 1e-4
DIST_LENGTHS = (0, 4, 5, 8)


class _Checker:
    def __init__(self, display: str, text: str) -> None:
        self.display = display
        self.lines = text.splitlines()
        self.problems: list[Diagnostic] = []

    def span(self, position: tuple[int, int]) -> Span:
        """From a 0-based (line, column) to the end of that line's content."""
        line, column = position
        content = self.lines[line] if line < len(self.lines) else ""
        comment = content.find(" #", column)
        end = len(content.rstrip() if comment < 0 else content[:comment].rstrip())
        return Span(self.display, line + 1, column + 1, line + 1, max(end, column + 1) + 1)

    def fail(self, message: str, position: tuple[int, int], label: str = "", **kw: Any) -> None:
        self.problems.append(error("E601", message, self.span(position), label, **kw))


def _value_position(node: CommentedMap, key: str) -> tuple[int, int]:
    line, column = node.lc.value(key)
    return int(line), int(column)


def _item_position(node: CommentedSeq, index: int) -> tuple[int, int]:
    line, column = node.lc.item(index)
    return int(line), int(column)


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _numbers(
    check: _Checker, node: Any, where: tuple[int, int], what: str, count: int
) -> list[float] | None:
    if not isinstance(node, CommentedSeq) or len(node) != count:
        check.fail(
            f"`{what}` must be a list of {count} numbers", where, f"expected {count} numbers"
        )
        return None
    values: list[float] = []
    for index, item in enumerate(node):
        if not _is_number(item) or not math.isfinite(float(item)):
            check.fail(f"`{what}` holds `{item}`, not a finite number", _item_position(node, index))
            return None
        values.append(float(item))
    return values


def _rotation(check: _Checker, node: Any, where: tuple[int, int], name: str) -> Any:
    rows = node if isinstance(node, CommentedSeq) and len(node) == 3 else None
    if rows is None:
        check.fail(f"`R` of camera `{name}` must be a 3×3 list of rows", where, "expected 3 rows")
        return None
    values = []
    for index, row in enumerate(rows):
        parsed = _numbers(check, row, _item_position(rows, index), "R", 3)
        if parsed is None:
            return None
        values.append(parsed)
    matrix = np.array(values, dtype=np.float64)
    det = float(np.linalg.det(matrix))
    deviation = float(np.abs(matrix @ matrix.T - np.eye(3)).max())
    if abs(det) < 1e-9:
        check.fail(f"`R` of camera `{name}` is singular, not a rotation", where, "determinant 0")
        return None
    if deviation > ORTHONORMAL_TOLERANCE:
        check.fail(
            f"`R` of camera `{name}` is not a rotation (R Rᵀ differs from I by {deviation:.3g})",
            where,
            "rows must be orthonormal",
        )
        return None
    if det < 0:
        check.fail(
            f"`R` of camera `{name}` is a reflection (determinant −1), not a rotation", where
        )
        return None
    # Snap to the nearest rotation so later inverses are exact transposes.
    u, _, vt = np.linalg.svd(matrix)
    return u @ vt


def _camera(check: _Checker, node: Any, where: tuple[int, int], index: int) -> Camera | None:
    if not isinstance(node, CommentedMap):
        check.fail(f"camera {index} must be a mapping with `name`, `width`, ...", where)
        return None
    before = len(check.problems)
    for key in node:
        if key not in CAMERA_KEYS:
            check.fail(
                f"unknown key `{key}` in camera {index}",
                tuple(node.lc.key(key)),
                help=suggestion_help(str(key), CAMERA_KEYS),
            )
    for key in ("name", "width", "height", "K", "R", "t"):
        if key not in node:
            check.fail(f"camera {index} has no `{key}`", where, f"`{key}` missing")
    if len(check.problems) > before:
        return None
    name = node["name"]
    if not isinstance(name, str) or not name or any(c in name for c in "/\\\0") or name[0] == ".":
        check.fail(
            f"camera {index} has name `{name}`: a name must be usable as a file name",
            _value_position(node, "name"),
        )
        return None
    sizes = []
    for key in ("width", "height"):
        value = node[key]
        if not isinstance(value, int) or isinstance(value, bool) or value <= 0:
            check.fail(
                f"`{key}` of camera `{name}` must be a positive integer, not `{quoted(value)}`",
                _value_position(node, key),
            )
        sizes.append(value)
    intrinsics = _numbers(check, node["K"], _value_position(node, "K"), "K", 4)
    if intrinsics is not None and (intrinsics[0] <= 0 or intrinsics[1] <= 0):
        check.fail(
            f"focal lengths in `K` of camera `{name}` must be positive",
            _value_position(node, "K"),
            "K is [fx, fy, cx, cy]",
        )
    dist: list[float] | None = []
    if "dist" in node:
        raw = node["dist"]
        size = len(raw) if isinstance(raw, CommentedSeq) else -1
        if size not in DIST_LENGTHS:
            check.fail(
                f"`dist` of camera `{name}` must list 4, 5 or 8 coefficients",
                _value_position(node, "dist"),
                "[k1, k2, p1, p2, k3]",
            )
            dist = None
        else:
            dist = _numbers(check, raw, _value_position(node, "dist"), "dist", size)
    rotation = _rotation(check, node["R"], _value_position(node, "R"), name)
    translation = _numbers(check, node["t"], _value_position(node, "t"), "t", 3)
    if len(check.problems) > before or intrinsics is None or dist is None:
        return None
    return Camera(
        name=name,
        width=int(sizes[0]),
        height=int(sizes[1]),
        K=(intrinsics[0], intrinsics[1], intrinsics[2], intrinsics[3]),
        R=rotation,
        t=np.array(translation, dtype=np.float64),
        dist=tuple(dist) if any(dist) else (),
        line=where[0] + 1,
    )


def parse_rig(text: str, display: str, source: Path) -> Rig:
    """Parse rig YAML text; raises DiagnosticError listing every problem with its line."""
    check = _Checker(display, text)
    try:
        data = bounded_yaml(preserve_quotes=False).load(text)
    except YAMLError as exc:
        found = yaml_problem(exc, text)
        position = (found.line, found.column) if found.line is not None else (0, 0)
        check.fail(f"the rig file is not valid YAML: {found.problem}", position)
        raise DiagnosticError(check.problems) from None
    if not isinstance(data, CommentedMap) or "cameras" not in data:
        raise DiagnosticError([error("E601", "the rig file has no `cameras:` list", file=display)])
    for key in data:
        if key not in TOP_KEYS:
            check.fail(
                f"unknown key `{key}` in the rig file",
                tuple(data.lc.key(key)),
                help=suggestion_help(str(key), TOP_KEYS),
            )
    cameras_node = data["cameras"]
    if not isinstance(cameras_node, CommentedSeq) or not cameras_node:
        check.fail("`cameras` must be a non-empty list", _value_position(data, "cameras"))
        raise DiagnosticError(check.problems)
    cameras: list[Camera] = []
    seen: dict[str, int] = {}
    for index, node in enumerate(cameras_node):
        where = _item_position(cameras_node, index)
        camera = _camera(check, node, where, index)
        if camera is None:
            continue
        if camera.name in seen:
            check.fail(
                f"two cameras are named `{camera.name}` (lines {seen[camera.name]} and "
                f"{where[0] + 1})",
                _value_position(node, "name"),
            )
        seen.setdefault(camera.name, where[0] + 1)
        cameras.append(camera)
    radius = DEFAULT_SPHERE_RADIUS
    if "sphere_radius" in data:
        value = data["sphere_radius"]
        if not _is_number(value) or not math.isfinite(value) or value <= 0:
            check.fail(
                f"`sphere_radius` must be a positive number of metres, not `{quoted(value)}`",
                _value_position(data, "sphere_radius"),
            )
        else:
            radius = float(value)
    first = next((c for c in cameras if c.line == _item_position(cameras_node, 0)[0] + 1), None)
    if first is not None and (
        float(np.abs(first.R - np.eye(3)).max()) > ORTHONORMAL_TOLERANCE
        or float(np.abs(first.t).max()) > 1e-9
    ):
        check.fail(
            f"camera 0 (`{first.name}`) is the reference camera: its `R` must be the identity "
            "and its `t` zero",
            (first.line - 1, 0),
            notes=("every camera's `R`, `t` take camera-0 coordinates into that camera's",),
        )
    for camera in cameras:
        centre = float(np.linalg.norm(camera.t))
        if centre >= radius:
            check.fail(
                f"camera `{camera.name}` is {centre:.3g} m from camera 0, outside the "
                f"{radius:g} m stitching sphere",
                (camera.line - 1, 0),
                help="make `sphere_radius` larger than the rig",
            )
    if check.problems:
        raise DiagnosticError(check.problems)
    return Rig(source=source, cameras=tuple(cameras), sphere_radius=radius)


def load_rig(path: Path, display: str | None = None) -> Rig:
    """Read and validate `rig.yaml`; raises DiagnosticError (E600 unreadable, E601 content)."""
    shown = display or display_name(path)
    try:
        text = read_text(path, shown)
    except DiagnosticError as exc:
        # The reader's words (missing, a folder, a FIFO, not UTF-8) under the rig's code.
        message = exc.diagnostics[0].message.removeprefix("file ")
        raise DiagnosticError([error("E600", f"rig file {message}", file=shown)]) from None
    return parse_rig(text, shown, path)
