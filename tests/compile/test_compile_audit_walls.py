"""W521's note names the first blocked cell in the direction the statement drives the edge
(tests/wall_world.py: edge 1 - 2 crosses the wall's cells at x 2.05 and 2.15)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from navlang.cli import main
from tests.wall_world import FIRST_CELL, write_wall_world

# The centre of the first wall cell met going from vertex 2 to vertex 1.
FIRST_CELL_BACK = (2.15, 0.55)


@pytest.fixture
def world(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("NO_COLOR", "1")
    folder = write_wall_world(tmp_path / "w").parent
    # `a2` shares vertex 0 with `a`: a `visit` of both ends can then drive the edge each way.
    (folder / "landmarks.yaml").write_text(
        "landmarks:\n  a:\n    node: 0\n  a2:\n    node: 0\n  b:\n    node: 3\n",
        encoding="utf-8",
    )
    return folder


def _notes(world: Path, program: str, capsys: pytest.CaptureFixture[str]) -> list[list[str]]:
    (world / "p.nav").write_text(program, encoding="utf-8")
    assert main(["compile", str(world / "p.nav"), "-o", "p.json", "--error-format", "json"]) == 0
    found = json.loads(capsys.readouterr().out)["diagnostics"]
    assert {d["code"] for d in found} == {"W521"}
    return [d["notes"] for d in found]


def test_the_note_counts_from_the_node_the_robot_leaves(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    x, y = FIRST_CELL_BACK
    # b (vertex 3) -> 2 -> 1 -> a: the wall is met at x 2.15 first, going from vertex 2.
    assert _notes(world, "start at b\ngo to a\n", capsys) == [
        [f"the first blocked cell from node 2 is at ({x:g}, {y:g}) in `map`"]
    ]
    x, y = FIRST_CELL
    assert _notes(world, "start at a\ngo to b\n", capsys) == [
        [f"the first blocked cell from node 1 is at ({x:g}, {y:g}) in `map`"]
    ]


def test_one_statement_driving_the_edge_both_ways_names_both_ends(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Iteration 1 goes a2 (here) then b: 1 -> 2; iteration 2 from b goes b (here) then a2: 2 -> 1.
    notes = _notes(world, "start at a\nloop 2 <\n  visit b, a2\n>\n", capsys)
    assert notes == [
        [
            "the first blocked cell from node 1 is at (2.05, 0.55) in `map`",
            "the first blocked cell from node 2 is at (2.15, 0.55) in `map`",
            "this statement drives that edge 2 times",
        ]
    ]
