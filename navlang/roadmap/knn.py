"""The k nearest other nodes within the radius, by the project's exact rule.

Rule (DECISIONS: Roadmap and search): the candidates of node i are the other nodes j (j != i by
index, so a coincident node is a candidate) with distance(i, j) < radius; node i keeps the
first k of them ordered by (distance, vertex id). Distances are `sqrt(dx*dx + dy*dy + dz*dz)`
in float64, evaluated in that order (`distances` below); the reference test uses the same
formula, so the edge sets compare exactly.

cKDTree returns its k nearest in an unspecified order among equal distances and computes
distances its own way, so the query asks for k + 2 points (room for the node itself plus one
more) a hair beyond the radius. A row is settled by the query alone when the node itself comes
first, the k-th and (k+1)-th other points are clearly apart, and no kept point is near the
radius: then the exact distances cannot change which k are kept. Other rows are re-ranked by
the exact distance and (distance, id); when the last returned point is (nearly) as close as the
k-th kept one, an unseen point could tie with it, and those rows are redone with a ball query.
Rows go in chunks, so the temporary arrays stay small whatever n is.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from navlang.roadmap.blocks import for_blocks

# Slack between cKDTree's distances and the exact formula: far above float64 rounding of
# distances (a few ulps), far below any meaningful length.
_REL = 1e-13
_ABS = 1e-12
# Points gathered per ball query when re-ranking rows with ties.
_BALL_CHUNK = 1 << 20
# Query results (rows x (k + 2)) per chunk of rows: about 9000 rows for k = 5.
_QUERY_ENTRIES = 1 << 16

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


def index_dtype(n: int) -> type[np.signedinteger[Any]]:
    """The smallest index type for n nodes (int32 halves the memory of big roadmaps)."""
    return np.int32 if n < 2**31 - 1 else np.int64


def nearest(
    positions: FloatArray,
    ids: IntArray,
    tree: Any,
    k: int,
    radius: float,
    workers: int = -1,
    progress: Callable[[float], None] | None = None,
) -> npt.NDArray[np.signedinteger[Any]]:
    """(n, k) node indices: row i holds the k nearest other nodes of i within the radius by
    the rule, ascending, padded with -1 at the end when there are fewer. `progress` gets
    the fraction of rows done after each chunk.

    `workers` threads (-1: one per CPU, as cKDTree counts them) each take whole chunks, query
    and post-processing alike; the result does not depend on the thread count."""
    n = positions.shape[0]
    # No node has more than n - 1 others: a larger k only allocates padding (W341 says so).
    k = min(max(k, 0), max(n - 1, 0))
    result = np.full((n, k), -1, dtype=index_dtype(n))
    if k == 0 or n < 2 or not radius > 0:
        return result

    def fill(start: int, stop: int) -> None:
        block = _chunk(positions, ids, tree, start, stop, k, radius)
        # Sorted rows (padding last) make the k-NN matrix canonical for the CSR merge.
        block = np.sort(np.where(block < 0, n, block), axis=1)
        result[start:stop] = np.where(block == n, -1, block)

    rows = max(64, _QUERY_ENTRIES // (k + 2)) // 64 * 64
    for_blocks(n, rows, workers, fill, progress)
    return result


def _chunk(
    positions: FloatArray,
    ids: IntArray,
    tree: Any,
    start: int,
    stop: int,
    k: int,
    radius: float,
) -> IntArray:
    n = positions.shape[0]
    want = min(k + 2, n)
    bound = _slack(radius)
    kd_dist, found = tree.query(positions[start:stop], k=want, distance_upper_bound=bound)
    kd_dist = kd_dist.reshape(stop - start, want)
    found = found.reshape(stop - start, want)
    rows = np.arange(start, stop, dtype=np.int64)
    result = np.full((stop - start, k), -1, dtype=np.int64)
    if want == k + 2:
        kth = kd_dist[:, k]
        kept = kd_dist[:, 1 : k + 1]
        settled = (
            (found[:, 0] == rows)
            & (np.isinf(kth) | (kd_dist[:, k + 1] > _slack(kth)))
            & ~((kept > radius * (1.0 - _REL) - _ABS) & np.isfinite(kept)).any(axis=1)
        )
        result[settled] = np.where(kept[settled] < radius, found[settled, 1 : k + 1], -1)
    else:
        settled = np.zeros(stop - start, dtype=bool)
    redo = np.flatnonzero(~settled)
    if redo.size:
        result[redo] = _rerank(
            positions, ids, tree, rows[redo], kd_dist[redo], found[redo], k, radius
        )
    return result


def _rerank(
    positions: FloatArray,
    ids: IntArray,
    tree: Any,
    rows: IntArray,
    kd_dist: FloatArray,
    found: IntArray,
    k: int,
    radius: float,
) -> IntArray:
    """The rule on the points the query returned, then ball queries where they may not be
    enough."""
    n = positions.shape[0]
    want = found.shape[1]
    valid = found < n
    cols = np.where(valid, found, 0).astype(np.int64)
    d = distances(positions[rows][:, None, :], positions[cols])
    candidate = valid & (cols != rows[:, None]) & (d < radius)
    d = np.where(candidate, d, np.inf)
    id_key = np.where(candidate, ids[cols], np.iinfo(np.int64).max)
    order = np.lexsort((id_key, d), axis=-1)[:, :k]
    kept_d = np.take_along_axis(d, order, axis=-1)
    result = np.where(np.isfinite(kept_d), np.take_along_axis(cols, order, axis=-1), -1)
    if result.shape[1] < k:  # fewer nodes than k + 1: the query returned all of them
        return np.pad(result, ((0, 0), (0, k - result.shape[1])), constant_values=-1)
    if want == k + 2:
        # A point the query did not return is at least as far (by cKDTree) as its last one.
        kth = kept_d[:, -1]
        unsure = np.flatnonzero(valid[:, -1] & (kd_dist[:, -1] <= _slack(kth)))
        if unsure.size:
            reach = np.minimum(_slack(kth[unsure]), _slack(radius))
            result[unsure] = _ball(positions, ids, tree, rows[unsure], reach, k, radius)
    return result


def _ball(
    positions: FloatArray,
    ids: IntArray,
    tree: Any,
    rows: IntArray,
    reach: FloatArray,
    k: int,
    radius: float,
) -> IntArray:
    """The rule on every point within `reach` of each row, by ball queries. Rows at the same
    position share one query and one ranking (a robot that stood still leaves a cluster of
    identical keyposes: this keeps it linear in the cluster's size); the queries go in chunks
    of about _BALL_CHUNK points, so the memory stays bounded."""
    here = positions[rows]
    _, first, group = np.unique(here, axis=0, return_index=True, return_inverse=True)
    group = group.reshape(-1)
    reach_of = np.zeros(first.shape[0])
    np.maximum.at(reach_of, group, reach)
    # Each group's first k + 1 candidates by (distance, id), itself included: dropping the
    # member itself leaves its first k.
    best = np.full((first.shape[0], k + 1), -1, dtype=np.int64)
    counts = tree.query_ball_point(here[first], reach_of, return_length=True)
    ends = np.cumsum(counts)
    cuts = np.searchsorted(ends, np.arange(0, int(ends[-1]), _BALL_CHUNK), side="right")
    for start, stop in itertools.pairwise(sorted({0, *cuts.tolist(), first.shape[0]})):
        lists = tree.query_ball_point(here[first[start:stop]], reach_of[start:stop])
        sizes = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
        cols = np.fromiter((j for x in lists for j in x), dtype=np.int64, count=int(sizes.sum()))
        slot = np.repeat(np.arange(start, stop, dtype=np.int64), sizes)
        d = distances(here[first[slot]], positions[cols])
        ok = d < radius
        slot, cols, d = slot[ok], cols[ok], d[ok]
        order = np.lexsort((ids[cols], d, slot))
        slot, cols = slot[order], cols[order]
        rank = np.arange(slot.shape[0]) - np.searchsorted(slot, slot, side="left")
        take = rank <= k
        best[slot[take], rank[take]] = cols[take]
    mine = best[group]
    usable = (mine >= 0) & (mine != rows[:, None])
    order = np.argsort(~usable, axis=1, kind="stable")[:, :k]
    picked = np.take_along_axis(mine, order, axis=1)
    result: IntArray = np.where(np.take_along_axis(usable, order, axis=1), picked, -1)
    return result
