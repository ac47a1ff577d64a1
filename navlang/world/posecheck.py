"""Checks shared by the pose-graph readers: ids, edge ends, rotations."""

from __future__ import annotations

import numpy as np

from navlang.diagnostics import Label, error
from navlang.world.table import MAX_PROBLEMS, Floats, Ints, Rows, TextTable

UNIT_TOLERANCE = 1e-3


def check_quaternions(
    table: TextTable, rows: Rows, column: int, what: str, token_offset: int = 1
) -> None:
    """Quaternions (qx, qy, qz, qw) in `rows.values[:, column:column + 4]` must be unit."""
    if len(rows.values) == 0:
        return
    norms = np.linalg.norm(rows.values[:, column : column + 4], axis=1)
    for row in np.flatnonzero(~(np.abs(norms - 1.0) <= UNIT_TOLERANCE))[:MAX_PROBLEMS]:
        line = int(rows.lines[row])
        table.problem(
            error(
                "E315",
                f"{what} on line {line} has a quaternion of length {norms[row]:.6g}, not 1",
                table.span(line, column + token_offset),
                "quaternion starts here",
                help="write the rotation as a unit quaternion qx qy qz qw",
            )
        )


def rotation_from_quaternions(q: Floats) -> Floats:
    """(n, 4) quaternions (qx, qy, qz, qw), normalised here, as (n, 3, 3) rotations."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    out = np.empty((len(q), 3, 3))
    out[:, 0, 0] = 1 - 2 * (y * y + z * z)
    out[:, 0, 1] = 2 * (x * y - z * w)
    out[:, 0, 2] = 2 * (x * z + y * w)
    out[:, 1, 0] = 2 * (x * y + z * w)
    out[:, 1, 1] = 1 - 2 * (x * x + z * z)
    out[:, 1, 2] = 2 * (y * z - x * w)
    out[:, 2, 0] = 2 * (x * z - y * w)
    out[:, 2, 1] = 2 * (y * z + x * w)
    out[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return out


def bad_rotations(rotations: Floats) -> np.ndarray:
    """Rows of (n, 3, 3) that are not orthonormal with determinant +1 (within tolerance)."""
    gram = np.einsum("nji,njk->nik", rotations, rotations)
    off = np.abs(gram - np.eye(3)).max(axis=(1, 2))
    det = np.linalg.det(rotations)
    return np.flatnonzero(~((off <= UNIT_TOLERANCE) & (np.abs(det - 1) <= UNIT_TOLERANCE)))


def check_duplicates(table: TextTable, ids: Ints, lines: Ints, what: str) -> None:
    order = np.argsort(ids, kind="stable")
    ranked = ids[order]
    repeat = np.flatnonzero(ranked[1:] == ranked[:-1]) + 1
    if len(repeat) == 0:
        return
    # the first occurrence of each repeated id: the start of its run in the sorted order
    run_start = np.flatnonzero(np.concatenate(([True], ranked[1:] != ranked[:-1])))
    first_of = run_start[np.searchsorted(run_start, repeat, side="right") - 1]
    for at, first in list(zip(repeat.tolist(), first_of.tolist(), strict=True))[:MAX_PROBLEMS]:
        line, before = int(lines[order[at]]), int(lines[order[first]])
        table.problem(
            error(
                "E313",
                f"duplicate {what} `{int(ranked[at])}`",
                table.span(line, 1),
                "defined again here",
                secondary=[Label(table.span(before, 1), f"first defined on line {before}")],
            )
        )


def check_edge_ends(
    table: TextTable, ids: Ints, edges: Ints, lines: Ints, token_offset: int
) -> None:
    known = np.isin(edges, ids)
    for row, end in np.argwhere(~known)[:MAX_PROBLEMS]:
        line = int(lines[row])
        vertex = int(edges[row, end])
        table.problem(
            error(
                "E314",
                f"edge on line {line} refers to vertex `{vertex}`, which is not in the pose graph",
                table.span(line, int(end) + token_offset),
                "unknown vertex",
            )
        )
