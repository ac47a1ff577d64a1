"""Audit of `navlang roadmap` on numbers at the edge of float64: coordinates whose squares
overflow, a `map_from_world` that scales them there, map resolutions and origins that overflow
the grid coordinates. Each was accepted: numpy's overflow warnings reached stderr, an edge got
an infinite length (which the search takes for a blocked edge), or the collision check computed
with NaN and kept edges through unknown space. Each is now an error at its line, with nothing
else on stderr.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import pytest

from navlang.cli import main

MAP = "image: map.pgm\nresolution: {resolution}\norigin: [{x}, {y}, 0]\n"


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("NO_COLOR", "1")
    # 2 x 2 cells, all free
    (tmp_path / "map.pgm").write_bytes(b"P5\n2 2\n255\n" + bytes([254] * 4))
    return tmp_path


def write(folder: Path, vertices: str, world: str = "", map_yaml: str | None = None) -> None:
    (folder / "pg.g2o").write_text(vertices, encoding="utf-8")
    lines = '[world]\nposegraph = "pg.g2o"\n'
    if map_yaml is not None:
        (folder / "map.yaml").write_text(map_yaml, encoding="utf-8")
        lines += 'map = "map.yaml"\n'
    (folder / "world.toml").write_text(lines + world, encoding="utf-8")


def roadmap(*args: str) -> int:
    """`navlang roadmap` with numpy's warnings made errors: on the command line they are
    lines on stderr."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        return main(["roadmap", *args])


def problems(capsys: pytest.CaptureFixture[str]) -> list[tuple[str, str, int | None, str]]:
    code = roadmap("--error-format", "json")
    captured = capsys.readouterr()
    assert captured.err == ""  # no numpy warning, no traceback
    assert code == 1
    return [
        (d["code"], d["file"], (d.get("primary") or {}).get("line"), d["message"])
        for d in json.loads(captured.out)["diagnostics"]
    ]


NEAR = "VERTEX_SE2 0 0.5 0.5 0\nVERTEX_SE2 1 1.5 0.5 0\n"


def test_a_vertex_past_the_coordinate_limit_is_an_error(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    write(folder, NEAR + "VERTEX_SE2 2 1e200 1e200 0\nEDGE_SE2 0 2 1 0 0 1 0 0 1 0 1\n")
    [(code, file, line, message)] = problems(capsys)
    assert (code, file, line) == ("E318", "world.toml", 2)  # `posegraph = "pg.g2o"`
    assert "vertex `2`" in message and "1e+12" in message


def test_an_edges_only_graph_chained_past_the_limit_is_an_error(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    steps = "".join(f"EDGE_SE2 {i} {i + 1} 1e307 0 0 1 0 0 1 0 1\n" for i in range(40))
    write(folder, steps)
    found = problems(capsys)
    assert [(c, f, line) for c, f, line, _ in found] == [("E318", "world.toml", 2)]


def test_a_map_from_world_that_scales_past_the_limit_points_at_itself(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scale = "map_from_world = [[1e9, 0, 0, 0], [0, 1e9, 0, 0], [0, 0, 1e9, 0], [0, 0, 0, 1]]\n"
    write(folder, NEAR + "VERTEX_SE2 2 5000 0 0\n", scale)
    [(code, file, line, message)] = problems(capsys)
    assert (code, file, line) == ("E318", "world.toml", 3)
    assert "map_from_world" in message


def test_map_from_world_entries_are_bounded(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # 1e200 squared overflowed in the determinant; the frame's up vector came out NaN.
    huge = "map_from_world = [[1e200, 0, 0, 0], [0, 1e200, 0, 0], [0, 0, 1e200, 0], [0, 0, 0, 1]]\n"
    write(folder, "VERTEX_SE2 0 0 0 0\n", huge)
    [(code, file, line, _)] = problems(capsys)
    assert (code, file, line) == ("E303", "world.toml", 3)


@pytest.mark.parametrize(
    ("resolution", "x", "y"),
    [("5e-324", 0, 0), ("1e-300", 0, 0), (0.5, "1e300", 0), (0.5, 0, "-1.7e308")],
    ids=["denormal-resolution", "tiny-resolution", "far-origin-x", "far-origin-y"],
)
def test_a_map_whose_grid_coordinates_overflow_is_an_error(
    folder: Path, capsys: pytest.CaptureFixture[str], resolution: object, x: object, y: object
) -> None:
    # With resolution 5e-324 the grid coordinates were inf and NaN: every edge was kept,
    # although `unknown_is_obstacle` blocks the unknown space all around the tiny map.
    blocked = "[roadmap]\nunknown_is_obstacle = true\n"
    write(folder, NEAR, blocked, MAP.format(resolution=resolution, x=x, y=y))
    found = problems(capsys)
    expected_line = 2 if resolution in ("5e-324", "1e-300") else 3
    assert [(c, f, line) for c, f, line, _ in found] == [("E322", "map.yaml", expected_line)]


def test_coordinates_just_inside_the_limits_still_build(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    far = "VERTEX_SE2 0 1e12 -1e12 0\nVERTEX_SE2 1 1e12 -1e12 0\nEDGE_SE2 0 1 0 0 0 1 0 0 1 0 1\n"
    write(folder, far, "", MAP.format(resolution="1e-6", x="-1e12", y="1e12"))
    assert roadmap("--format", "json") == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["edges"] == 1
    assert "Warning" not in captured.err
