"""g2o pose graphs: `VERTEX_SE2`, `VERTEX_SE3:QUAT`, `EDGE_SE2`, `EDGE_SE3:QUAT`.

Positions: `VERTEX_SE2 id x y theta` -> (x, y, 0); `VERTEX_SE3:QUAT id x y z qx qy qz qw` ->
(x, y, z). Orientations (`PoseGraph.orientations`, unit quaternions qx qy qz qw): theta -> a
turn by theta about +z; (qx, qy, qz, qw) -> itself, normalised. A file with edges but no vertex
lines gets positions and orientations chained from the edge measurements along a breadth-first
spanning tree from the smallest id.
"""

from __future__ import annotations

from collections import deque
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from navlang.diagnostics import Diagnostic, error, warning
from navlang.world.model import PoseGraph
from navlang.world.posecheck import (
    check_duplicates,
    check_edge_ends,
    check_quaternions,
    rotation_from_quaternions,
)
from navlang.world.posegraph import (
    quaternions_about_z,
    quaternions_from_rotations,
    unit_quaternions,
)
from navlang.world.table import Floats, Ints, Rows, TextTable, whole_ids

# tag -> numbers after the tag
SHAPES = {
    b"VERTEX_SE2": 4,
    b"VERTEX_SE3:QUAT": 8,
    b"EDGE_SE2": 11,
    b"EDGE_SE3:QUAT": 30,
}


def read_g2o(path: Path, table: TextTable) -> PoseGraph:
    rows, skipped, first_skipped = _classify(table)
    v2, v3 = rows[b"VERTEX_SE2"], rows[b"VERTEX_SE3:QUAT"]
    e2, e3 = rows[b"EDGE_SE2"], rows[b"EDGE_SE3:QUAT"]
    check_quaternions(table, _finite(table, v3), 4, "vertex")
    check_quaternions(table, _finite(table, e3), 5, "edge")
    v_ids = [whole_ids(table, r, [0], "vertex") for r in (v2, v3)]
    e_ids = [whole_ids(table, r, [0, 1], "edge") for r in (e2, e3)]
    table.stop()

    vertex_lines = np.concatenate((v2.lines, v3.lines))
    order = np.argsort(vertex_lines, kind="stable")
    ids = np.concatenate((v_ids[0][:, 0], v_ids[1][:, 0]))[order]
    positions = np.concatenate(
        (np.column_stack((v2.values[:, 1:3], np.zeros(len(v2.values)))), v3.values[:, 1:4])
    )[order]
    orientations = np.concatenate(
        (quaternions_about_z(v2.values[:, 3]), unit_quaternions(v3.values[:, 4:8]))
    )[order]
    vertex_lines = vertex_lines[order]
    edge_lines = np.concatenate((e2.lines, e3.lines))
    edge_order = np.argsort(edge_lines, kind="stable")
    edges = np.concatenate((e_ids[0], e_ids[1]))[edge_order].reshape(-1, 2)
    edge_lines = edge_lines[edge_order]

    warnings: list[Diagnostic] = []
    if len(ids) == 0 and len(edges) == 0:
        notes = [_skipped_note(skipped)] if skipped else []
        table.problem(
            error(
                "E316",
                "pose graph has no vertex or edge lines",
                file=table.display,
                notes=notes,
                help="g2o lines start with `VERTEX_SE2`, `VERTEX_SE3:QUAT`, `EDGE_SE2` or "
                "`EDGE_SE3:QUAT`",
            )
        )
        table.stop()
    if len(ids):
        check_duplicates(table, ids, vertex_lines, "vertex id")
        check_edge_ends(table, ids, edges, edge_lines, token_offset=1)
        table.stop()
    else:
        ids, positions, orientations, parts = _chain(e2, e3, e_ids[0], e_ids[1])
        if parts > 1:
            warnings.append(
                warning(
                    "W312",
                    f"the edges-only pose graph falls into {parts} unconnected parts",
                    file=table.display,
                    notes=["each part is chained from its smallest id, placed at the origin"],
                )
            )

    indefinite, first_bad = _indefinite(e2, e3)
    if indefinite:
        warnings.append(
            warning(
                "W310",
                f"{indefinite} of {len(edges)} edges have an information matrix that is not "
                "positive definite",
                table.span(first_bad),
                "the first one",
                notes=["navlang uses only which poses the edges connect, so it goes on"],
            )
        )
    if skipped:
        total = sum(skipped.values())
        warnings.append(
            warning(
                "W311",
                f"skipped {total} line{'s' if total != 1 else ''} with tags navlang does not read",
                table.span(first_skipped, 0),
                "the first one",
                notes=[_skipped_note(skipped)],
            )
        )
    return PoseGraph(
        source=path,
        ids=ids,
        positions=positions,
        edges=edges,
        orientations=orientations,
        skipped=skipped,
        indefinite_information=indefinite,
        format="g2o",
        warnings=tuple(warnings),
    )


def _skipped_note(skipped: dict[str, int]) -> str:
    return "skipped: " + ", ".join(f"`{tag}` x{count}" for tag, count in sorted(skipped.items()))


