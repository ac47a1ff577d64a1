"""Point-to-point shortest paths on the roadmap, with edges blocked for one search only.

The search is scipy's `csgraph.dijkstra` from the source with a distance `limit`: no path is
shorter than the straight line, so the first limit is a little above the Euclidean distance
source–target and it grows until the target is reached or nothing more can be reached
(DECISIONS: Roadmap and search); the work is then about that of one search to the target's
distance, not of one over the whole roadmap. Blocked entries are set to inf in the roadmap's
private search matrix and restored in a `finally`, so a failed search never leaves the roadmap
edited.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from navlang.roadmap.model import Roadmap

# The first limit: the straight-line distance scaled up, plus a floor so that coincident
# source and target (distance 0) still explore their zero-length neighbourhood.
_FIRST_LIMIT_SCALE = 1.5
_FIRST_LIMIT_FLOOR = 1.0
# Each retry multiplies the limit by this; once a search has reached this share of the
# nodes, the next one is unlimited.
_GROWTH = 4.0
_FULL_SEARCH_SHARE = 0.25


@dataclass(frozen=True)
class Route:
    """Node indices from source to target (both included) and the summed edge weights."""

    nodes: list[int]
    length: float


def distance(roadmap: Roadmap, a: int, b: int) -> float:
    """3-D Euclidean distance of two nodes, computed like every roadmap weight."""
    d = roadmap.positions[a] - roadmap.positions[b]
    return float(np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]))


def shortest_path(
    roadmap: Roadmap,
    source: int,
    target: int,
    blocked: npt.NDArray[np.int64] | None = None,
) -> Route | None:
    """The shortest route source → target avoiding the `blocked` CSR entries, or None when
    the target cannot be reached. Ties between equally short routes are broken the same way on
    every run (scipy's Dijkstra is deterministic on the same arrays)."""
    n = roadmap.node_count
    for node in (source, target):
        if not 0 <= node < n:
            raise IndexError(f"node index {node} out of range for {n} nodes")
    if source == target:
        return Route([source], 0.0)
    with blocked_edges(roadmap, blocked) as graph:
        return _search(roadmap, graph, source, target)


@contextmanager
def blocked_edges(roadmap: Roadmap, blocked: npt.NDArray[np.int64] | None) -> Iterator[object]:
    """The roadmap's search matrix with the `blocked` CSR entries set to inf, restored on the
    way out (also after an exception)."""
    graph = roadmap.csgraph
    if blocked is None or blocked.size == 0:
        yield graph
        return
    data = graph.data
    blocked = np.asarray(blocked, dtype=np.int64)
    saved = data[blocked].copy()
    try:
        data[blocked] = np.inf
        yield graph
    finally:
        data[blocked] = saved


def _search(roadmap: Roadmap, graph: object, source: int, target: int) -> Route | None:
    from scipy.sparse.csgraph import dijkstra

    longest = roadmap.longest_edge
    limit = distance(roadmap, source, target) * _FIRST_LIMIT_SCALE + _FIRST_LIMIT_FLOOR
    previous = -1
    while True:
        dist, pred = dijkstra(
            graph, directed=True, indices=source, return_predecessors=True, limit=limit
        )
        if np.isfinite(dist[target]):
            return route_along(roadmap, pred, source, target)
        if not np.isfinite(limit):
            return None
        reached = int(np.count_nonzero(np.isfinite(dist)))
        # A node beyond the limit that can be reached has a path whose first node past the
        # limit is within one edge of it: when growing the limit by more than the longest
        # edge reached nothing new, nothing more can be reached.
        if reached == previous and limit - limit / _GROWTH >= longest:
            return None
        if reached > roadmap.node_count * _FULL_SEARCH_SHARE:
            limit = np.inf  # most of the graph explored already: one last unlimited search
        else:
            previous = reached
            limit *= _GROWTH


def route_along(roadmap: Roadmap, pred: npt.NDArray[np.int32], source: int, target: int) -> Route:
    """The route to `target` in the shortest-path tree `pred` of a search from `source`
    (target reachable)."""
    nodes = [target]
    while nodes[-1] != source:
        nodes.append(int(pred[nodes[-1]]))
    nodes.reverse()
    # Summed in route order from the exact roadmap weights, independent of the search.
    steps = edge_weights(roadmap, np.asarray(nodes[:-1]), np.asarray(nodes[1:]))
    length = 0.0
    for w in steps.tolist():
        length += w
    return Route(nodes, length)


def edge_weights(
    roadmap: Roadmap, a: npt.NDArray[np.int64], b: npt.NDArray[np.int64]
) -> npt.NDArray[np.float64]:
    """Weights of the edges a[i]–b[i] (each must exist)."""
    return roadmap.weights[_entry_positions(roadmap, a, b)]


def _entry_positions(
    roadmap: Roadmap, a: npt.NDArray[np.int64], b: npt.NDArray[np.int64]
) -> npt.NDArray[np.int64]:
    """CSR positions of the entries a[i] → b[i]; ValueError when one is not an edge."""
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    n = roadmap.node_count
    if a.size and (min(a.min(), b.min()) < 0 or max(a.max(), b.max()) >= n):
        raise IndexError(f"node index out of range for {n} nodes")
    keys = roadmap.entry_keys
    want = roadmap.entry_key(a, b)
    pos = np.searchsorted(keys, want)
    found = pos < keys.shape[0]
    found[found] = keys[pos[found]] == want[found]
    if not found.all():
        bad = int(np.flatnonzero(~found)[0])
        raise ValueError(
            f"nodes {int(roadmap.ids[a[bad]])} and {int(roadmap.ids[b[bad]])} are not adjacent"
        )
    return pos.astype(np.int64)


def incident_entries(roadmap: Roadmap, nodes: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
    """Every CSR entry, both directions, of every edge touching one of `nodes` (indices);
    sorted and unique."""
    nodes = np.unique(np.asarray(nodes, dtype=np.int64))
    if nodes.size == 0:
        return np.zeros(0, dtype=np.int64)
    starts = roadmap.indptr[nodes]
    counts = roadmap.indptr[nodes + 1] - starts
    total = int(counts.sum())
    out = np.repeat(starts - np.cumsum(counts) + counts, counts) + np.arange(total)
    return np.unique(np.concatenate([out, roadmap.mates[out]])).astype(np.int64)


def edge_entries(
    roadmap: Roadmap, node: int, neighbours: npt.NDArray[np.int64]
) -> npt.NDArray[np.int64]:
    """CSR entries, both directions, of the edges node–neighbour for each neighbour (which
    must be adjacent to `node`: ValueError otherwise); sorted and unique."""
    neighbours = np.asarray(neighbours, dtype=np.int64)
    if neighbours.size == 0:
        return np.zeros(0, dtype=np.int64)
    forward = _entry_positions(roadmap, np.full(neighbours.shape, node), neighbours)
    return np.unique(np.concatenate([forward, roadmap.mates[forward]])).astype(np.int64)


def within(roadmap: Roadmap, node: int, radius: float) -> npt.NDArray[np.int64]:
    """Indices of the nodes at 3-D distance <= radius from `node` (itself included), sorted."""
    d = roadmap.positions - roadmap.positions[node]
    d2 = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2]
    return np.flatnonzero(np.sqrt(d2) <= radius).astype(np.int64)


def distances_from(
    roadmap: Roadmap,
    sources: list[int],
    blocked: npt.NDArray[np.int64] | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int32]]:
    """Shortest route lengths from each source to every node (one row per source, inf where
    unreachable) and the shortest-path trees (`route_along` reads a route from a row),
    avoiding the `blocked` CSR entries. One scipy call for all sources, so the pairwise lengths
    and legs of a `visit` cost one single-source search per landmark."""
    from scipy.sparse.csgraph import dijkstra

    if not sources:
        n = roadmap.node_count
        return np.zeros((0, n)), np.zeros((0, n), dtype=np.int32)
    with blocked_edges(roadmap, blocked) as graph:
        dist, pred = dijkstra(graph, directed=True, indices=sources, return_predecessors=True)
    return np.atleast_2d(dist), np.atleast_2d(pred)
