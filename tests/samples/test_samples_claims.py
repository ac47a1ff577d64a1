"""The paper's claims (Sec. IV-B) on the shipped sample worlds, through the compiler's API.

"Visited" means an executed search-type command whose target is the landmark (DECISIONS).
Shortest-path lengths are checked against scipy's Dijkstra on the roadmap, independently of
the compiler's own search.
"""

from __future__ import annotations

import math
import re
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from navlang.compile.execute import execute
from navlang.compile.path import CompiledPath
from navlang.lang.names import LandmarkTable
from navlang.lang.pipeline import front_end
from navlang.roadmap.build import build_roadmap
from navlang.roadmap.model import Roadmap
from navlang.source import SourceFile
from navlang.world.config import load_config
from navlang.world.landmarks import read_landmark_file
from navlang.world.load import load_world
from navlang.world.model import World
from tests.conftest import ROOT

PROGRAMS = ROOT / "programs"


@cache
def loaded(kind: str) -> tuple[World, Roadmap, LandmarkTable]:
    config = load_config(PROGRAMS / kind / "world.toml")
    world = load_world(config)
    assert config.landmarks is not None
    landmarks = read_landmark_file(config.landmarks)
    return world, build_roadmap(world), LandmarkTable(landmarks.display, dict(landmarks.spans))


def compile_text(kind: str, text: str, name: str = "program.nav") -> CompiledPath:
    world, roadmap, table = loaded(kind)
    result = front_end(SourceFile(name, text), landmarks=table)
    assert result.graph is not None, result.diagnostics
    ran = execute(result.graph, world, roadmap)
    assert ran.path is not None, ran.diagnostics
    return ran.path


def compile_file(kind: str, program: str) -> CompiledPath:
    path = PROGRAMS / kind / program
    return compile_text(kind, path.read_text(encoding="utf-8"), str(path))


def node(kind: str, landmark: str) -> int:
    return loaded(kind)[0].landmarks[landmark].node


def dijkstra(kind: str, source: int, target: int) -> float:
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra as scipy_dijkstra

    _, roadmap, _ = loaded(kind)
    n = roadmap.node_count
    matrix = csr_matrix((roadmap.weights, roadmap.indices, roadmap.indptr), shape=(n, n))
    distances = scipy_dijkstra(matrix, indices=roadmap.index(source))
    return float(distances[roadmap.index(target)])


def test_mcs1_is_the_roadmap_shortest_path() -> None:
    path = compile_file("office", "mcs1.nav")
    assert [s.landmark for s in path.segments] == ["door", "pillar", "exit", "corner"]
    for segment in path.segments[1:]:
        start = path.waypoints[segment.start].node
        end = path.waypoints[segment.end].node
        assert segment.length == pytest.approx(dijkstra("office", start, end), rel=1e-9)


def test_mcs2_avoid_forces_a_longer_route_that_never_enters_the_sign() -> None:
    source = (PROGRAMS / "office" / "mcs2.nav").read_text(encoding="utf-8")
    with_avoid = compile_file("office", "mcs2.nav")
    without = compile_text("office", re.sub(r"(?m)^avoid .*\n", "", source))
    assert "avoid sign" in source
    assert with_avoid.length > without.length + 10.0
    sign = node("office", "sign")
    assert sign in [w.node for w in without.waypoints], "without `avoid` the route passes it"
    assert sign not in [w.node for w in with_avoid.waypoints]


def test_mcs3_visits_pillar_sign_and_object_twice_each() -> None:
    path = compile_file("garage", "mcs3.nav")
    visits = {name: 0 for name in ("pillar", "sign", "object")}
    for segment in path.segments:
        if segment.landmark in visits:
            visits[segment.landmark] += 1
            assert path.waypoints[segment.end].node == node("garage", segment.landmark)
    assert visits == {"pillar": 2, "sign": 2, "object": 2}
    iterations = [s.iterations for s in path.segments if s.landmark == "pillar"]
    assert iterations == [(1,), (2,)]


