"""Differential test on the real pose graphs of ../shared/datasets (skipped when absent)."""

from __future__ import annotations

import numpy as np
import pytest
from roadmap_reference import check_csr, edge_set, read_g2o, reference_roadmap, roadmap_edges

from navlang.roadmap.build import build_from_arrays
from navlang.world.settings import RoadmapParams

# Every graph with vertex lines and up to a few thousand of them (the reference is quadratic);
# CSAIL has no vertex lines (positions come from the world loader's chaining).
GRAPHS = [
    "intel",
    "MITb",
    "FR079",
    "FRH",
    "M3500",
    "cubicle",
    "parking-garage",
    "sphere2500",
    "tinyGrid3D",
]


@pytest.mark.parametrize("name", GRAPHS)
def test_edge_set_equals_reference(datasets, name) -> None:
    ids, positions, edges = read_g2o(datasets / "posegraphs" / f"{name}.g2o")
    params = RoadmapParams(k=5, radius=1.5)
    roadmap = build_from_arrays(np.array(ids), np.array(positions), np.array(edges), params)
    check_csr(roadmap)
    assert roadmap_edges(roadmap) == edge_set(reference_roadmap(ids, positions, edges, 5, 1.5))


@pytest.mark.parametrize("name", ["CSAIL", "intel"])
def test_through_the_world_reader(datasets, name) -> None:
    # CSAIL has no vertex lines: the world reader chains positions from the edges.
    from navlang.world.posegraph import read_posegraph

    graph = read_posegraph(datasets / "posegraphs" / f"{name}.g2o")
    ids, positions = graph.ids.tolist(), graph.positions.tolist()
    edges = [tuple(e) for e in graph.edges.tolist()]
    roadmap = build_from_arrays(graph.ids, graph.positions, graph.edges, RoadmapParams())
    check_csr(roadmap)
    assert roadmap_edges(roadmap) == edge_set(reference_roadmap(ids, positions, edges, 5, 1.5))
