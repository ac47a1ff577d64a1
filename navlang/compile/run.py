"""Algorithm 2 and the warnings only a finished path can give: the one compile every face runs.

`navlang compile`, `navlang test` (through the workspace engine), the language server and the
studio all call this, so a path through a wall (W521) is reported wherever the path is shown.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from navlang.compile.execute import ExecResult, execute
from navlang.compile.walls import wall_warnings
from navlang.lang.motion import MotionGraph
from navlang.roadmap.crossings import pose_graph_crossings
from navlang.roadmap.model import Roadmap
from navlang.world.model import World


def compile_graph(graph: MotionGraph, world: World, roadmap: Roadmap, **options: Any) -> ExecResult:
    """`execute(graph, world, roadmap, **options)`, plus W521 for every step of the path over
    a pose-graph edge through an obstacle."""
    ran = execute(graph, world, roadmap, **options)
    if ran.path is None:
        return ran
    walls = wall_warnings(ran.path, graph, pose_graph_crossings(world))
    return replace(ran, diagnostics=[*ran.diagnostics, *walls])
