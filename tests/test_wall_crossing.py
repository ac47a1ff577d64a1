"""A pose-graph edge through a wall of the map (tests/wall_world.py): `roadmap` names it,
`compile` warns at the statement whose path drives it, `render` draws that step in a warning
style; `drop_pose_edges_through_obstacles` plans around it instead."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from navlang.cli import main
from tests.wall_world import CROSSING, FIRST_CELL, write_wall_world


@pytest.fixture
def world(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("NO_COLOR", "1")
    return write_wall_world(tmp_path / "w").parent


def test_roadmap_names_the_edge_in_text_and_json(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["roadmap", "--world", str(world)]) == 0
    out, err = capsys.readouterr()
    assert "pose-graph edges through obstacles (kept):\n" in out
    assert "  1 - 2: first blocked cell at (2.05, 0.55), 2 blocked cells\n" in out
    assert "warning[W402]" in err and "note: edge 1 - 2: first blocked cell" in err
    assert main(["roadmap", "--world", str(world), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["pose_graph_edges_through_obstacles"] == 1
    assert report["edges_through_obstacles"] == [
        {
            "start": CROSSING[0],
            "end": CROSSING[1],
            "first_blocked_cell": list(FIRST_CELL),
            "blocked_cells": 2,
            "kept": True,
        }
    ]


def test_compile_warns_at_the_statement_that_drives_it(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (world / "loop.nav").write_text(
        "start at a\nloop 2 <\n  go to b\n  go to a\n>\n", encoding="utf-8"
    )
    assert main(["compile", str(world / "drive.nav"), "-o", "p.json"]) == 0
    err = capsys.readouterr().err
    assert err.count("warning[W521]") == 1
    assert "`go to b` drives pose-graph edge 1 - 2 through an obstacle of the map" in err
    assert f" --> {world / 'drive.nav'}:2:1\n" in err
    assert "  | ^^^^^^^ edge 1 - 2 crosses 2 blocked cells\n" in err
    assert "the first blocked cell from node 1 is at (2.05, 0.55) in `map`" in err
    path = json.loads(Path("p.json").read_text(encoding="utf-8"))
    assert [w["node"] for w in path["waypoints"]] == [0, 1, 2, 3]  # the robot's own track

    assert main(["compile", str(world / "loop.nav"), "-o", "l.json", "--error-format", "json"]) == 0
    found = json.loads(capsys.readouterr().out)["diagnostics"]
    assert [(d["code"], d["primary"]["line"]) for d in found] == [("W521", 3), ("W521", 4)]
    assert all("this statement drives that edge 2 times" in d["notes"] for d in found)


def test_render_draws_those_steps_with_a_legend_row(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["render", str(world / "drive.nav"), "-o", "p.svg"]) == 0
    svg = Path("p.svg").read_text(encoding="utf-8")
    assert svg.count('class="through-obstacle"') == 1
    assert "through an obstacle (1 step)" in svg
    assert "drives through an obstacle of the map (W521)" in svg
    (world / "round.nav").write_text("start at a\ngo to a\n", encoding="utf-8")
    assert main(["render", str(world / "round.nav"), "-o", "r.svg"]) == 0
    assert "through-obstacle" not in Path("r.svg").read_text(encoding="utf-8")


def test_the_world_option_drops_them_and_the_path_goes_round(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    world = write_wall_world(
        tmp_path / "w", extra_roadmap="drop_pose_edges_through_obstacles = true\n"
    ).parent
    assert main(["roadmap", "--world", str(world), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["edges"] == 5 and report["edges_through_obstacles"][0]["kept"] is False
    assert report["duplicate_pose_graph_edges_merged"] == 0
    assert main(["compile", str(world / "drive.nav"), "-o", "p.json"]) == 0
    assert "W521" not in capsys.readouterr().err
    path = json.loads(Path("p.json").read_text(encoding="utf-8"))
    assert [w["node"] for w in path["waypoints"]] == [0, 1, 4, 5, 2, 3]


def test_the_editor_engine_warns_too(world: Path) -> None:
    from navlang.workspace.engine import Workspace

    program = (world / "drive.nav").resolve()
    engine = Workspace()
    engine.open(program, program.read_text(encoding="utf-8"), 1)
    analysis = engine.analyse(program)
    assert analysis is not None and analysis.compiled is not None
    assert [d.code for d in analysis.diagnostics] == ["W521"]
