"""The map-plane rule (navlang/world/plane.py): every `up` gets a `map_from_world` line that
really turns it onto +z, and a world without a plane is refused with that line."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from navlang.diagnostics import DiagnosticError
from navlang.world.load import UP_VECTORS, load_world_file
from navlang.world.plane import (
    MAP_FROM_WORLD_FOR_UP,
    map_from_world_line,
    map_plane_problem,
    require_map_plane,
)


@pytest.mark.parametrize("up", sorted(UP_VECTORS))
def test_each_suggested_transform_is_rigid_and_takes_up_to_z(up: str) -> None:
    matrix = np.array(json.loads(MAP_FROM_WORLD_FOR_UP[up]), dtype=float)
    rotation = matrix[:3, :3]
    assert np.allclose(rotation.T @ rotation, np.eye(3)) and np.linalg.det(rotation) == 1.0
    assert np.allclose(rotation @ np.array(UP_VECTORS[up]), (0.0, 0.0, 1.0))
    assert (matrix[3] == (0, 0, 0, 1)).all() and (matrix[:3, 3] == 0).all()


def _world(folder: Path, up: str, transform: str | None) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "poses.g2o").write_text(
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 2 0 0 0 1\n", encoding="utf-8"
    )
    lines = ["[world]", 'posegraph = "poses.g2o"', f'up = "{up}"']
    if transform is not None:
        lines.append(f"map_from_world = {transform}")
    (folder / "world.toml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return folder / "world.toml"


@pytest.mark.parametrize("up", sorted(UP_VECTORS))
def test_the_suggested_line_pasted_into_world_toml_gives_a_plane(tmp_path: Path, up: str) -> None:
    plain = load_world_file(_world(tmp_path / "plain", up, None))
    problem = map_plane_problem(plain, "`--format geojson`")
    if up == "z":
        assert problem is None
        return
    assert problem is not None and problem.code == "E340"
    assert problem.primary is not None and problem.primary.span.line == 3  # the `up` line
    assert f'`up` is "{up}"' in problem.message and "`--format geojson`" in problem.message
    assert problem.help is not None
    line = re.search(r"`(map_from_world = [^`]+)`", problem.help)
    assert line is not None and line.group(1) == map_from_world_line(up)
    fixed = load_world_file(_world(tmp_path / "fixed", up, line.group(1).split(" = ")[1]))
    assert map_plane_problem(fixed, "x") is None
    require_map_plane(fixed, "x")  # does not raise


def test_a_given_transform_that_misses_z_is_named(tmp_path: Path) -> None:
    # No map, so loading accepts a transform that keeps y up; the 2-D outputs cannot.
    world = load_world_file(_world(tmp_path, "y", "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1.0]]"))
    with pytest.raises(DiagnosticError) as caught:
        require_map_plane(world, "the route graph export")
    (problem,) = caught.value.diagnostics
    assert problem.primary is not None and problem.primary.span.line == 4  # map_from_world
    assert "takes the up axis `y` to (0, 1, 0), not to +z" in problem.message
