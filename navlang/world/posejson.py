"""navlang JSON pose graphs (the paper's MFG keyposes).

`{"keyposes": [{"id": 0, "R": [[...], [...], [...]], "t": [x, y, z]}, ...], "edges": [[0, 1]]}`
with R, t the world-to-camera pose of the reference camera, so the position is -R^T t (paper
Sec. III-D). A hand-written keypose may give its `position` instead (x, y[, z] in world
coordinates), with an optional `yaw` (radians, a turn about +z) or `quaternion` ([qx, qy, qz,
qw]) giving the body's orientation in world coordinates (x forward, z up). Orientations
(`PoseGraph.orientations`) are known when every keypose gives one: R (camera 0's, turned into
the body's by `posegraph.body_from_camera`), `yaw` or `quaternion`; else they are None. Other
keys inside a keypose are ignored; a key written twice in any object is an error (JSON readers
keep the last silently). The file is read with the fast C parser; only when
something is wrong is it read again with a parser that remembers where each object and list
starts, so the error can name its line.
"""

from __future__ import annotations

import json
import json.decoder
import json.scanner
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from navlang.diagnostics import Diagnostic, DiagnosticError, Label, error, suggestion_help
from navlang.source import SourceFile, Span
from navlang.textlimits import limit_error
from navlang.world.model import PoseGraph
from navlang.world.posecheck import UNIT_TOLERANCE, bad_rotations
from navlang.world.posegraph import body_from_camera
from navlang.world.table import MAX_PROBLEMS

TOP_KEYS = ("keyposes", "edges")
# the pure-Python pieces of the json module, which take and return positions (untyped)
_DECODER_MODULE: Any = json.decoder
_SCANNER_MODULE: Any = json.scanner


# A JSON scalar token, to give a span its length; and the characters that give JSON its shape.
_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|-?[0-9][0-9.eE+-]*|true|false|null')
_STRUCTURE = re.compile(r'["{}\[\],:]')


class _Object(dict[str, Any]):
    offset = 0


class _Array(list[Any]):
    offset = 0


# What `_Reader._keypose` gives for a sound keypose: its id; its position, or None when `R`
# and `t` give it; those (R, t); its orientation as a quaternion (qx, qy, qz, qw), or None
# (given by R, or not given).
_Checked = tuple[
    int,
    tuple[float, float, float] | None,
    tuple[Any, Any] | None,
    tuple[float, float, float, float] | None,
]


def _members(text: str, start: int) -> list[tuple[int, int]]:
    """(start of the key or item, start of the value) of each member of the object or array
    whose `{` or `[` is at `start`. Strings are skipped whole; only the characters that give
    JSON its shape are looked at one by one."""
    out: list[tuple[int, int]] = []
    depth = 0
    i = start
    while (found := _STRUCTURE.search(text, i)) is not None:
        i = found.start()
        char = text[i]
        if char == '"':
            i += len(_token(text, i))
            continue
        if char in "{[":
            depth += 1
            if depth == 1:
                first = _skip_space(text, i + 1)
                if text[first : first + 1] not in ("}", "]"):
                    out.append((first, first))
        elif char in "}]":
            depth -= 1
            if depth == 0:
                break
        elif depth == 1 and char == ",":
            begin = _skip_space(text, i + 1)
            out.append((begin, begin))
        elif depth == 1 and char == ":":
            out[-1] = (out[-1][0], _skip_space(text, i + 1))
        i += 1
    return out


def _token(text: str, at: int) -> str:
    """The scalar starting at `at`, or the one character there (`{`, `[`)."""
    found = _TOKEN.match(text, at)
    return found.group() if found else text[at : at + 1]


def _skip_space(text: str, i: int) -> int:
    while i < len(text) and text[i].isspace():
        i += 1
    return i


def _positioned_loads(text: str) -> Any:
    def parse_object(s_and_end: tuple[str, int], *rest: Any) -> tuple[_Object, int]:
        value, end = _DECODER_MODULE.JSONObject(s_and_end, *rest)
        out = _Object(value)
        out.offset = s_and_end[1] - 1
        return out, end

    def parse_array(s_and_end: tuple[str, int], *rest: Any) -> tuple[_Array, int]:
        value, end = _DECODER_MODULE.JSONArray(s_and_end, *rest)
        out = _Array(value)
        out.offset = s_and_end[1] - 1
        return out, end

    decoder: Any = json.JSONDecoder()
    decoder.parse_object = parse_object
    decoder.parse_array = parse_array
    decoder.memo = {}
    decoder.scan_once = _SCANNER_MODULE.py_make_scanner(decoder)
    return decoder.decode(text)


