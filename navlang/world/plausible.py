"""The pose graph checked against itself: vertices far from every one of their neighbours.

One mistyped coordinate (digits slipped into `14.967651`) moves a vertex thousands of kilometres;
the roadmap is still built, and paths through it come out that long. Real pose graphs have edges
at most a few hundred times their median length (the public datasets of docs/datasets.md reach
350x, in a dense indoor graph), so a vertex whose every edge is over `FACTOR` times the median is
reported. A single long edge between vertices that also have ordinary edges is a plausible loop
closure and is not.
"""

from __future__ import annotations

import numpy as np

from navlang.diagnostics import Diagnostic, warning
from navlang.world.ids import rows_of
from navlang.world.model import PoseGraph

FACTOR = 1000.0
_LISTED = 5


def far_vertices(graph: PoseGraph, display: str) -> Diagnostic | None:
    """A W313 naming the vertices far from all their neighbours, or None."""
    ids = np.asarray(graph.ids, dtype=np.int64)
    edges = np.asarray(graph.edges, dtype=np.int64).reshape(-1, 2)
    edges = edges[edges[:, 0] != edges[:, 1]]
    if ids.size < 3 or edges.shape[0] < 2:
        return None
    rows, _ = rows_of(ids, edges)  # the reader has checked that every end is a vertex
    positions = np.asarray(graph.positions, dtype=np.float64)
    moves = positions[rows[:, 0]] - positions[rows[:, 1]]
    lengths = np.sqrt(np.einsum("ij,ij->i", moves, moves))
    moving = lengths[lengths > 0]
    if moving.size == 0:
        return None
    median = float(np.median(moving))
    long = lengths > FACTOR * median
    if not long.any():
        return None
    count = np.bincount(rows.ravel(), minlength=ids.size)
    long_count = np.bincount(rows[long].ravel(), minlength=ids.size)
    far = np.flatnonzero((count > 0) & (long_count == count))
    if far.size == 0:
        return None
    nearest = np.full(ids.size, np.inf)
    np.minimum.at(nearest, rows[:, 0], lengths)
    np.minimum.at(nearest, rows[:, 1], lengths)
    shown = far[np.argsort(-nearest[far], kind="stable")][:_LISTED]
    listed = ", ".join(f"`{int(ids[r])}` {nearest[r]:.1f} m" for r in shown)
    more = f" and {far.size - shown.size} more" if far.size > shown.size else ""
    if far.size == 1:
        message = f"vertex `{int(ids[far[0]])}` is far from all its pose-graph neighbours"
    else:
        message = f"{far.size} vertices are far from all their pose-graph neighbours"
    return warning(
        "W313",
        message,
        notes=[
            f"distance to the nearest neighbour: {listed}{more}",
            f"the median pose-graph edge is {median:.3g} m; these are over {FACTOR:g} times "
            "that, and paths through them will be that long",
        ],
        help="check the coordinates of these vertices: a mistyped number is the usual cause",
        file=display,
    )
