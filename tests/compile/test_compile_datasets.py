"""Compiling on a real SLAM pose graph: the paper's garage data (parking-garage.g2o), with an
MCS #3-like program, agrees with the networkx reference."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import nx_reference as ref
import pytest

from navlang.cli import main

PROGRAM = """\
start at entrance
loop 2 <
  go to pillar
  go to sign
  avoid ramp within 5 m
  go to object
>
stop at entrance
"""
LANDMARKS = {"entrance": 0, "pillar": 400, "sign": 800, "object": 1200, "ramp": 1000}


def test_garage_program_matches_the_reference(
    datasets: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys
) -> None:  # type: ignore[no-untyped-def]
    graph_file = datasets / "posegraphs" / "parking-garage.g2o"
    (tmp_path / "world.toml").write_text(
        f'[world]\nposegraph = "{graph_file.as_posix()}"\nlandmarks = "landmarks.yaml"\n'
        "\n[roadmap]\nk = 5\nradius = 1.5\ncollision_check = false\n",
        encoding="utf-8",
    )
    entries = "".join(f"  {k}:\n    node: {v}\n" for k, v in LANDMARKS.items())
    (tmp_path / "landmarks.yaml").write_text("landmarks:\n" + entries, encoding="utf-8")
    (tmp_path / "mcs3.nav").write_text(PROGRAM, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    assert main(["compile", "mcs3.nav"]) == 0
    data = json.loads((tmp_path / "mcs3.path.json").read_text(encoding="utf-8"))
    visited = [s["landmark"] for s in data["segments"]]
    assert visited.count("pillar") == visited.count("sign") == visited.count("object") == 2

    from navlang.lang.pipeline import front_end
    from navlang.roadmap.build import build_roadmap
    from navlang.source import SourceFile
    from navlang.world.config import load_config
    from navlang.world.load import load_world

    world = load_world(load_config(tmp_path / "world.toml"))
    roadmap = build_roadmap(world)
    ids = roadmap.ids.tolist()
    rows = np.repeat(np.arange(roadmap.node_count), np.diff(roadmap.indptr)).tolist()
    edges = [(ids[a], ids[b]) for a, b in zip(rows, roadmap.indices.tolist(), strict=True) if a < b]
    g = ref.roadmap_graph(ids, roadmap.positions.tolist(), edges)
    graph = front_end(SourceFile("mcs3.nav", PROGRAM)).graph
    assert graph is not None
    want = ref.run(graph, g, {k: v.node for k, v in world.landmarks.items()}, up=world.up)
    assert want.error is None
    length = sum(s["length"] for s in data["segments"])
    assert math.isclose(length, want.length, rel_tol=1e-6)
    nodes = [w["node"] for w in data["waypoints"]]
    edge_set = {frozenset(e) for e in edges}
    assert all(frozenset(p) in edge_set for p in itertools.pairwise(nodes))