class _RepeatedKey(Exception):
    """Raised by `_unique_keys` while decoding: an object holds one key twice."""


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """`object_pairs_hook` of the fast parse: JSON readers keep the last of two equal keys
    silently (a keypose written with two `position`s would stand at the second)."""
    found = dict(pairs)
    if len(found) != len(pairs):
        raise _RepeatedKey
    return found


def read_navlang_json(path: Path, text: str, display: str) -> PoseGraph:
    try:
        data = json.loads(text, object_pairs_hook=_unique_keys)
    except _RepeatedKey:
        raise DiagnosticError([_repeated_key(SourceFile(display, text))]) from None
    except json.JSONDecodeError as exc:
        source = SourceFile(display, text)
        at = source.line_starts[exc.lineno - 1] + exc.colno - 1
        raise DiagnosticError(
            [
                error(
                    "E317",
                    f"pose graph is not valid JSON: {exc.msg.lower()}",
                    source.span(at, at + 1),
                )
            ]
        ) from None
    except (RecursionError, ValueError) as exc:
        raise limit_error("E317", "pose graph", SourceFile(display, text), exc) from None
    try:
        return _Reader(path, display, None).read(data)
    except DiagnosticError:
        source = SourceFile(display, text)
        try:
            positioned = _positioned_loads(text)
        except RecursionError as exc:  # the pure-Python parser nests deeper per level
            raise limit_error("E317", "pose graph", source, exc) from None
        _Reader(path, display, source).read(positioned)
        raise


def _repeated_key(source: SourceFile) -> Diagnostic:
    """The E317 for the first object (in file order of its `{`) that holds a key twice, at
    both places. Only called once the fast parse found one."""
    text = source.text
    for start in _object_starts(text):
        first: dict[str, int] = {}
        for key_at, _ in _members(text, start):
            key = json.loads(_token(text, key_at))
            if key not in first:
                first[key] = key_at
                continue
            there = source.span(first[key], first[key] + len(_token(text, first[key])))
            where = "the pose graph" if start == _skip_space(text, 0) else "one object"
            return error(
                "E317",
                f"key `{key}` appears twice in {where}",
                source.span(key_at, key_at + len(_token(text, key_at))),
                "again here",
                secondary=[Label(there, "first here")],
                help="JSON readers keep one of the two silently; merge them into one",
            )
    # unreachable: the fast parse found a repeated key, and the scan decodes keys as it does
    return error("E317", "a key appears twice in one object of the pose graph", file=source.name)


def _object_starts(text: str) -> Any:
    """The offset of every `{` outside strings, in file order, in one pass."""
    i = 0
    while (found := _STRUCTURE.search(text, i)) is not None:
        i = found.start()
        if text[i] == '"':
            i += len(_token(text, i))
            continue
        if text[i] == "{":
            yield i
        i += 1


def _is_int(value: Any) -> bool:
    """A whole number that fits an int64 id."""
    return isinstance(value, int) and not isinstance(value, bool) and abs(value) < 2**63


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


