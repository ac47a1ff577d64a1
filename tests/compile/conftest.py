"""Compile tests import the networkx reference from benchmarks/ (one copy, also the benchmark
baseline) and the hand-built fixtures beside this file."""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
for folder in (HERE, HERE.parent.parent / "benchmarks"):
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))


def _stand_in_world_load() -> None:
    """TEMPORARY: WORLD's `navlang.world.load` has not landed yet; stand in for it (pose graph
    + landmark `node`s, identity frame) so the CLI tests run. Remove once it exists."""
    import importlib.util
    import types

    if importlib.util.find_spec("navlang.world.load") is not None:
        return
    from navlang.world.landmarks import read_landmark_file
    from navlang.world.model import Landmark, World
    from navlang.world.posegraph import read_posegraph

    def load_world(config):  # type: ignore[no-untyped-def]
        posegraph = read_posegraph(config.posegraph, config.posegraph_format)
        marks = {}
        if config.landmarks is not None:
            for name, e in read_landmark_file(config.landmarks).entries.items():
                marks[name] = Landmark(name, e.node, e.line)
        return World(config, posegraph, marks)

    module = types.ModuleType("navlang.world.load")
    module.load_world = load_world  # type: ignore[attr-defined]
    sys.modules["navlang.world.load"] = module


_stand_in_world_load()