def _classify(table: TextTable) -> tuple[dict[bytes, Rows], dict[str, int], int]:
    """Rows per tag; unknown tags counted; the line of the first skipped line (or 0)."""
    fast = {tag: table.starts_with(tag + b" ") for tag in SHAPES}
    known = table.skippable()
    for mask in fast.values():
        known |= mask
    odd: dict[bytes, list[int]] = {tag: [] for tag in SHAPES}
    skipped: dict[str, int] = {}
    first_skipped = 0
    for line in (np.flatnonzero(~known) + 1).tolist():
        tokens = table.text(line).split("#", 1)[0].split()
        if not tokens:
            continue
        tag = tokens[0].encode("utf-8", errors="replace")
        if tag in odd:
            odd[tag].append(line)
            continue
        name = tokens[0][:40]
        skipped[name] = skipped.get(name, 0) + 1
        first_skipped = first_skipped or line
    rows = {}
    for tag, columns in SHAPES.items():
        what = tag.decode()
        lines = (np.flatnonzero(fast[tag]) + 1).astype(np.int64)
        main = table.rows(lines, columns, what, tag=tag + b" ")
        extra = table.rows(np.array(odd[tag], dtype=np.int64), columns, what, tag=tag, fast=False)
        if len(extra.lines):
            merged = np.concatenate((main.lines, extra.lines))
            order = np.argsort(merged, kind="stable")
            main = Rows(np.concatenate((main.values, extra.values))[order], merged[order])
        rows[tag] = main
    return rows, skipped, first_skipped


def _finite(table: TextTable, rows: Rows) -> Rows:
    """`rows` without the lines already reported for a value that is not finite (E312), so a
    NaN quaternion is one clear error, not also one of length nan. Free when nothing is wrong."""
    if not table.problems:
        return rows
    keep = np.isfinite(rows.values).all(axis=1)
    return Rows(rows.values[keep], rows.lines[keep])


def _indefinite(e2: Rows, e3: Rows) -> tuple[int, int]:
    """How many information matrices are not positive definite, and the first one's line."""
    bad = np.concatenate(
        (
            _not_positive_definite(e2.values[:, 5:11], 3),
            _not_positive_definite(e3.values[:, 9:30], 6),
        )
    )
    found = np.concatenate((e2.lines, e3.lines))[bad]
    return len(found), int(found.min()) if len(found) else 0


def _not_positive_definite(packed: Floats, size: int) -> NDArray[np.bool_]:
    """Rows of packed upper-triangular symmetric matrices that are not positive definite.

    Gaussian elimination on the packed columns, vectorised over the rows: a symmetric matrix
    is positive definite exactly when every pivot is positive."""
    column = iter(range(packed.shape[1]))
    a = [[np.empty(0)] * size for _ in range(size)]
    for i in range(size):
        for j in range(i, size):
            a[i][j] = packed[:, next(column)].copy()
    bad = np.zeros(len(packed), dtype=bool)
    for k in range(size):
        pivot = a[k][k]
        bad |= ~(pivot > 0)
        safe = np.where(pivot > 0, pivot, 1.0)
        for i in range(k + 1, size):
            factor = a[k][i] / safe
            for j in range(i, size):
                a[i][j] -= factor * a[k][j]
    return bad


def _relative(e2: Rows, e3: Rows) -> Floats:
    """Edge measurements as 4x4 transforms (m, 4, 4), SE2 edges first."""
    m2, m3 = len(e2.values), len(e3.values)
    out = np.tile(np.eye(4), (m2 + m3, 1, 1))
    if m2:
        dx, dy, dt = e2.values[:, 2], e2.values[:, 3], e2.values[:, 4]
        c, s = np.cos(dt), np.sin(dt)
        out[:m2, 0, 0], out[:m2, 0, 1], out[:m2, 1, 0], out[:m2, 1, 1] = c, -s, s, c
        out[:m2, 0, 3], out[:m2, 1, 3] = dx, dy
    if m3:
        out[m2:, :3, :3] = rotation_from_quaternions(e3.values[:, 5:9])
        out[m2:, :3, 3] = e3.values[:, 2:5]
    return out


def _chain(e2: Rows, e3: Rows, ids2: Ints, ids3: Ints) -> tuple[Ints, Floats, Floats, int]:
    """Positions and orientations (unit quaternions) from edge measurements along a BFS tree
    from the smallest id of each part."""
    pairs = np.concatenate((ids2, ids3)).reshape(-1, 2)
    lines = np.concatenate((e2.lines, e3.lines))
    measured = _relative(e2, e3)
    ids = np.unique(pairs)
    row = {int(i): k for k, i in enumerate(ids.tolist())}
    # neighbours sorted by (id, file line) so the tree is the same on every run
    adjacency: list[list[tuple[int, int, int, bool]]] = [[] for _ in ids]
    for k, (i, j) in enumerate(pairs.tolist()):
        adjacency[row[i]].append((j, int(lines[k]), k, True))
        adjacency[row[j]].append((i, int(lines[k]), k, False))
    for entries in adjacency:
        entries.sort()
    poses = np.zeros((len(ids), 4, 4))
    seen = np.zeros(len(ids), dtype=bool)
    parts = 0
    # Huge measurements overflow quietly; the loader refuses such positions (E318).
    with np.errstate(over="ignore", invalid="ignore"):
        for root in range(len(ids)):
            if seen[root]:
                continue
            parts += 1
            seen[root] = True
            poses[root] = np.eye(4)
            queue = deque([root])
            while queue:
                here = queue.popleft()
                for other, _, k, forward in adjacency[here]:
                    there = row[other]
                    if seen[there]:
                        continue
                    seen[there] = True
                    step = measured[k] if forward else _inverse(measured[k])
                    poses[there] = poses[here] @ step
                    queue.append(there)
    orientations = quaternions_from_rotations(poses[:, :3, :3])
    return ids.astype(np.int64), poses[:, :3, 3].copy(), orientations, parts


def _inverse(transform: Floats) -> Floats:
    out = np.eye(4)
    rotation = transform[:3, :3]
    out[:3, :3] = rotation.T
    out[:3, 3] = -rotation.T @ transform[:3, 3]
    return out