class _Reader:
    """Checks the decoded data; with `source`, diagnostics point at lines."""

    def __init__(self, path: Path, display: str, source: SourceFile | None) -> None:
        self.path = path
        self.display = display
        self.source = source
        self.problems: list[Diagnostic] = []
        self.members: dict[int, list[tuple[int, int]]] = {}

    def where(self, value: Any) -> Span | None:
        offset = getattr(value, "offset", None)
        if self.source is None or offset is None:
            return None
        return self.source.span(offset, offset + 1)

    def at(self, container: Any, member: str | int, *, key: bool = False) -> Span | None:
        """The span of a member's value (or key) in `container`, else of the container."""
        if self.source is None or not isinstance(container, _Object | _Array):
            return self.where(container)
        text = self.source.text
        if container.offset not in self.members:  # a list with many bad items is read once
            self.members[container.offset] = _members(text, container.offset)
        members = self.members[container.offset]
        offset = None
        if isinstance(container, _Array) and isinstance(member, int) and member < len(members):
            offset = members[member][0]
        elif isinstance(container, _Object):
            # The last of duplicate keys wins, as in the decoded value.
            found = {json.loads(_token(text, k)): (k, v) for k, v in members}
            if member in found:
                offset = found[str(member)][0 if key else 1]
        if offset is None:
            return self.where(container)
        return self.source.span(offset, offset + len(_token(text, offset)))

    def problem(self, code: str, message: str, at: Any, label: str = "", **extra: Any) -> None:
        span = at if isinstance(at, Span) else self.where(at)
        if span is None:
            self.problems.append(error(code, message, file=self.display, **extra))
        else:
            self.problems.append(error(code, message, span, label, **extra))
        if len(self.problems) >= MAX_PROBLEMS:
            self.stop()

    def stop(self) -> None:
        if self.problems:
            raise DiagnosticError(self.problems)

    def read(self, data: Any) -> PoseGraph:
        if not isinstance(data, dict):
            self.problem("E317", "pose graph JSON must be an object with `keyposes`", data)
            self.stop()
        for key in sorted(data):
            if key not in TOP_KEYS:
                self.problem(
                    "E317",
                    f"unknown key `{key}` in the pose graph JSON",
                    self.at(data, key, key=True),
                    "not a key of the pose graph",
                    help=suggestion_help(key, TOP_KEYS),
                )
        keyposes = data.get("keyposes")
        if keyposes is None:
            self.problem("E317", "pose graph JSON has no `keyposes`", data, "in this object")
        elif not isinstance(keyposes, list):
            self.problem("E317", "`keyposes` must be a list of keyposes", data, "in this object")
        elif not keyposes:
            self.problem("E316", "pose graph has no keyposes", keyposes, "empty list")
        self.stop()
        # posed: (row, R, t) of the keyposes given by R and t; turns: the orientation of the
        # others, as a quaternion, or None
        ids: list[int] = []
        places: list[tuple[float, float, float] | None] = []
        posed: list[tuple[int, Any, Any]] = []
        turns: list[tuple[float, float, float, float] | None] = []
        for index in range(len(keyposes)):
            checked = self._keypose(keyposes, index)
            if checked:
                ident, place, pose, turn = checked
                if pose is not None:
                    posed.append((len(ids), *pose))
                ids.append(ident)
                places.append(place)
                turns.append(turn)
        self.stop()
        positions = np.array(
            [p if p is not None else (0.0, 0.0, 0.0) for p in places], dtype=np.float64
        ).reshape(-1, 3)
        # Known when every keypose gives one; the rows of R-and-t keyposes are filled below.
        orientations = None
        if all(t is not None or p is None for t, p in zip(turns, places, strict=True)):
            orientations = np.array(
                [t if t is not None else (0.0, 0.0, 0.0, 1.0) for t in turns], dtype=np.float64
            ).reshape(-1, 4)
        if posed:
            rows = [row for row, _, _ in posed]
            rotation = np.array([r for _, r, _ in posed], dtype=np.float64)
            for bad in bad_rotations(rotation)[:MAX_PROBLEMS]:
                self.problem(
                    "E315",
                    f"keypose `{ids[rows[bad]]}` has an `R` that is not a rotation",
                    keyposes[rows[bad]].get("R"),
                    "not orthonormal with determinant 1",
                )
            translation = np.array([t for _, _, t in posed], dtype=np.float64)
            positions[rows] = -np.einsum("nji,nj->ni", rotation, translation)
            if orientations is not None:
                orientations[rows] = body_from_camera(rotation)
        id_array = np.array(ids, dtype=np.int64)
        self._duplicates(id_array, keyposes)
        edges = self._edges(data.get("edges", []), set(ids))
        self.stop()
        return PoseGraph(
            source=self.path,
            ids=id_array,
            positions=positions,
            edges=edges,
            orientations=orientations,
            format="navlang-json",
        )

    def _keypose(self, keyposes: list[Any], index: int) -> _Checked | None:
        """(id, position, None, orientation or None) for a keypose given by `position`,
        (id, None, (R, t), None) for one given by `R` and `t`; None when it has problems
        (reported)."""
        keypose = keyposes[index]
        if not isinstance(keypose, dict):
            self.problem("E317", f"keypose {index} must be an object", self.at(keyposes, index))
            return None
        ok = True
        ident: Any = keypose.get("id")
        if not _is_int(ident):
            self.problem(
                "E317", f"keypose {index} needs a whole-number `id`", self.at(keypose, "id")
            )
            ok = False
        if "position" in keypose:
            return self._placed(keypose, index, ident, ok)
        checks: list[tuple[str, Callable[[Any], bool], str]] = [
            ("R", _matrix3, "a 3x3 list of numbers"),
            ("t", _vector3, "a list of 3 numbers"),
        ]
        name = f"`{ident}`" if _is_int(ident) else str(index)
        for key, check, shape in checks:
            ok = self._shaped(keypose, name, key, check, shape) and ok
        return (int(ident), None, (keypose["R"], keypose["t"]), None) if ok else None

    def _shaped(
        self, keypose: dict[str, Any], name: str, key: str, check: Callable[[Any], bool], shape: str
    ) -> bool:
        """Whether `keypose[key]` has the shape `check` wants and finite numbers (else say so)."""
        value = keypose.get(key)
        if not check(value):
            self.problem(
                "E317", f"`{key}` of keypose {name} must be {shape}", self.at(keypose, key)
            )
            return False
        if not np.isfinite(np.asarray(value, dtype=np.float64)).all():
            self.problem("E312", f"`{key}` of keypose {name} is not finite", value)
            return False
        return True

    def _placed(self, keypose: dict[str, Any], index: int, ident: Any, ok: bool) -> _Checked | None:
        """A keypose given by `position` and at most one of `yaw`, `quaternion`."""
        name = f"`{ident}`" if _is_int(ident) else str(index)
        both = [key for key in ("R", "t") if key in keypose]
        if both:
            self.problem(
                "E317",
                f"keypose {name} gives both `position` and `{both[0]}`",
                self.at(keypose, both[0], key=True),
                "one way of giving the pose",
                help="give either `position` (world coordinates) or the world-to-camera "
                "`R` and `t`",
            )
            ok = False
        if "yaw" in keypose and "quaternion" in keypose:
            self.problem(
                "E317",
                f"keypose {name} gives both `yaw` and `quaternion`",
                self.at(keypose, "quaternion", key=True),
                "a second orientation",
                help="keep one of them",
            )
            ok = False
        shapes: list[tuple[str, Callable[[Any], bool], str]] = [
            ("position", _point, "a list of 2 or 3 numbers (x, y[, z])"),
            ("yaw", _is_number, "a number (radians)"),
            ("quaternion", _vector4, "a list of 4 numbers (qx, qy, qz, qw)"),
        ]
        for key, check, shape in shapes:
            if key not in keypose:
                continue
            if not self._shaped(keypose, name, key, check, shape):
                ok = False
                continue
            length = float(np.linalg.norm(keypose[key]))
            if key == "quaternion" and abs(length - 1.0) > UNIT_TOLERANCE:
                self.problem(
                    "E315",
                    f"keypose {name} has a quaternion of length {length:.6g}, not 1",
                    self.at(keypose, key),
                    "not a unit quaternion",
                    help="write the rotation as a unit quaternion [qx, qy, qz, qw]",
                )
                ok = False
        if not ok:
            return None
        x, y, *z = (float(v) for v in keypose["position"])
        return int(ident), (x, y, z[0] if z else 0.0), None, _turn(keypose)

    def _duplicates(self, ids: Any, keyposes: list[Any]) -> None:
        first: dict[int, int] = {}
        for index, ident in enumerate(ids.tolist()):
            if ident not in first:
                first[ident] = index
                continue
            before = self.at(keyposes[first[ident]], "id")
            self.problem(
                "E313",
                f"duplicate keypose id `{ident}`",
                self.at(keyposes[index], "id"),
                "defined again here",
                secondary=[Label(before, "first defined here")] if before else [],
            )

    def _edges(self, edges: Any, known: set[int]) -> Any:
        if not isinstance(edges, list):
            self.problem("E317", "`edges` must be a list of [i, j] pairs", edges)
            return np.zeros((0, 2), dtype=np.int64)
        pairs = []
        for index, edge in enumerate(edges):
            if not (isinstance(edge, list) and len(edge) == 2 and all(map(_is_int, edge))):
                self.problem(
                    "E317", f"edge {index} must be a pair of keypose ids", self.at(edges, index)
                )
                continue
            for side, end in enumerate(edge):
                if end not in known:
                    self.problem(
                        "E314",
                        f"edge {index} refers to keypose `{end}`, which is not in the pose graph",
                        self.at(edge, side),
                        "unknown keypose",
                    )
            pairs.append(edge)
        return np.array(pairs, dtype=np.int64).reshape(-1, 2)


def _turn(keypose: dict[str, Any]) -> tuple[float, float, float, float] | None:
    """The unit quaternion of a checked keypose's `yaw` (a turn about +z) or `quaternion`
    (normalised), or None. Plain floats: a file may hold 1e5 keyposes."""
    if "yaw" in keypose:
        half = float(keypose["yaw"]) / 2.0
        return (0.0, 0.0, math.sin(half), math.cos(half))
    if "quaternion" in keypose:
        qx, qy, qz, qw = (float(v) for v in keypose["quaternion"])
        length = math.hypot(qx, qy, qz, qw)
        return (qx / length, qy / length, qz / length, qw / length)
    return None


def _vector3(value: Any) -> bool:
    return isinstance(value, list) and len(value) == 3 and all(map(_is_number, value))


def _point(value: Any) -> bool:
    return isinstance(value, list) and len(value) in (2, 3) and all(map(_is_number, value))


def _vector4(value: Any) -> bool:
    return isinstance(value, list) and len(value) == 4 and all(map(_is_number, value))


def _matrix3(value: Any) -> bool:
    return isinstance(value, list) and len(value) == 3 and all(map(_vector3, value))
