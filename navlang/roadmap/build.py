"""Algorithm 1 of the paper: the pose graph plus k-nearest-neighbour edges, as CSR arrays.

1. Edges of the pose graph: self-loops dropped, duplicates (either direction) merged.
2. One vectorised cKDTree query: for every node the k nearest other nodes with distance <
   radius (`navlang.roadmap.knn` states the exact rule); each pair becomes an *added* edge
   unless the pose graph already has it.
3. With a map and `collision_check`, added edges whose segment touches a blocked cell are
   dropped; pose-graph edges stay (the robot drove them) and are only counted.
Weights are Euclidean lengths (`knn.distances`), zero for coincident nodes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from navlang.diagnostics import DiagnosticError, error
from navlang.roadmap.blocks import for_blocks
from navlang.roadmap.knn import index_dtype, nearest
from navlang.roadmap.model import ADDED, POSE_GRAPH, Roadmap
from navlang.world.ids import increasing, rows_of
from navlang.world.model import OccupancyMap, World
from navlang.world.settings import RoadmapParams

# Pose-graph entries are summed with this weight when duplicates merge: an added entry
# appears at most twice (from both ends' queries), so any sum >= it marks a pose-graph edge.
_POSE_MARK = 4
# Sliding-midpoint splits build faster and answer this query faster than scipy's default
# median splits on pose graphs (measured on the benchmark worlds and the real datasets); the
# edges do not depend on the tree.
KD_TREE_OPTIONS = {"balanced_tree": False}
# Rough shares of the build time, for the progress callback.
_KNN_SHARE = 0.75
_CSR_DONE = 0.9
# Rows per block when computing weights.
_ROW_BLOCK = 1 << 12


def build_roadmap(
    world: World, *, workers: int = -1, progress: Callable[[float], None] | None = None
) -> Roadmap:
    graph = world.posegraph
    return build_from_arrays(
        graph.ids,
        graph.positions,
        graph.edges,
        world.config.roadmap,
        world.map,
        workers=workers,
        source=str(graph.source),
        progress=progress,
    )


def build_from_arrays(
    ids: npt.ArrayLike,
    positions: npt.ArrayLike,
    edges: npt.ArrayLike,
    params: RoadmapParams,
    occupancy: OccupancyMap | None = None,
    *,
    workers: int = -1,
    source: str | None = None,
    progress: Callable[[float], None] | None = None,
) -> Roadmap:
    """The roadmap of vertex `ids` (n,) at `positions` (n, 3) with pose-graph `edges` (m, 2)
    given as vertex-id pairs. Raises DiagnosticError (E401) for inconsistent arrays.
    `workers` is cKDTree's thread count; `progress`, if given, is called with the fraction
    done (0..1) every few thousand nodes."""
    report = progress or (lambda fraction: None)
    from scipy.spatial import cKDTree

    node_ids, points, pairs = _validated(ids, positions, edges, source)
    n = node_ids.shape[0]
    a, b = _index_pairs(node_ids, pairs, source)
    self_loops = int(np.count_nonzero(a == b))
    a, b = a[a != b], b[a != b]

    near = nearest(
        points,
        node_ids,
        cKDTree(points, **KD_TREE_OPTIONS),
        params.k,
        params.radius,
        workers,
        progress=lambda fraction: report(_KNN_SHARE * fraction),
    )
    indptr, indices, marks = _csr(n, a, b, near)
    del near
    report(_CSR_DONE)
    kinds = np.full(marks.shape[0], ADDED, dtype=np.uint8)
    kinds[marks >= _POSE_MARK] = POSE_GRAPH
    del marks

    stats = {
        "pose_graph_edges": 0,
        "self_loops_dropped": self_loops,
        "duplicate_pose_graph_edges_merged": 0,
        "added_edges": 0,
        "dropped_by_collision_check": 0,
        "pose_graph_edges_through_obstacles": 0,
    }
    if occupancy is not None and params.collision_check and indices.size:
        indptr, indices, kinds = _collision_check(
            occupancy, params, points, indptr, indices, kinds, stats
        )
    pose_entries = int(np.count_nonzero(kinds == POSE_GRAPH))
    stats["pose_graph_edges"] = pose_entries // 2
    stats["duplicate_pose_graph_edges_merged"] = (
        int(a.shape[0]) - pose_entries // 2 - stats.get("pose_graph_edges_dropped", 0)
    )
    stats["added_edges"] = (int(kinds.shape[0]) - pose_entries) // 2
    weights = _weights(points, indptr, indices, workers)
    report(1.0)
    return Roadmap(node_ids, points, indptr, indices, weights, kinds, stats)


def _weights(
    points: npt.NDArray[np.float64],
    indptr: npt.NDArray[np.int64],
    indices: npt.NDArray[np.int64],
    workers: int,
) -> npt.NDArray[np.float64]:
    """Euclidean length of every entry, by the formula of `knn.distances` (same operations in
    the same order, so bit-identical), one block of rows at a time on per-axis coordinate
    arrays so the temporaries stay small and the gathers are 1-D."""
    axes = np.ascontiguousarray(points.T)
    counts = np.diff(indptr)
    weights = np.empty(indices.shape[0], dtype=np.float64)

    def fill(first: int, last: int) -> None:
        lo, hi = int(indptr[first]), int(indptr[last])
        rows = np.repeat(np.arange(first, last), counts[first:last])
        cols = indices[lo:hi]
        x, y, z = (axis.take(rows) - axis.take(cols) for axis in axes)
        x *= x
        y *= y
        z *= z
        x += y
        x += z
        np.sqrt(x, out=weights[lo:hi])

    for_blocks(indptr.shape[0] - 1, _ROW_BLOCK, workers, fill)
    return weights


def _validated(
    ids: npt.ArrayLike, positions: npt.ArrayLike, edges: npt.ArrayLike, source: str | None
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    node_ids = np.ascontiguousarray(ids, dtype=np.int64).reshape(-1)
    points = np.ascontiguousarray(positions, dtype=np.float64)
    pairs = np.ascontiguousarray(edges, dtype=np.int64).reshape(-1, 2)
    problems = []
    if points.shape != (node_ids.shape[0], 3):
        problems.append(f"positions have shape {points.shape}, expected ({node_ids.shape[0]}, 3)")
    elif not np.isfinite(points).all():
        bad = int(node_ids[np.flatnonzero(~np.isfinite(points).all(axis=1))[0]])
        problems.append(f"node `{bad}` has a position that is not finite")
    if not increasing(node_ids):
        unique, counts = np.unique(node_ids, return_counts=True)
        if (counts > 1).any():
            problems.append(f"vertex id `{int(unique[counts > 1][0])}` appears more than once")
    if problems:
        raise DiagnosticError(
            [error("E401", f"cannot build the roadmap: {p}", file=source) for p in problems]
        )
    return node_ids, points, pairs


def _index_pairs(
    node_ids: npt.NDArray[np.int64], pairs: npt.NDArray[np.int64], source: str | None
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Vertex-id pairs → index pairs (min, max)."""
    index, known = rows_of(node_ids, pairs)
    if not known.all():
        bad = int(pairs[~known][0])
        raise DiagnosticError(
            [
                error(
                    "E401",
                    f"cannot build the roadmap: an edge names unknown vertex `{bad}`",
                    file=source,
                )
            ]
        )
    return np.minimum(index[:, 0], index[:, 1]), np.maximum(index[:, 0], index[:, 1])


