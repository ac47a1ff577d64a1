"""Pose-graph reading: format detection and dispatch to the readers.

Position conventions (the contract, also in docs/formats.md):
g2o `VERTEX_SE2 id x y theta` -> (x, y, 0); `VERTEX_SE3:QUAT id x y z qx qy qz qw` -> (x, y, z);
TUM `timestamp tx ty tz qx qy qz qw` -> (tx, ty, tz), ids 0..n-1; KITTI 3x4 [R|t] -> t, ids
0..n-1; navlang JSON keypose (R, t world-to-camera) -> -R^T t.
"""

from __future__ import annotations

from pathlib import Path

from navlang.diagnostics import DiagnosticError, error
from navlang.world.files import POSEGRAPH_LIMIT, display_name, read_bytes
from navlang.world.model import PoseGraph

FORMATS = ("g2o", "tum", "kitti", "navlang-json")
_BY_SUFFIX = {".g2o": "g2o", ".json": "navlang-json"}


def read_posegraph(path: Path, fmt: str = "auto") -> PoseGraph:
    """Read a pose graph. Raises `DiagnosticError` naming file and line for bad input."""
    display = display_name(path)
    data = read_bytes(path, display, POSEGRAPH_LIMIT)
    chosen = detect_format(path, data) if fmt == "auto" else fmt
    if chosen == "navlang-json":
        from navlang.world.posejson import read_navlang_json

        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            raise DiagnosticError(
                [error("E300", f"`{display}` is not UTF-8 text", file=display)]
            ) from None
        return read_navlang_json(path, text.removeprefix("\ufeff"), display)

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
