"""Round 2 of the language in the compiler: the time model, `visit`'s order, `budget`, `explain`
and the outputs that carry (or drop) actions."""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import replace
from pathlib import Path

import networkx as nx
import numpy as np
import pytest
from compile_fixtures import make_roadmap, make_world
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from navlang.cli import main
from navlang.compile.execute import execute
from navlang.compile.timing import segment_durations, turn_angles
from navlang.compile.visit_order import best_order
from navlang.diagnostics import DiagnosticError
from navlang.lang.graph_json import dump_graph, load_graph
from navlang.lang.pipeline import front_end
from navlang.source import SourceFile
from navlang.world.settings import RobotParams

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "compile"
INF = math.inf


# --- visit order ------------------------------------------------------------------------------


def test_best_order_is_exact_and_breaks_ties_by_the_listed_order() -> None:
    between = np.array([[0.0, 1.0, 5.0], [1.0, 0.0, 1.0], [5.0, 1.0, 0.0]])
    # From the robot, 0 and 2 are both 1 m away: 0, 1, 2 and 2, 1, 0 tie; the listed order wins.
    assert best_order(np.array([1.0, 3.0, 1.0]), between) == ([0, 1, 2], 3.0)
    assert best_order(np.array([2.0, 3.0, 1.0]), between) == ([2, 1, 0], 3.0)
    assert best_order(np.zeros(0), np.zeros((0, 0))) == ([], 0.0)


def test_best_order_none_when_some_landmark_cannot_be_reached() -> None:
    between = np.array([[0.0, INF], [INF, 0.0]])
    assert best_order(np.array([1.0, 1.0]), between) is None
    assert best_order(np.array([INF]), np.zeros((1, 1))) is None


@st.composite
def visit_cases(draw: st.DrawFn) -> tuple[object, ...]:
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    n = draw(st.integers(6, 30))
    pos = rng.uniform(0.0, 10.0, (n, 3)) * np.array([1.0, 1.0, 0.0])
    edges = set()
    for i in range(n):
        d = np.linalg.norm(pos - pos[i], axis=1)
        for j in np.argsort(d, kind="stable")[1:4].tolist():
            edges.add((min(i, j), max(i, j)))
    count = draw(st.integers(1, 6))
    nodes = rng.permutation(n)[: count + 1].tolist()
    return pos, sorted(edges), nodes


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(visit_cases())
def test_visit_is_never_longer_than_any_order_of_its_names(case: tuple[object, ...]) -> None:
    pos, edges, nodes = case
    assert isinstance(nodes, list) and isinstance(edges, list) and isinstance(pos, np.ndarray)
    names = [f"l{i}" for i in range(len(nodes))]
    roadmap = make_roadmap(pos.tolist(), edges)
    world = make_world(dict(zip(names, nodes, strict=True)))
    text = f"start at {names[0]}\nvisit {', '.join(names[1:])}\n"
    graph = front_end(SourceFile("v.nav", text)).graph
    assert graph is not None
    got = execute(graph, world, roadmap)
    # The brute force, on networkx: every permutation of the listed names.
    g = nx.Graph()
    for a, b in edges:
        g.add_edge(a, b, weight=math.dist(pos[a], pos[b]))
    g.add_nodes_from(range(len(pos)))
    lengths = dict(nx.all_pairs_dijkstra_path_length(g))
    tours = [
        sum(lengths[a].get(b, INF) for a, b in itertools.pairwise([nodes[0], *order]))
        for order in itertools.permutations(nodes[1:])
    ]
    shortest = min(tours)
    if not math.isfinite(shortest):
        assert got.path is None and "E532" in {d.code for d in got.diagnostics}
        return
    assert got.path is not None, [d.message for d in got.diagnostics]
    assert got.path.length <= shortest * (1 + 1e-9) + 1e-9
    assert math.isclose(got.path.length, shortest, rel_tol=1e-9, abs_tol=1e-9)
    visited = [s.landmark for s in got.path.segments[1:]]
    assert sorted(visited) == sorted(names[1:])


# --- the time model ---------------------------------------------------------------------------


def test_turns_cost_their_angle_and_straight_runs_nothing() -> None:
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 5], [0, 1, 5], [1, 1, 5]], float)
    angles = turn_angles(square, (0.0, 0.0, 1.0))
    # The first move turns from nothing; a vertical move has no heading and keeps the last one.
    assert angles.tolist() == pytest.approx([0.0, 90.0, 0.0, 90.0, 180.0])
    robot = RobotParams(speed=2.0, turn_rate=45.0)
    seconds = segment_durations(square, (0.0, 0.0, 1.0), [(0, 2, 2.0), (2, 5, 7.0)], robot)
    assert seconds == pytest.approx([1.0 + 2.0, 3.5 + 2.0 + 4.0])


# --- compiled programs: explain, budget, formats -----------------------------------------------


@pytest.mark.parametrize("case", ["round2", "tour"])
def test_explain_golden(case: str, golden_tree: Path, capsys, golden) -> None:  # type: ignore[no-untyped-def]
    program = f"world/programs/{case}.nav"
    assert main(["explain", program]) == 0
    text = capsys.readouterr().out
    golden.check(GOLDEN / "explain" / f"{case}.explain.txt", text)
    assert main(["explain", program, "--format", "json"]) == 0
    data = capsys.readouterr().out
    golden.check(GOLDEN / "explain" / f"{case}.explain.json", data)
    path = json.loads((GOLDEN / "world" / "programs" / f"{case}.path.json").read_text())
    rows = json.loads(data)["rows"]
    # The same seconds as the path file, and the last cumulative is the total.
    assert rows[-1]["cumulative"] == pytest.approx(path["duration"], abs=1e-5)
    assert sum(r["metres"] for r in rows) == pytest.approx(path["length"], abs=1e-5)