def turn_angle(path: CompiledPath, at: int) -> float:
    """Signed degrees (counter-clockwise positive) from the heading arriving at waypoint
    `at` to the move leaving it."""
    p = np.array([w.position[:2] for w in path.waypoints[at - 1 : at + 2]])
    heading, move = p[1] - p[0], p[2] - p[1]
    cross = heading[0] * move[1] - heading[1] * move[0]
    return math.degrees(math.atan2(cross, float(heading @ move)))


def test_patrol_turns_right_at_the_corner_both_laps() -> None:
    path = compile_file("office", "patrol.nav")
    corner = node("office", "corner")
    after = [s for s in path.segments if s.command == "go to sign" and s.iterations]
    assert len(after) == 2
    for segment in after:
        assert path.waypoints[segment.start].node == corner
        assert -150.0 <= turn_angle(path, segment.start) <= -30.0
        # The right turn sends the robot the long way round (the short way is about 10 m).
        assert segment.length > 30.0


def test_turns_leaves_the_corner_to_the_left() -> None:
    path = compile_file("office", "turns.nav")
    leaving = next(s for s in path.segments if s.command == "go to exit")
    assert path.waypoints[leaving.start].node == node("office", "corner")
    assert 30.0 <= turn_angle(path, leaving.start) <= 150.0


@pytest.mark.parametrize(
    ("kind", "program", "landmark", "radius", "inside"),
    [("office", "scoped.nav", "sign", 2.0, 2), ("garage", "detour.nav", "object", 3.0, 4)],
)
def test_scoped_avoid_keeps_every_move_inside_clear(
    kind: str, program: str, landmark: str, radius: float, inside: int
) -> None:
    path = compile_file(kind, program)
    roadmap = loaded(kind)[1]
    centre = roadmap.positions[roadmap.index(node(kind, landmark))]
    scoped = path.segments[1 : 1 + inside]
    for segment in scoped:
        for waypoint in path.waypoints[segment.start : segment.end + 1]:
            assert np.linalg.norm(np.array(waypoint.position) - centre) > radius
    # The block matters: the same moves without it pass closer.
    text = Path(PROGRAMS / kind / program).read_text(encoding="utf-8")
    plain = compile_text(kind, re.sub(r"avoid \S+ within \S+ m <", "loop 1 <", text))
    assert plain.length < path.length


@pytest.mark.parametrize("kind", ["office", "garage"])
def test_world_loads_cleanly_and_the_drive_never_crosses_an_obstacle(kind: str) -> None:
    world, roadmap, _ = loaded(kind)
    assert world.warnings == []
    assert roadmap.stats["pose_graph_edges_through_obstacles"] == 0
    if kind == "office":
        # The column at the top-right inner corner cuts the diagonal there.
        assert roadmap.stats["dropped_by_collision_check"] >= 1


def test_committed_sample_data_stays_small() -> None:
    total = sum(p.stat().st_size for p in PROGRAMS.rglob("*") if p.is_file())
    assert total < 10 * 2**20


def test_shipped_programs_match_their_golden_outputs(capsys: pytest.CaptureFixture[str]) -> None:
    """`navlang test programs/` passes: every example's path file (or expected diagnostics
    for the broken one) is current, and the programs check clean and are formatted."""
    from navlang.cli import main

    assert main(["test", str(PROGRAMS)]) == 0, capsys.readouterr().out
    examples = sorted([*PROGRAMS.glob("office/*.nav"), *PROGRAMS.glob("garage/*.nav")])
    goldens = [p for p in examples if p.with_suffix(".path.json").is_file()]
    assert len(goldens) == len(examples) - 1
    assert (PROGRAMS / "office" / "broken.stderr").is_file()
    assert main(["check", str(PROGRAMS)]) == 0
    assert main(["fmt", "--check", str(PROGRAMS)]) == 0
