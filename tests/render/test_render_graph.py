"""`navlang graph -o FILE.png|FILE.svg`: the motion-command graph picture (paper Fig. 7)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from navlang.cli import main
from navlang.lang.motion import Kind, MotionGraph
from navlang.lang.pipeline import front_end
from navlang.lang.reader import read_source
from navlang.render.graph_picture import graph_scene
from navlang.render.png import draw
from navlang.render.scene import Line, Polygon
from navlang.render.svg import render_svg
from tests.conftest import ROOT

GARAGE = ROOT / "programs" / "garage"
PROGRAM = "start at ramp\nloop 2 <\n    go to pillar\n    go to sign\n>\nstop at ramp\n"


def _graph(tmp_path: Path, text: str = PROGRAM) -> MotionGraph:
    path = tmp_path / "p.nav"
    path.write_text(text, encoding="utf-8")
    result = front_end(read_source(path, "p.nav"))
    assert result.graph is not None, result.diagnostics
    return result.graph


def test_every_command_is_a_box_in_source_order(tmp_path: Path) -> None:
    graph = _graph(tmp_path)
    scene = graph_scene(graph, title="p.nav")
    boxes = [i for i in scene.items if isinstance(i, Polygon) and i.role.startswith("node ")]
    assert [b.role for b in boxes] == [f"node {n.kind.name.lower()}" for n in graph.nodes]
    tops = [min(y for _, y in b.points) for b in boxes]
    assert tops == sorted(tops)
    texts = [i.text for i in scene.items if getattr(i, "role", "") == "command"]
    assert texts == [n.text for n in graph.nodes]


def test_loop_back_edge_runs_right_and_exit_edge_left(tmp_path: Path) -> None:
    graph = _graph(tmp_path)
    scene = graph_scene(graph, title="p.nav")
    boxes = [i for i in scene.items if isinstance(i, Polygon) and i.role.startswith("node ")]
    left = min(x for b in boxes for x, _ in b.points)
    right = max(x for b in boxes for x, _ in b.points)
    edges = [i for i in scene.items if isinstance(i, Line) and i.role == "edge"]
    xs = [[x for x, _ in i.parts[0]] for i in edges]
    assert sum(min(x) < left for x in xs) == 1  # the loop's exit to `stop at`
    assert sum(max(x) > right for x in xs) == 1  # `go to sign` back to the loop head
    labels = [i.text for i in scene.items if getattr(i, "role", "") == "condition"]
    assert labels == ["visits <= 2", "visits > 2; reset 2:1"]


def test_graph_colours_match_the_path_picture(tmp_path: Path) -> None:
    if not (GARAGE / "world.toml").is_file():
        pytest.skip("the sample worlds are not generated")
    program = GARAGE / "mcs3.nav"
    graph_svg, path_svg = tmp_path / "graph.svg", tmp_path / "path.svg"
    assert main(["graph", str(program), "-o", str(graph_svg)]) == 0
    assert main(["render", str(program), "-o", str(path_svg)]) == 0
    boxes = re.findall(
        r'<polygon class="node goto" points="[^"]*" fill="#[0-9a-f]{6}" stroke="(#[0-9a-f]{6})"',
        graph_svg.read_text(encoding="utf-8"),
    )
    segments = re.findall(
        r'<path class="segment" [^>]* stroke="(#[0-9a-f]{6})"[^>]*><title>(\d+:\d+) go to',
        path_svg.read_text(encoding="utf-8"),
    )
    first_seen = list(dict.fromkeys(segments))
    assert len(boxes) == 3
    assert boxes == [colour for colour, _ in first_seen]


def test_graph_picture_is_deterministic_and_png_sized(tmp_path: Path) -> None:
    graph = _graph(tmp_path)
    assert render_svg(graph_scene(graph, title="p.nav")) == render_svg(
        graph_scene(graph, title="p.nav")
    )
    scene = graph_scene(graph, title="p.nav")
    assert draw(scene).shape == (scene.view.height, scene.view.width, 3)


def test_graph_png_from_the_command_line(tmp_path: Path) -> None:
    program = tmp_path / "p.nav"
    program.write_text(PROGRAM, encoding="utf-8")
    out = tmp_path / "p.png"
    assert main(["graph", str(program), "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["graph", str(program), "-o", str(tmp_path / "p.dot")]) == 0
    assert (tmp_path / "p.dot").read_text(encoding="utf-8").startswith("digraph")


def test_empty_graph_draws_a_note() -> None:
    # The front end rejects an empty program, but a graph JSON may still hold no nodes.
    graph = MotionGraph("p.nav", None, (), ())
    assert "empty program" in render_svg(graph_scene(graph, title="p.nav"))


def test_avoid_block_end_names_its_avoid(tmp_path: Path) -> None:
    graph = _graph(tmp_path, "start at door\navoid sign <\n    go to exit\n>\n")
    assert any(n.kind is Kind.AVOID_END for n in graph.nodes)
    texts = [
        i.text for i in graph_scene(graph, title="p").items if getattr(i, "role", "") == "command"
    ]
    assert texts[-1] == "end of avoid sign"