def _csr(
    n: int,
    a: npt.NDArray[np.int64],
    b: npt.NDArray[np.int64],
    near: npt.NDArray[np.signedinteger[Any]],
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.uint8]]:
    """Symmetric CSR of both edge sets, duplicates merged, each row sorted; `marks` >=
    _POSE_MARK on pose-graph entries. Built from sorted sparse matrices whose additions merge
    rows in linear time: B = K + P (K the k-NN rows, P the pose graph's upper triangle), then
    B + B^T."""
    from scipy.sparse import coo_matrix, csr_matrix

    small = index_dtype(n)
    shape = (n, n)
    present = near >= 0  # rows are sorted with the padding last (`knn.nearest`)
    knn_indptr = np.zeros(n + 1, dtype=small)
    np.cumsum(present.sum(axis=1), out=knn_indptr[1:])
    knn_cols = near[present].astype(small, copy=False)
    del present
    knn = csr_matrix((np.ones(knn_cols.shape[0], np.uint8), knn_cols, knn_indptr), shape=shape)
    knn.has_sorted_indices = True
    pose = coo_matrix(
        (np.ones(a.shape[0], np.uint8), (a.astype(small), b.astype(small))), shape=shape
    ).tocsr()
    pose.data[:] = _POSE_MARK  # duplicates were summed; one mark each
    both: Any = knn + pose
    del knn, pose
    full: Any = both + both.T.tocsr()
    del both
    full.sort_indices()
    return full.indptr.astype(np.int64), full.indices.astype(np.int64), full.data


def _collision_check(
    occupancy: OccupancyMap,
    params: RoadmapParams,
    points: npt.NDArray[np.float64],
    indptr: npt.NDArray[np.int64],
    indices: npt.NDArray[np.int64],
    kinds: npt.NDArray[np.uint8],
    stats: dict[str, int],
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.uint8]]:
    """Drop added edges through blocked cells (both directions); count pose-graph ones, and
    drop them too with `drop_pose_edges_through_obstacles`."""
    from navlang.roadmap.collision import obstacles, segments_blocked

    n = indptr.shape[0] - 1
    rows = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr))
    upper = np.flatnonzero(rows < indices)
    hit = segments_blocked(
        obstacles(occupancy, params), points[rows[upper]], points[indices[upper]]
    )
    pose = kinds[upper] == POSE_GRAPH
    stats["pose_graph_edges_through_obstacles"] = int(np.count_nonzero(hit & pose))
    dropped = upper[hit & ~pose]
    stats["dropped_by_collision_check"] = int(dropped.shape[0])
    if params.drop_pose_edges_through_obstacles:
        dropped = upper[hit]
        stats["pose_graph_edges_dropped"] = int(np.count_nonzero(hit & pose))
    if dropped.size == 0:
        return indptr, indices, kinds
    keys = rows * np.int64(n) + indices
    mirrored = np.searchsorted(keys, indices[dropped] * np.int64(n) + rows[dropped])
    keep = np.ones(indices.shape[0], dtype=bool)
    keep[dropped] = False
    keep[mirrored] = False
    counts = np.bincount(rows[keep], minlength=n)
    new_indptr = np.zeros_like(indptr)
    np.cumsum(counts, out=new_indptr[1:])
    return new_indptr, indices[keep], kinds[keep]
