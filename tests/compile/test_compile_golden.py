"""Golden compile tests: every program of the golden world (tests/golden/compile/world) with
its expected `X.path.json` or `X.stderr` (as `navlang test` compares them), and the graph-only
errors (hand-built motion graphs) rendered as text."""

from __future__ import annotations

from pathlib import Path

import pytest
from compile_fixtures import make_roadmap, make_world

from navlang.compile.execute import execute
from navlang.diagnostics import Sink
from navlang.goldens.outputs import GoldenCompiler
from navlang.lang.motion import Edge, Kind, MotionGraph, Node
from navlang.report import Sources, render_text, summary_line
from navlang.source import SourceFile, Span

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "compile"
CASES = sorted((GOLDEN / "world" / "programs").glob("*.nav"))


@pytest.fixture(scope="module")
def compiler() -> GoldenCompiler:
    return GoldenCompiler()


@pytest.mark.parametrize("program", CASES, ids=[p.stem for p in CASES])
def test_case(program: Path, compiler: GoldenCompiler, golden) -> None:  # type: ignore[no-untyped-def]
    target, actual = compiler.actual(program)
    golden.check(target, actual)


def test_every_compile_error_has_a_golden_case() -> None:
    from navlang.compile.codes import CODES

    covered = {p.stem.split("_")[0] for p in CASES} | set(GRAPH_CASES)
    # E514 (no world) depends on where the file is; W530 (actions a format drops) on the
    # output format; both are tested in test_compile_cli. W520 (nav2-yaml outside the map
    # frame) needs another frame and W521 (a path through a wall) a map, which this world has
    # not: test_compile_nav2_yaml and tests/test_wall_crossing.py test them.
    assert covered >= set(CODES) - {"E514", "W530", "W520", "W521"}


# --- graph-only errors: a graph written by hand (`--graph`) can do what no program does ----

ROADMAP = make_roadmap([(0, 0, 0), (1, 0, 0), (2, 0, 0)], [(0, 1), (1, 2)], [1, 2, 3])
WORLD = make_world({"door": 1, "hall": 2, "exit": 3})


def _graph(
    text: str, kinds: list[tuple[Kind, dict[str, object]]], edges: list[Edge]
) -> MotionGraph:
    lines = text.splitlines()
    nodes = []
    for i, (kind, extra) in enumerate(kinds):
        line = lines[i]
        span = Span("graph.nav", i + 1, 1, i + 1, len(line) + 1)
        nodes.append(Node(i, kind, span, line.strip(), **extra))  # type: ignore[arg-type]
    return MotionGraph("graph.nav", 0 if nodes else None, tuple(nodes), tuple(edges))


GRAPH_CASES: dict[str, tuple[str, MotionGraph, int]] = {
    "E508": (
        "start at door\ngo to exit\ngo to door\n",
        _graph(
            "start at door\ngo to exit\ngo to door\n",
            [
                (Kind.START, {"landmark": "door"}),
                (Kind.GOTO, {"landmark": "exit"}),
                (Kind.GOTO, {"landmark": "door"}),
            ],
            [Edge(0, 1), Edge(1, 2), Edge(2, 1)],
        ),
        20,
    ),
    "E509": (
        "start at door\ngo to exit\ngo to hall\n",
        _graph(
            "start at door\ngo to exit\ngo to hall\n",
            [
                (Kind.START, {"landmark": "door"}),
                (Kind.GOTO, {"landmark": "exit"}),
                (Kind.GOTO, {"landmark": "hall"}),
            ],
            [Edge(0, 1), Edge(0, 2)],
        ),
        100,
    ),
    "E510": (
        "start at dor\n",
        _graph("start at dor\n", [(Kind.START, {"landmark": "dor"})], []),
        100,
    ),
    "E511": (
        "go to exit\nstart at door\n",
        _graph(
            "go to exit\nstart at door\n",
            [(Kind.GOTO, {"landmark": "exit"}), (Kind.START, {"landmark": "door"})],
            [Edge(0, 1)],
        ),
        100,
    ),
    "E512": ("avoid hall\n", _graph("avoid hall\n", [(Kind.AVOID, {"landmark": "hall"})], []), 100),
    "E513": (
        "start at door\n>\n",
        _graph(
            "start at door\n>\n",
            [(Kind.START, {"landmark": "door"}), (Kind.AVOID_END, {"scope": 7})],
            [Edge(0, 1)],
        ),
        100,
    ),
    "E530": (
        "start at door\ndo foto\n",
        _graph(
            "start at door\ndo foto\n",
            [(Kind.START, {"landmark": "door"}), (Kind.DO, {"action": "foto"})],
            [Edge(0, 1)],
        ),
        100,
    ),
}


@pytest.mark.parametrize("code", sorted(GRAPH_CASES))
def test_graph_only_error(code: str, golden) -> None:  # type: ignore[no-untyped-def]
    text, graph, max_steps = GRAPH_CASES[code]
    result = execute(graph, WORLD, ROADMAP, max_steps=max_steps)
    assert result.path is None
    sink = Sink()
    sink.extend(result.diagnostics)
    rendered = render_text(sink.sorted(), Sources({"graph.nav": SourceFile("graph.nav", text)}))
    line = summary_line(sink.error_count(), sink.warning_count())
    golden.check(GOLDEN / "graph" / f"{code}.stderr", rendered + f"{line}\n")
