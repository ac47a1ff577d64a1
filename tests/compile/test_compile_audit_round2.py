"""Round 2 through the command line, against hand computation: `visit` where the robot already
stands, budgets met exactly, the CSV's timing column and the RMF task's wait text.

The world is a 5 x 5 grid with 1 m between neighbours (vertex 100 + 10 y + x at (x, y)); at the
default 0.5 m/s a metre takes 2 s and a quarter turn, at 90 °/s, 1 s.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from navlang.cli import main

LANDMARKS = {"sw": 100, "s2": 102, "se": 104, "w2": 120, "mid": 122, "e2": 124, "ne": 144}


@pytest.fixture
def grid(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("NO_COLOR", "1")
    lines = [f"VERTEX_SE2 {100 + 10 * y + x} {x} {y} 0" for y in range(5) for x in range(5)]
    for y in range(5):
        for x in range(5):
            i = 100 + 10 * y + x
            if x < 4:
                lines.append(f"EDGE_SE2 {i} {i + 1} 1 0 0 1 0 0 1 0 1")
            if y < 4:
                lines.append(f"EDGE_SE2 {i} {i + 10} 1 0 0 1 0 0 1 0 1")
    (tmp_path / "poses.g2o").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (tmp_path / "landmarks.yaml").write_text(
        "landmarks:\n" + "".join(f"  {k}:\n    node: {v}\n" for k, v in LANDMARKS.items()),
        encoding="utf-8",
    )
    (tmp_path / "world.toml").write_text(
        '[world]\nposegraph = "poses.g2o"\nlandmarks = "landmarks.yaml"\n\n'
        "[roadmap]\nk = 4\nradius = 1.1\ncollision_check = false\n\n"
        "[actions.photo]\nduration = 3\n",
        encoding="utf-8",
    )
    return tmp_path


def _compile(program: str, capsys: pytest.CaptureFixture[str], *options: str) -> str:
    Path("p.nav").write_text(program, encoding="utf-8")
    code = main(["compile", "p.nav", "-o", "-", *options])
    out, err = capsys.readouterr()
    assert code == 0, err
    return out


def _nodes(program: str, capsys: pytest.CaptureFixture[str]) -> list[int]:
    path = json.loads(_compile(program, capsys))
    return [w["node"] for w in path["waypoints"]]


# --- `visit` where the robot already stands: the pending edits are for the first move ----------


def test_a_pending_avoid_keeps_applying_past_a_listed_landmark_where_the_robot_stands(
    grid: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # At w2 (0, 2), `avoid mid` (2, 2) must keep the move to e2 (4, 2) off the middle row, as it
    # does for `go to e2`; w2 is visited at once, without moving.
    detour = _nodes("start at w2\navoid mid\ngo to e2\n", capsys)
    assert 122 not in detour and len(detour) == 7
    for listed in ("w2, e2", "e2, w2"):
        nodes = _nodes(f"start at w2\navoid mid\nvisit {listed}\n", capsys)
        assert nodes == detour, listed


def test_a_pending_turn_keeps_applying_past_a_listed_landmark_where_the_robot_stands(
    grid: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Arriving at mid heading east, `left at mid` leaves only the exit north.
    turned = _nodes("start at w2\ngo to mid\nleft at mid\ngo to e2\n", capsys)
    assert turned[3] == 132
    assert _nodes("start at w2\ngo to mid\nleft at mid\nvisit mid, e2\n", capsys) == turned


def test_a_visit_from_one_of_its_landmarks_goes_there_first_and_says_so(
    grid: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = json.loads(_compile("start at w2\navoid mid\nvisit e2, w2\n", capsys))
    assert [(s["landmark"], s["length"]) for s in path["segments"]] == [
        ("w2", 0.0),
        ("w2", 0.0),
        ("e2", 6.0),
    ]
    # 6 m at 0.5 m/s, two quarter turns (the first move turns from nothing).
    assert path["duration"] == 14.0


def test_a_visit_that_never_moves_leaves_the_edits_for_the_next_move(
    grid: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    detour = _nodes("start at w2\navoid mid\ngo to e2\n", capsys)
    assert _nodes("start at w2\navoid mid\nvisit w2\ngo to e2\n", capsys) == detour


def test_a_pending_avoid_on_every_first_leg_says_so(
    grid: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    Path("p.nav").write_text("start at w2\navoid mid\nvisit mid\n", encoding="utf-8")
    assert main(["compile", "p.nav", "-o", "p.json", "--error-format", "json"]) == 1
    (found,) = json.loads(capsys.readouterr().out)["diagnostics"]
    assert found["code"] == "E532"
    assert found["notes"] == [
        "`mid` is inside the area `avoid mid` at 2:1 keeps clear for the first leg"
    ]


# --- budgets met exactly -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("program", "seconds"),
    [
        # 0.1 + 0.1 + 0.1 is 0.30000000000000004 in floats.
        ("budget 0.3 s\nstart at sw\nloop 3 < wait 0.1 s >\n", 0.3),
        # 0.57 min is 34.199999999999996 s in floats.
        ("budget 0.57 min\nstart at sw\nwait 34.2 s\n", 34.2),
        # 6 m at 0.5 m/s and one quarter turn.
        ("budget 13 s\nstart at sw\ngo to s2\ngo to se\ngo to e2\nwait 0 s\n", 13.0),
    ],
)
def test_a_budget_met_exactly_is_met(
    program: str, seconds: float, grid: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert json.loads(_compile(program, capsys))["duration"] == seconds


def test_a_budget_missed_by_a_little_says_by_how_much(
    grid: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    Path("p.nav").write_text("budget 34.2 s\nstart at sw\nwait 34.21 s\n", encoding="utf-8")
    assert main(["compile", "p.nav", "-o", "-"]) == 1
    err = capsys.readouterr().err
    assert "error[E531]: the program takes about 34.21 s, more than its budget of 34.2 s" in err
    assert "over by 0.01 s" in err
    Path("p.nav").write_text("budget 1234567 s\nstart at sw\nwait 1234568 s\n", encoding="utf-8")
    assert main(["compile", "p.nav", "-o", "-"]) == 1
    err = capsys.readouterr().err
    assert "takes about 1234568.0 s, more than its budget of 1234567 s" in err
    assert "over by 1.0 s" in err


# --- the CSV's timing column -------------------------------------------------------------------


def test_csv_names_the_move_that_reached_a_waypoint_and_its_seconds(
    grid: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # `go to s2` again (W501) and the visit's first leg to s2 are zero-length segments that end
    # where `go to s2` did; the row keeps the move's command and seconds, so the column sums to
    # the path's time.
    program = "start at sw\ngo to s2\ngo to s2\nvisit s2, se\n"
    rows = list(csv.DictReader(io.StringIO(_compile(program, capsys, "--format", "csv"))))
    assert [(r["command"], r["line"], r["duration"]) for r in rows if r["command"]] == [
        ("start at sw", "1", "0.0"),
        ("go to s2", "2", "4.0"),
        ("visit s2, se", "4", "4.0"),
    ]
    total = json.loads(_compile(program, capsys))["duration"]
    assert sum(float(r["duration"] or 0) for r in rows) == total == 8.0


# --- the RMF task's wait text ------------------------------------------------------------------


def test_rmf_task_writes_a_wait_with_every_digit(
    grid: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = _compile(
        "start at sw\nwait 1234567 s\nwait 1.5 min\nwait 0.25 s\n", capsys, "--format", "rmf-task"
    )
    phases = json.loads(out)["request"]["description"]["phases"]
    waits = [
        activity["description"]
        for phase in phases
        for activity in phase["activity"]["description"]["activities"]
        if activity["category"] == "perform_action"
    ]
    assert [
        (w["description"]["detail"], w["unix_millis_action_duration_estimate"]) for w in waits
    ] == [
        ("wait 1234567 s", 1234567000),
        ("wait 90 s", 90000),
        ("wait 0.25 s", 250),
    ]


def test_best_order_with_a_landmark_where_the_robot_stands_keeps_the_tie_rule() -> None:
    import numpy as np

    from navlang.compile.visit_order import best_order

    # A - B - C on a line, 1 m apart, the robot on B: A, B, C and B, A, C are both 3 m, and the
    # listed order picks A first, as without knowing that B is where the robot stands.
    between = np.array([[0.0, 1.0, 2.0], [1.0, 0.0, 1.0], [2.0, 1.0, 0.0]])
    first = between[1].copy()
    assert best_order(first, between) == ([0, 1, 2], 3.0)
    assert best_order(first, between, [False, True, False]) == ([0, 1, 2], 3.0)
    # A pending edit that makes A 5 m away for the first move: B (no move), then C, then A.
    first[0] = 5.0
    assert best_order(first, between, [False, True, False]) == ([1, 2, 0], 3.0)
    # Every landmark where the robot stands: the listed order, no metres.
    assert best_order(np.zeros(2), np.zeros((2, 2)), [True, True]) == ([0, 1], 0.0)
