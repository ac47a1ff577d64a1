"""The k nearest other nodes within the radius, by the project's exact rule.

Rule (DECISIONS: Roadmap and search): the candidates of node i are the other nodes j (j != i by
index, so a coincident node is a candidate) with distance(i, j) < radius; node i keeps the
first k of them ordered by (distance, vertex id). Distances are `sqrt(dx*dx + dy*dy + dz*dz)`
in float64, evaluated in that order (`distances` below); the reference test uses the same
formula, so the edge sets compare exactly.

cKDTree returns its k nearest in an unspecified order among equal distances and computes
distances its own way, so the query asks for k + 2 points (room for the node itself plus one
more) a hair beyond the radius and re-ranks them with the exact distance. Only when the last
returned point is (nearly) as close as the k-th kept one could an unseen point tie with it;
those rows are redone exactly with a ball query.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import numpy.typing as npt

# Slack between cKDTree's distances and the exact formula: far above float64 rounding of
# distances (a few ulps), far below any meaningful length.
_REL = 1e-9
_ABS = 1e-12
# Points gathered per ball query when re-ranking rows with ties.
_BALL_CHUNK = 1 << 20

IntArray = npt.NDArray[np.int64]
FloatArray = npt.NDArray[np.float64]


def distances(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise Euclidean distances of (..., 3) arrays, the one formula used everywhere."""
    dx = a[..., 0] - b[..., 0]
    dy = a[..., 1] - b[..., 1]
    dz = a[..., 2] - b[..., 2]
    result: FloatArray = np.sqrt(dx * dx + dy * dy + dz * dz)
    return result


def _slack(d: FloatArray | float) -> Any:
    return d * (1.0 + _REL) + _ABS


def nearest_pairs(
    positions: FloatArray,
    ids: IntArray,
    tree: Any,
    k: int,
    radius: float,
    workers: int = -1,
) -> tuple[IntArray, IntArray]:
    """Directed pairs (i, j): j is one of the k nearest other nodes of i within the radius.
    Sorted by i, then by (distance, id of j)."""
    n = positions.shape[0]
    empty = np.zeros(0, dtype=np.int64)
    if k <= 0 or n < 2 or not radius > 0:
        return empty, empty
    want = min(k + 2, n)
    bound = _slack(radius)
    kd_dist, found = tree.query(positions, k=want, distance_upper_bound=bound, workers=workers)
    kd_dist = kd_dist.reshape(n, want)
    found = found.reshape(n, want)
    valid = found < n
    cols = np.where(valid, found, 0).astype(np.int64)
    del found
    rows = np.arange(n, dtype=np.int64)[:, None]
    d = distances(positions[:, None, :], positions[cols])
    candidate = valid & (cols != rows) & (d < radius)
    d = np.where(candidate, d, np.inf)
    id_key = np.where(candidate, ids[cols], np.iinfo(np.int64).max)
    order = np.lexsort((id_key, d), axis=-1)[:, :k]
    del id_key
    kept_d = np.take_along_axis(d, order, axis=-1)
    kept_j = np.take_along_axis(cols, order, axis=-1)
    del d, cols, order
    keep = np.isfinite(kept_d)

    # A point the query did not return is at least as far (by cKDTree) as its last one.
    kth = kept_d[:, -1] if kept_d.shape[1] == k else np.full(n, np.inf)
    unsure = valid[:, -1] & (kd_dist[:, -1] <= _slack(kth)) if want == k + 2 else None
    del kd_dist, valid
    if unsure is None or not unsure.any():
        pair_rows = np.broadcast_to(rows, keep.shape)[keep]
        return pair_rows, kept_j[keep]

    redo = np.flatnonzero(unsure)
    sure = ~unsure
    keep &= sure[:, None]
    pair_rows = np.broadcast_to(rows, keep.shape)[keep]
    pair_cols = kept_j[keep]
    redo_rows, redo_cols = _exact_rows(
        positions, ids, tree, redo, np.minimum(_slack(kth[redo]), bound), k, radius, workers
    )
    all_rows = np.concatenate([pair_rows, redo_rows])
    all_cols = np.concatenate([pair_cols, redo_cols])
    # Restore row order; within a row the order of the concatenation is already right.
    order = np.argsort(all_rows, kind="stable")
    return all_rows[order], all_cols[order]


def _exact_rows(
    positions: FloatArray,
    ids: IntArray,
    tree: Any,
    rows: IntArray,
    reach: FloatArray,
    k: int,
    radius: float,
    workers: int,
) -> tuple[IntArray, IntArray]:
    """The rule applied to every point within `reach` of each row (ball queries, in chunks
    of about _BALL_CHUNK points so a big cluster of coincident nodes stays in memory)."""
    counts = tree.query_ball_point(positions[rows], reach, workers=workers, return_length=True)
    ends = np.cumsum(counts)
    cuts = np.searchsorted(ends, np.arange(0, int(ends[-1]), _BALL_CHUNK), side="right")
    bounds = sorted({0, *cuts.tolist(), rows.shape[0]})
    out_rows, out_cols = [], []
    for start, stop in itertools.pairwise(bounds):
        r, c = _exact_chunk(positions, ids, tree, rows[start:stop], reach[start:stop], k, radius)
        out_rows.append(r)
        out_cols.append(c)
    return np.concatenate(out_rows), np.concatenate(out_cols)


def _exact_chunk(
    positions: FloatArray,
    ids: IntArray,
    tree: Any,
    rows: IntArray,
    reach: FloatArray,
    k: int,
    radius: float,
) -> tuple[IntArray, IntArray]:
    lists = tree.query_ball_point(positions[rows], reach)
    counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
    cols = np.fromiter((j for x in lists for j in x), dtype=np.int64, count=int(counts.sum()))
    owner = np.repeat(rows, counts)
    d = distances(positions[owner], positions[cols])
    ok = (cols != owner) & (d < radius)
    owner, cols, d = owner[ok], cols[ok], d[ok]
    order = np.lexsort((ids[cols], d, owner))
    owner, cols = owner[order], cols[order]
    first = np.searchsorted(owner, owner, side="left")
    rank = np.arange(owner.shape[0]) - first
    take = rank < k
    return owner[take], cols[take]
