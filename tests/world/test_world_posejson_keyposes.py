"""navlang JSON keyposes given by `position` (with an optional `yaw` or `quaternion`) instead
of the world-to-camera `R`, `t`: hand-written pose graphs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from navlang.diagnostics import DiagnosticError
from navlang.world.posegraph import read_posegraph


def read(tmp_path: Path, keyposes: list[dict], edges: list | None = None):
    path = tmp_path / "pg.json"
    data: dict = {"keyposes": keyposes}
    if edges is not None:
        data["edges"] = edges
    path.write_text(json.dumps(data, indent=1))
    return read_posegraph(path)


def problems(tmp_path: Path, keyposes: list[dict]) -> list[tuple[str, str]]:
    with pytest.raises(DiagnosticError) as caught:
        read(tmp_path, keyposes)
    return [(d.code, d.message) for d in caught.value.diagnostics]


def test_positions_mix_with_r_and_t(tmp_path: Path) -> None:
    turned = [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    graph = read(
        tmp_path,
        [
            {"id": 4, "position": [1.5, -2]},
            {"id": 7, "position": [3, 4, 0.5], "yaw": 0.3},
            {"id": 9, "position": [0, 1], "quaternion": [0, 0, 0.7071068, 0.7071068]},
            {"id": 2, "R": turned, "t": [1.0, 2.0, 3.0]},
        ],
        [[4, 7], [7, 9], [9, 2]],
    )
    assert graph.ids.tolist() == [4, 7, 9, 2]
    expected_last = -np.array(turned).T @ np.array([1.0, 2.0, 3.0])
    assert np.allclose(graph.positions[:3], [[1.5, -2, 0], [3, 4, 0.5], [0, 1, 0]])
    assert np.allclose(graph.positions[3], expected_last)
    assert graph.edges.tolist() == [[4, 7], [7, 9], [9, 2]]


@pytest.mark.parametrize(
    ("keypose", "code", "message"),
    [
        ({"position": [1]}, "E317", "`position` of keypose `0` must be a list of 2 or 3 numbers"),
        ({"position": [1, "a"]}, "E317", "`position` of keypose `0` must be a list of 2 or 3"),
        ({"position": [1, 2], "yaw": "north"}, "E317", "`yaw` of keypose `0` must be a number"),
        ({"position": [1, 2], "yaw": 1, "quaternion": [0, 0, 0, 1]}, "E317", "both `yaw` and"),
        ({"position": [1, 2], "quaternion": [0, 0, 1]}, "E317", "`quaternion` of keypose `0`"),
        ({"position": [1, 2], "quaternion": [0, 0, 0, 2]}, "E315", "quaternion of length 2"),
        ({"position": [1, 2], "t": [0, 0, 0]}, "E317", "gives both `position` and `t`"),
    ],
)
def test_bad_keyposes(tmp_path: Path, keypose: dict, code: str, message: str) -> None:
    found = problems(tmp_path, [{"id": 0, **keypose}])
    assert len(found) == 1 and found[0][0] == code and message in found[0][1], found


def test_non_finite_position(tmp_path: Path) -> None:
    path = tmp_path / "pg.json"
    path.write_text('{"keyposes": [{"id": 0, "position": [1, NaN]}]}')
    with pytest.raises(DiagnosticError) as caught:
        read_posegraph(path)
    assert [d.code for d in caught.value.diagnostics] == ["E312"]