def test_explain_of_a_program_with_errors_shows_them(golden_tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["explain", "world/programs/E531_over_budget.nav"]) == 1
    out = capsys.readouterr()
    assert out.out == "" and "error[E531]" in out.err
    assert main(["explain", "world/programs/missing.nav"]) == 2


def test_formats_without_actions_warn_with_the_dropped_ones(  # type: ignore[no-untyped-def]
    golden_tree: Path, capsys, golden
) -> None:
    program = "world/programs/round2.nav"
    for fmt in ("nav2-yaml", "ros-path"):
        assert main(["compile", program, "--format", fmt, "--out-dir", "o"]) == 0
        err = capsys.readouterr().err
        golden.check(GOLDEN / "formats" / f"round2.{fmt}.stderr", err)
        assert f"warning[W530]: `{fmt}` cannot carry actions: 4 dropped" in err
        assert '`wait 2 s` at 4:1, `do photo` at 6:1, `do "open door"` at 9:5' in err
    assert main(["compile", program, "--format", "csv", "-o", "r.csv"]) == 0
    assert "W530" not in capsys.readouterr().err
    rows = (golden_tree / "r.csv").read_text().splitlines()
    assert rows[1] == "0,100,0.0,0.0,0.0,door,waypoint,start at door,3,0.0"
    assert rows[2] == "0,100,0.0,0.0,0.0,,wait,wait 2 s,4,2.0"
    assert sum(1 for r in rows if ",do," in r or ",wait," in r) == 4


def test_a_version_1_graph_still_compiles(golden_tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    source = SourceFile(
        "world/programs/tour.nav", (golden_tree / "world/programs/tour.nav").read_text()
    )
    graph = front_end(source).graph
    assert graph is not None
    data = json.loads(dump_graph(graph))
    data["format"] = "navlang.graph/1"
    for node in data["nodes"]:
        for key in ("duration", "action", "targets"):
            del node[key]
    old = json.dumps(data)
    assert load_graph(old, "tour.graph.json") == load_graph(dump_graph(graph), "tour.graph.json")
    data["nodes"][0]["duration"] = 1.0
    with pytest.raises(DiagnosticError, match=r"not a key of `navlang\.graph/1`"):
        load_graph(json.dumps(data), "tour.graph.json")


def test_navlang_test_takes_a_version_1_path_file_for_stale(golden_tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    expected = golden_tree / "world/programs/tour.path.json"
    current = expected.read_text()
    old = json.loads(current)
    old["format"] = "navlang.path/1"
    del old["duration"], old["actions"]
    for segment in old["segments"]:
        del segment["duration"]
    expected.write_text(json.dumps(old, indent=2) + "\n")
    assert main(["test", "world/programs/tour.nav"]) == 1
    out = capsys.readouterr()
    assert "1 failed" in out.out + out.err and "navlang.path/2" in out.out + out.err
    assert "error" not in out.err.lower()
    assert main(["test", "--bless", "world/programs/tour.nav"]) == 0
    assert expected.read_text() == current


def test_the_editor_engine_knows_actions_and_times_them(golden_tree: Path) -> None:
    from navlang.workspace.engine import Workspace

    workspace = Workspace()
    program = golden_tree / "world" / "programs" / "edit.nav"
    workspace.open(program, "start at door\ndo foto\n", 1)
    analysis = workspace.analyse(program)
    assert analysis is not None
    assert [(d.code, d.help) for d in analysis.diagnostics] == [("E210", "did you mean `photo`?")]
    workspace.change(program, "start at door\ndo photo\nwait 1 min\n", 2)
    analysis = workspace.analyse(program)
    assert analysis is not None and analysis.compiled is not None
    assert analysis.compiled.duration == 63.0


def test_a_graph_with_a_visit_too_long_to_order_is_refused(golden_tree: Path) -> None:
    text = "start at door\nvisit north, south\n"
    graph = front_end(SourceFile("v.nav", text)).graph
    assert graph is not None
    data = json.loads(dump_graph(graph))
    data["nodes"][1]["targets"] = [f"l{i}" for i in range(13)]
    with pytest.raises(DiagnosticError, match="lists more than 12 landmarks"):
        load_graph(json.dumps(data), "v.graph.json")
    # Built in code past the reader, the executor refuses it before any search.
    long = replace(graph.nodes[1], targets=tuple(f"l{i}" for i in range(13)))
    built = replace(graph, nodes=(graph.nodes[0], long))
    roadmap = make_roadmap([(0.0, 0.0, 0.0)], [])
    result = execute(built, make_world({"door": 0}), roadmap)
    assert result.path is None and [d.code for d in result.diagnostics] == ["E513"]


@pytest.mark.parametrize("form", ["json", "csv", "rmf-task", "nav2-yaml"])
def test_a_time_past_the_largest_number_is_e533_in_every_format(  # type: ignore[no-untyped-def]
    golden_tree: Path, capsys, form: str
) -> None:
    # One move takes forever at this speed (a positive number, so the world file is valid).
    toml = golden_tree / "world" / "world.toml"
    toml.write_text(toml.read_text().replace("speed = 0.5", "speed = 1e-310"))
    out = golden_tree / "out.txt"
    code = main(["compile", "world/programs/tour.nav", "--format", form, "-o", str(out)])
    assert code == 1 and not out.exists()
    err = capsys.readouterr().err
    assert "error[E533]" in err and "internal error" not in err
    assert main(["explain", "world/programs/tour.nav"]) == 1
    assert "error[E533]" in capsys.readouterr().err
