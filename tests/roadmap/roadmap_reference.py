"""Straightforward references for the roadmap tests: networkx and brute force, no kd-tree."""

from __future__ import annotations

import math

import networkx as nx


def distance(p: tuple[float, ...], q: tuple[float, ...]) -> float:
    dx, dy, dz = p[0] - q[0], p[1] - q[1], p[2] - q[2]
    return math.sqrt(dx * dx + dy * dy + dz * dz)


def reference_roadmap(
    ids: list[int],
    positions: list[tuple[float, ...]],
    edges: list[tuple[int, int]],
    k: int,
    radius: float,
) -> nx.Graph:
    """Algorithm 1 by the DECISIONS rule, node by node: pose-graph edges, then for each node
    the first k other nodes with distance < radius ordered by (distance, id)."""
    graph = nx.Graph()
    where = dict(zip(ids, positions, strict=True))
    graph.add_nodes_from(ids)
    for u, v in edges:
        if u != v:
            graph.add_edge(u, v, kind="pose-graph", weight=distance(where[u], where[v]))
    for i in ids:
        near = sorted(
            (distance(where[i], where[j]), j)
            for j in ids
            if j != i
            if distance(where[i], where[j]) < radius
        )
        for d, j in near[:k]:
            if not graph.has_edge(i, j):
                graph.add_edge(i, j, kind="added", weight=d)
    return graph


def edge_set(graph: nx.Graph) -> set[tuple[int, int, str, float]]:
    return {(min(u, v), max(u, v), d["kind"], d["weight"]) for u, v, d in graph.edges(data=True)}
