"""The seeded benchmark worlds (benchmarks/worlds.py): deterministic, loadable, connected."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import worlds
from worlds import FLOOR_HEIGHT, random_walk_world, spread_nodes, write_world

from navlang.roadmap.build import build_roadmap
from navlang.roadmap.components import components
from navlang.world.load import load_world_file


def test_seeded_and_sized() -> None:
    a, b = random_walk_world(2000, 3), random_walk_world(2000, 3)
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.edges, b.edges)
    assert not np.array_equal(a.positions, random_walk_world(2000, 4).positions)
    assert a.n == 2000 and a.positions.shape == (2000, 3)
    assert (a.positions[:, 2] == 0).all()  # one floor below 100000 keyposes
    closures = a.edges[np.abs(a.edges[:, 0] - a.edges[:, 1]) > 1]
    assert len(closures) > 20
    assert len(set(spread_nodes(a, 8).tolist())) == 8


def test_floors_are_apart(monkeypatch) -> None:
    monkeypatch.setattr(worlds, "KEYPOSES_PER_FLOOR", 100)
    stacked = random_walk_world(300, 0)
    assert sorted(set(stacked.positions[:, 2].tolist())) == [0.0, FLOOR_HEIGHT, 2 * FLOOR_HEIGHT]


def test_written_world_loads_and_is_connected(tmp_path) -> None:
    toml = write_world(tmp_path / "bench", random_walk_world(1500, 2), landmarks=5)
    world = load_world_file(toml)
    assert len(world.landmarks) == 5
    _, sizes = components(build_roadmap(world))
    assert sizes == [1500]
