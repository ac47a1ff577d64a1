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

from typing import Any

import numpy as np
import numpy.typing as npt

from navlang.diagnostics import DiagnosticError, error
from navlang.roadmap.knn import distances, nearest_pairs
from navlang.roadmap.model import ADDED, POSE_GRAPH, Roadmap
from navlang.world.model import OccupancyMap, RoadmapParams, World

# Pose-graph entries are summed with this weight when duplicates merge: an added entry
# appears at most twice (from both ends' queries), so any sum >= it marks a pose-graph edge.
_POSE_MARK = 4


def build_roadmap(world: World, *, workers: int = -1) -> Roadmap:
    graph = world.posegraph
    return build_from_arrays(
        graph.ids,
        graph.positions,
        graph.edges,
        world.config.roadmap,
        world.map,
        workers=workers,
        source=str(graph.source),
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
) -> Roadmap:
    """The roadmap of vertex `ids` (n,) at `positions` (n, 3) with pose-graph `edges` (m, 2)
    given as vertex-id pairs. Raises DiagnosticError (E401) for inconsistent arrays."""
    from scipy.spatial import cKDTree

    node_ids, points, pairs = _validated(ids, positions, edges, source)
    n = node_ids.shape[0]
    a, b = _index_pairs(node_ids, pairs, source)
    self_loops = int(np.count_nonzero(a == b))
    a, b = a[a != b], b[a != b]

    tree = cKDTree(points) if n else None
    near_i, near_j = (
        nearest_pairs(points, node_ids, tree, params.k, params.radius, workers)
        if tree is not None
        else (np.zeros(0, np.int64), np.zeros(0, np.int64))
    )
    indptr, indices, marks = _csr(n, a, b, near_i, near_j)
    del near_i, near_j
    kinds = np.where(marks >= _POSE_MARK, POSE_GRAPH, ADDED).astype(np.uint8)
    del marks
    rows = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr))

    stats = {
        "pose_graph_edges": 0,
        "self_loops_dropped": self_loops,
        "duplicate_pose_graph_edges_merged": 0,
        "added_edges": 0,
        "dropped_by_collision_check": 0,
        "pose_graph_edges_through_obstacles": 0,
    }
    if occupancy is not None and params.collision_check and indices.size:
        indptr, indices, kinds, rows = _collision_check(
            occupancy, params, points, indptr, indices, kinds, rows, stats
        )
    weights = distances(points[rows], points[indices])
    pose_entries = int(np.count_nonzero(kinds == POSE_GRAPH))
    stats["pose_graph_edges"] = pose_entries // 2
    stats["duplicate_pose_graph_edges_merged"] = int(a.shape[0]) - pose_entries // 2
    stats["added_edges"] = (int(kinds.shape[0]) - pose_entries) // 2
    roadmap = Roadmap(node_ids, points, indptr, indices, weights, kinds, stats)
    roadmap.__dict__["rows"] = rows  # the cached property, already computed
    return roadmap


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
    order = np.argsort(node_ids, kind="stable")
    sorted_ids = node_ids[order]
    where = np.searchsorted(sorted_ids, pairs)
    inside = where < sorted_ids.shape[0]
    known = np.zeros(pairs.shape, dtype=bool)
    known[inside] = sorted_ids[where[inside]] == pairs[inside]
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
    index = order[where]
    return np.minimum(index[:, 0], index[:, 1]), np.maximum(index[:, 0], index[:, 1])


def _csr(
    n: int,
    a: npt.NDArray[np.int64],
    b: npt.NDArray[np.int64],
    near_i: npt.NDArray[np.int64],
    near_j: npt.NDArray[np.int64],
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.int32]]:
    """Symmetric CSR of both edge sets, duplicates merged, rows sorted. `marks` >= _POSE_MARK
    on pose-graph entries."""
    from scipy.sparse import coo_matrix

    small = np.int32 if n < 2**31 - 1 else np.int64
    rows = np.concatenate([a, b, near_i, near_j]).astype(small)
    cols = np.concatenate([b, a, near_j, near_i]).astype(small)
    marks = np.concatenate(
        [
            np.full(2 * a.shape[0], _POSE_MARK, dtype=np.int32),
            np.ones(2 * near_i.shape[0], dtype=np.int32),
        ]
    )
    matrix: Any = coo_matrix((marks, (rows, cols)), shape=(n, n)).tocsr()
    del rows, cols, marks
    matrix.sum_duplicates()  # also sorts each row's columns
    return (
        matrix.indptr.astype(np.int64),
        matrix.indices.astype(np.int64),
        matrix.data,
    )


def _collision_check(
    occupancy: OccupancyMap,
    params: RoadmapParams,
    points: npt.NDArray[np.float64],
    indptr: npt.NDArray[np.int64],
    indices: npt.NDArray[np.int64],
    kinds: npt.NDArray[np.uint8],
    rows: npt.NDArray[np.int64],
    stats: dict[str, int],
) -> tuple[
    npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.uint8], npt.NDArray[np.int64]
]:
    """Drop added edges through blocked cells (both directions); count pose-graph ones."""
    from navlang.roadmap.collision import obstacles, segments_blocked

    upper = np.flatnonzero(rows < indices)
    hit = segments_blocked(
        obstacles(occupancy, params), points[rows[upper]], points[indices[upper]]
    )
    pose = kinds[upper] == POSE_GRAPH
    stats["pose_graph_edges_through_obstacles"] = int(np.count_nonzero(hit & pose))
    dropped = upper[hit & ~pose]
    stats["dropped_by_collision_check"] = int(dropped.shape[0])
    if dropped.size == 0:
        return indptr, indices, kinds, rows
    n = np.int64(max(indptr.shape[0] - 1, 1))
    keys = rows * n + indices
    mirrored = np.searchsorted(keys, indices[dropped] * n + rows[dropped])
    keep = np.ones(indices.shape[0], dtype=bool)
    keep[dropped] = False
    keep[mirrored] = False
    rows = rows[keep]
    counts = np.bincount(rows, minlength=indptr.shape[0] - 1)
    new_indptr = np.zeros_like(indptr)
    np.cumsum(counts, out=new_indptr[1:])
    return new_indptr, indices[keep], kinds[keep], rows
