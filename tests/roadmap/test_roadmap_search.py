"""Point-to-point search against networkx on random graphs with random blocked edges."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlang.roadmap.build import build_from_arrays
from navlang.roadmap.model import Roadmap
from navlang.roadmap.search import (
    edge_entries,
    incident_entries,
    shortest_path,
    within,
)
from navlang.world.settings import RoadmapParams


def random_roadmap(seed: int, n: int, spread: float = 4.0) -> Roadmap:
    rng = np.random.default_rng(seed)
    positions = np.round(rng.uniform(0, spread, (n, 3)) * [1, 1, 0], 1)  # coincident nodes too
    ids = np.arange(n) * 3 + 1
    chain = [(ids[i], ids[i + 1]) for i in range(0, n - 1, 2)]
    return build_from_arrays(
        ids, positions, np.array(chain).reshape(-1, 2), RoadmapParams(k=3, radius=1.2)
    )


def as_networkx(roadmap: Roadmap, blocked: np.ndarray) -> nx.DiGraph:
    graph = nx.DiGraph()
    graph.add_nodes_from(range(roadmap.node_count))
    skip = set(blocked.tolist())
    for e, (u, v) in enumerate(zip(roadmap.rows.tolist(), roadmap.indices.tolist(), strict=True)):
        if e not in skip:
            graph.add_edge(u, v, weight=float(roadmap.weights[e]))
    return graph


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 60), block=st.floats(0, 0.5))
def test_matches_networkx(seed, n, block) -> None:
    roadmap = random_roadmap(seed, n)
    rng = np.random.default_rng(seed + 1)
    blocked = np.flatnonzero(rng.random(roadmap.indices.shape[0]) < block).astype(np.int64)
    reference = as_networkx(roadmap, blocked)
    before = roadmap.csgraph.data.copy()
    skip = set(blocked.tolist())
    for source, target in rng.integers(0, n, (5, 2)).tolist():
        route = shortest_path(roadmap, source, target, blocked)
        assert np.array_equal(roadmap.csgraph.data, before), "blocked entries restored"
        if not nx.has_path(reference, source, target):
            assert route is None
            continue
        assert route is not None
        expected = nx.shortest_path_length(reference, source, target, weight="weight")
        assert route.nodes[0] == source and route.nodes[-1] == target
        total = 0.0
        for u, v in zip(route.nodes, route.nodes[1:], strict=False):
            e = roadmap.indptr[u] + int(np.searchsorted(roadmap.neighbours(u), v))
            assert roadmap.indices[e] == v and e not in skip
            total += float(roadmap.weights[e])
        assert route.length == total
        assert route.length == pytest.approx(expected, rel=1e-12, abs=1e-12)


def test_deterministic() -> None:
    roadmap = random_roadmap(3, 200)
    routes = {tuple(r.nodes) for r in (shortest_path(roadmap, 0, 150) for _ in range(3)) if r}
    assert len(routes) == 1


def test_zero_length_edges() -> None:
    positions = [(0, 0, 0), (0, 0, 0), (0, 0, 0), (1, 0, 0)]
    roadmap = build_from_arrays(
        [0, 1, 2, 3], positions, [(0, 1), (1, 2), (2, 3)], RoadmapParams(k=0)
    )
    route = shortest_path(roadmap, 0, 3)
    assert route is not None and route.nodes == [0, 1, 2, 3] and route.length == 1.0
    assert shortest_path(roadmap, 0, 2) == shortest_path(roadmap, 0, 2)
    assert shortest_path(roadmap, 0, 2).length == 0.0  # type: ignore[union-attr]


def test_far_target_widens_the_limit() -> None:
    # A long detour: the straight line is 1, the only route is 2 + 100 + 2 + ... long.
    positions = [(0, 0, 0), (0, 50, 0), (1, 50, 0), (1, 0, 0)]
    roadmap = build_from_arrays(
        [0, 1, 2, 3], positions, [(0, 1), (1, 2), (2, 3)], RoadmapParams(k=0)
    )
    route = shortest_path(roadmap, 0, 3)
    assert route is not None and route.nodes == [0, 1, 2, 3] and route.length == 101.0


def test_blocked_restored_after_an_error() -> None:
    roadmap = random_roadmap(5, 20)
    before = roadmap.csgraph.data.copy()
    with pytest.raises(IndexError):
        shortest_path(roadmap, 0, 10**6, np.array([0, 1], dtype=np.int64))
    with pytest.raises(IndexError):
        shortest_path(roadmap, 0, 5, np.array([0, 10**9], dtype=np.int64))
    assert np.array_equal(roadmap.csgraph.data, before)


def test_entry_helpers() -> None:
    roadmap = random_roadmap(7, 30)
    node = int(np.argmax(np.diff(roadmap.indptr)))
    incident = incident_entries(roadmap, np.array([node]))
    expected = sorted(
        e
        for e in range(roadmap.indices.shape[0])
        if roadmap.rows[e] == node or roadmap.indices[e] == node
    )
    assert incident.tolist() == expected
    nbrs = roadmap.neighbours(node)[:2]
    entries = edge_entries(roadmap, node, nbrs)
    pairs = {(int(roadmap.rows[e]), int(roadmap.indices[e])) for e in entries}
    assert pairs == {(node, int(v)) for v in nbrs} | {(int(v), node) for v in nbrs}
    with pytest.raises(ValueError, match="not adjacent"):
        edge_entries(roadmap, node, np.array([node]))
    assert incident_entries(roadmap, np.zeros(0, dtype=np.int64)).size == 0


def test_within() -> None:
    roadmap = build_from_arrays([0, 1, 2], [(0, 0, 0), (1, 0, 0), (0, 0, 1.5)], [], RoadmapParams())
    assert within(roadmap, 0, 1.0).tolist() == [0, 1]
    assert within(roadmap, 0, 1.5).tolist() == [0, 1, 2]
    assert within(roadmap, 2, 0.0).tolist() == [2]
