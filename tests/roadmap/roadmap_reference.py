"""Straightforward references for the roadmap tests: networkx and brute force, no kd-tree."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import numpy as np

from navlang.roadmap.model import EDGE_KINDS, Roadmap


def reference_roadmap(
    ids: list[int],
    positions: list[tuple[float, ...]],
    edges: list[tuple[int, int]],
    k: int,
    radius: float,
) -> nx.Graph:
    """Algorithm 1 by the DECISIONS rule, node by node: the pose-graph edges, then for each
    node the first k other nodes with distance < radius ordered by (distance, id). Distances
    by the formula sqrt(dx*dx + dy*dy + dz*dz), elementwise (so brute force over all nodes)."""
    graph = nx.Graph()
    points = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    where = {node: i for i, node in enumerate(ids)}
    graph.add_nodes_from(ids)

    def dist(i: int, others: np.ndarray) -> np.ndarray:
        dx, dy, dz = (points[i, c] - points[others, c] for c in range(3))
        return np.sqrt(dx * dx + dy * dy + dz * dz)

    for u, v in edges:
        if u != v:
            d = float(dist(where[u], np.array([where[v]]))[0])
            graph.add_edge(u, v, kind="pose-graph", weight=d)
    everyone = np.arange(len(ids))
    for i, node in enumerate(ids):
        d = dist(i, everyone)
        near = sorted((float(d[j]), ids[j]) for j in np.flatnonzero(d < radius).tolist() if j != i)
        for length, other in near[:k]:
            if not graph.has_edge(node, other):
                graph.add_edge(node, other, kind="added", weight=length)
    return graph


def edge_set(graph: nx.Graph) -> set[tuple[int, int, str, float]]:
    return {(min(u, v), max(u, v), d["kind"], d["weight"]) for u, v, d in graph.edges(data=True)}


def read_g2o(
    path: Path,
) -> tuple[list[int], list[tuple[float, float, float]], list[tuple[int, int]]]:
    """Vertex ids, positions (SE2 → z = 0) and edges of a g2o file, line by line."""
    ids, positions, edges = [], [], []
    for line in path.read_text().splitlines():
        tokens = line.split()
        if not tokens:
            continue
        if tokens[0] == "VERTEX_SE2":
            ids.append(int(tokens[1]))
            positions.append((float(tokens[2]), float(tokens[3]), 0.0))
        elif tokens[0] == "VERTEX_SE3:QUAT":
            ids.append(int(tokens[1]))
            positions.append((float(tokens[2]), float(tokens[3]), float(tokens[4])))
        elif tokens[0].startswith("EDGE_"):
            edges.append((int(tokens[1]), int(tokens[2])))
    return ids, positions, edges


def roadmap_edges(roadmap: Roadmap) -> set[tuple[int, int, str, float]]:
    a, b, kinds = roadmap.edge_arrays()
    upper = roadmap.rows < roadmap.indices
    weights = roadmap.weights[upper]
    ids = roadmap.ids
    return {
        (min(int(ids[i]), int(ids[j])), max(int(ids[i]), int(ids[j])), EDGE_KINDS[int(t)], float(w))
        for i, j, t, w in zip(a.tolist(), b.tolist(), kinds.tolist(), weights.tolist(), strict=True)
    }


def check_csr(roadmap: Roadmap) -> None:
    n = roadmap.node_count
    assert roadmap.indptr[0] == 0 and roadmap.indptr[-1] == roadmap.indices.shape[0]
    for i in range(n):
        row = roadmap.neighbours(i)
        assert np.all(np.diff(row) > 0), "rows sorted, no duplicates"
        assert i not in row.tolist(), "no self-loops"
    mates = roadmap.mates
    assert np.array_equal(roadmap.indices[mates], roadmap.rows)
    assert np.array_equal(roadmap.weights[mates], roadmap.weights)
    assert np.array_equal(roadmap.kinds[mates], roadmap.kinds)
