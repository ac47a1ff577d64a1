"""Algorithm 1 against the networkx + brute-force reference, and the CSR invariants."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from roadmap_reference import check_csr, edge_set, reference_roadmap, roadmap_edges
from scipy.spatial import cKDTree

from navlang.diagnostics import DiagnosticError
from navlang.roadmap.build import build_from_arrays
from navlang.roadmap.knn import nearest
from navlang.roadmap.model import Roadmap
from navlang.world.settings import RoadmapParams


def compare(ids, positions, edges, k, radius) -> Roadmap:
    roadmap = build_from_arrays(
        np.array(ids, dtype=np.int64),
        np.array(positions, dtype=np.float64).reshape(-1, 3),
        np.array(edges, dtype=np.int64).reshape(-1, 2),
        RoadmapParams(k=k, radius=radius),
    )
    check_csr(roadmap)
    reference = reference_roadmap(ids, [tuple(p) for p in positions], edges, k, radius)
    assert roadmap_edges(roadmap) == edge_set(reference)
    return roadmap


def test_small_example() -> None:
    ids = [10, 11, 12, 13, 14]
    positions = [(0, 0, 0), (1, 0, 0), (1, 0, 0), (2, 0, 0), (5, 0, 0)]
    roadmap = compare(ids, positions, [(10, 11), (11, 10), (12, 12)], k=2, radius=1.5)
    assert roadmap.stats == {
        "pose_graph_edges": 1,
        "self_loops_dropped": 1,
        "duplicate_pose_graph_edges_merged": 1,
        "added_edges": 4,
        "dropped_by_collision_check": 0,
        "pose_graph_edges_through_obstacles": 0,
    }
    # 11 and 12 coincide: a zero-length added edge.
    assert float(roadmap.weights[roadmap.entries(roadmap.index(11))][1]) == 0.0


def test_ties_at_the_kth_distance_go_to_the_smaller_id() -> None:
    # Six nodes at exactly distance 1 from the centre: with k = 3 the centre picks the three
    # smallest ids, whatever order the kd-tree returns them in.
    axes = [(1, 0, 0), (0, 1, 0), (-1, 0, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    ids = np.array([50, 17, 3, 9, 5, 12, 8])
    positions = np.array([(0, 0, 0), *axes], dtype=np.float64)
    near = nearest(positions, ids, cKDTree(positions), 3, 1.01)
    assert sorted(ids[near[0]].tolist()) == [3, 5, 8]
    compare(ids.tolist(), positions.tolist(), [], k=3, radius=1.01)


def test_many_coincident_nodes() -> None:
    ids = list(range(40, 0, -1))
    positions = [(1.0, 2.0, 0.0)] * 30 + [(1.0, 2.5, 0.0)] * 10
    compare(ids, positions, [(40, 39)], k=5, radius=1.5)


def test_radius_is_strict() -> None:
    roadmap = compare([0, 1], [(0, 0, 0), (1.5, 0, 0)], [], k=5, radius=1.5)
    assert roadmap.edge_count == 0


def test_empty_and_single() -> None:
    assert build_from_arrays([], np.zeros((0, 3)), [], RoadmapParams()).edge_count == 0
    assert build_from_arrays([7], [[0, 0, 0]], [], RoadmapParams()).edge_count == 0


@pytest.mark.parametrize(
    ("ids", "positions", "edges", "message"),
    [
        ([1, 1], [[0, 0, 0], [1, 0, 0]], [], "vertex id `1` appears more than once"),
        ([1, 2], [[0, 0, 0], [np.nan, 0, 0]], [], "node `2` has a position that is not finite"),
        ([1, 2], [[0, 0, 0], [1, 0, 0]], [[1, 5]], "an edge names unknown vertex `5`"),
        ([1, 2], [[0, 0], [1, 0]], [], "positions have shape (2, 2), expected (2, 3)"),
    ],
)
def test_bad_arrays(ids, positions, edges, message) -> None:
    with pytest.raises(DiagnosticError) as caught:
        build_from_arrays(ids, positions, edges, RoadmapParams())
    assert caught.value.diagnostics[0].code == "E401"
    assert message in caught.value.diagnostics[0].message


coordinate = st.floats(-3, 3, allow_nan=False).map(lambda x: round(x * 4) / 4)


@settings(max_examples=60, deadline=None)
@given(
    points=st.lists(st.tuples(coordinate, coordinate, st.sampled_from([0.0, 0.25])), max_size=40),
    k=st.integers(0, 6),
    radius=st.sampled_from([0.5, 1.0, 1.5, 2.5]),
    seed=st.integers(0, 2**32 - 1),
)
def test_differential_random_points(points, k, radius, seed) -> None:
    # Points on a quarter grid: many exact ties and coincident nodes, the hard cases.
    rng = np.random.default_rng(seed)
    ids = rng.permutation(1000)[: len(points)].tolist()
    edges = (
        [(ids[i], ids[j]) for i, j in rng.integers(0, len(points), (len(points), 2))]
        if points
        else []
    )
    compare(ids, points, edges, k, radius)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 300))
def test_differential_random_floats(seed, n) -> None:
    rng = np.random.default_rng(seed)
    positions = rng.uniform(0, 6, (n, 3)) * [1, 1, 0.1]
    compare(list(range(n)), positions.tolist(), [(i, i + 1) for i in range(n - 1)], 5, 1.5)


def test_threads_do_not_change_the_result() -> None:
    rng = np.random.default_rng(4)
    n = 20_000  # several chunks of rows
    positions = np.round(rng.uniform(0, 30, (n, 3)) * [1, 1, 0], 2)
    edges = np.stack([np.arange(n - 1), np.arange(1, n)], axis=1)
    one = build_from_arrays(np.arange(n), positions, edges, RoadmapParams(), workers=1)
    four = build_from_arrays(np.arange(n), positions, edges, RoadmapParams(), workers=4)
    for name in ("indptr", "indices", "weights", "kinds"):
        assert np.array_equal(getattr(one, name), getattr(four, name))
    check_csr(one)


def test_a_big_cluster_of_identical_keyposes() -> None:
    # A robot that stood still: many keyposes at one spot, ranked by id.
    n = 10_000
    rng = np.random.default_rng(5)
    ids = rng.permutation(n) + 100
    positions = np.tile([1.0, 2.0, 0.0], (n, 1))
    roadmap = build_from_arrays(ids, positions, [], RoadmapParams(k=3, radius=1.0))
    near = nearest(positions, ids, cKDTree(positions), 3, 1.0)
    smallest = np.argsort(ids)[:4]  # indices of the four smallest ids
    for i in (0, 1, int(smallest[0]), int(smallest[2])):
        expected = [j for j in smallest.tolist() if j != i][:3]
        assert sorted(near[i].tolist()) == sorted(expected)
    assert roadmap.edge_count == 3 * n - 6  # every node joins the 3 (or 4) smallest ids
