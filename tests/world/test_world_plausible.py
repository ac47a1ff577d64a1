"""W313: a vertex far from all its pose-graph neighbours (a mistyped coordinate)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from navlang.cli import main
from navlang.world.model import PoseGraph
from navlang.world.plausible import far_vertices
from navlang.world.posegraph import read_posegraph
from tests.world.test_world_datasets import EXPECTED_GRAPHS


def _chain(count: int, moved: dict[int, tuple[float, float, float]]) -> PoseGraph:
    ids = np.arange(100, 100 + count, dtype=np.int64)
    positions = np.array([[float(i), 0.0, 0.0] for i in range(count)])
    for row, where in moved.items():
        positions[row] = where
    edges = np.stack([ids[:-1], ids[1:]], axis=1)
    return PoseGraph(Path("g.g2o"), ids, positions, edges)


def test_a_mistyped_vertex_is_named_with_its_distance() -> None:
    found = far_vertices(_chain(30, {20: (14100000.0, 0.0, 0.0)}), "g.g2o")
    assert found is not None and found.code == "W313" and found.file == "g.g2o"
    assert found.message == "vertex `120` is far from all its pose-graph neighbours"
    assert found.notes[0] == "distance to the nearest neighbour: `120` 14099979.0 m"
    assert found.notes[1].startswith("the median pose-graph edge is 1 m; these are over 1000")


def test_several_far_vertices_are_listed_farthest_first() -> None:
    moved = {row: (0.0, 5000.0 * (row + 1), 0.0) for row in (3, 9, 15, 21, 25, 28)}
    found = far_vertices(_chain(40, moved), "g.g2o")
    assert found is not None
    assert found.message == "6 vertices are far from all their pose-graph neighbours"
    assert found.notes[0].startswith("distance to the nearest neighbour: `128` ")
    assert found.notes[0].endswith(" and 1 more")


def test_ordinary_graphs_and_long_loop_closures_are_not_reported() -> None:
    assert far_vertices(_chain(30, {}), "g.g2o") is None
    assert far_vertices(_chain(2, {1: (1e9, 0.0, 0.0)}), "g.g2o") is None  # too small to judge
    graph = _chain(30, {})
    # A loop closure 2000x the median between vertices that also have ordinary edges.
    positions = np.vstack([graph.positions, [[2000.0, 0.0, 0.0], [2001.0, 0.0, 0.0]]])
    ids = np.append(graph.ids, [500, 501])
    edges = np.vstack([graph.edges, [[100, 500], [500, 501]]])
    assert far_vertices(PoseGraph(Path("g.g2o"), ids, positions, edges), "g.g2o") is None
    still = PoseGraph(Path("g.g2o"), graph.ids, np.zeros((30, 3)), graph.edges)
    assert far_vertices(still, "g.g2o") is None


@pytest.mark.parametrize("name", sorted(EXPECTED_GRAPHS))
def test_no_public_dataset_is_reported(datasets: Path, name: str) -> None:
    graph = read_posegraph(datasets / "posegraphs" / name)
    assert far_vertices(graph, name) is None


def test_compile_shows_the_warning_and_still_writes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    root = Path(__file__).resolve().parents[2]
    world = tmp_path / "office"
    shutil.copytree(root / "programs" / "office", world)
    g2o = world / "posegraph.g2o"
    g2o.write_text(g2o.read_text().replace("VERTEX_SE2 20 14.967651", "VERTEX_SE2 20 1410000014.9"))
    assert main(["compile", str(world / "mcs1.nav"), "-o", str(tmp_path / "p.json")]) == 0
    assert (tmp_path / "p.json").exists()
    assert "warning[W313]: vertex `20` is far from all its pose-graph neighbours" in (
        capsys.readouterr().err
    )
