"""`rig.yaml`: a valid file loads; every kind of mistake is an error at its line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pano_rigs import rig_yaml, ring

from navlang.diagnostics import DiagnosticError
from navlang.world.rig import load_rig, parse_rig

GOOD = """# two cameras
sphere_radius: 6
cameras:
  - name: front
    width: 960
    height: 600
    K: [500, 500, 479.5, 299.5]
    R: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    t: [0, 0, 0]
  - name: right
    width: 960
    height: 600
    K: [500, 500, 479.5, 299.5]
    dist: [-0.1, 0.01, 0, 0, 0]
    R: [[0, 0, -1], [0, 1, 0], [1, 0, 0]]
    t: [0.05, 0, 0]
"""


def problems(text: str) -> list[tuple[str, int, str]]:
    with pytest.raises(DiagnosticError) as caught:
        parse_rig(text, "rig.yaml", Path("rig.yaml"))
    return [
        (d.code, d.primary.span.line if d.primary else 0, d.message)
        for d in caught.value.diagnostics
    ]


def test_good_rig_loads() -> None:
    rig = parse_rig(GOOD, "rig.yaml", Path("rig.yaml"))
    assert [c.name for c in rig.cameras] == ["front", "right"]
    assert rig.sphere_radius == 6.0
    right = rig.cameras[1]
    assert right.K == (500.0, 500.0, 479.5, 299.5)
    assert right.dist == (-0.1, 0.01, 0.0, 0.0, 0.0)
    assert np.allclose(right.R @ [1, 0, 0], [0, 0, 1]) and right.line == 10


def test_synthetic_rig_round_trips_through_yaml(tmp_path: Path) -> None:
    rig = ring(6, fov=80, offset=0.1)
    path = tmp_path / "rig.yaml"
    path.write_text(rig_yaml(rig), encoding="utf-8")
    loaded = load_rig(path)
    for a, b in zip(loaded.cameras, rig.cameras, strict=True):
        assert np.allclose(a.R, b.R) and np.allclose(a.t, b.t) and pytest.approx(b.K) == a.K


@pytest.mark.parametrize(
    ("old", "new", "line", "words"),
    [
        (
            "[[0, 0, -1], [0, 1, 0], [1, 0, 0]]",
            "[[0, 0, -1], [0, 1, 0], [0, 0, -1]]",
            15,
            "singular",
        ),
        (
            "[[0, 0, -1], [0, 1, 0], [1, 0, 0]]",
            "[[0, 0, -1], [0, 1, 0], [1, 0, 0.5]]",
            15,
            "not a rotation",
        ),
        (
            "[[0, 0, -1], [0, 1, 0], [1, 0, 0]]",
            "[[0, 0, 1], [0, 1, 0], [1, 0, 0]]",
            15,
            "reflection",
        ),
        ("[[0, 0, -1], [0, 1, 0], [1, 0, 0]]", "[[0, 0, -1], [0, 1, 0]]", 15, "3×3"),
        ("dist: [-0.1, 0.01, 0, 0, 0]", "dist: [-0.1, 0.01, 0]", 14, "4, 5 or 8"),
        (
            "K: [500, 500, 479.5, 299.5]\n    dist",
            "K: [-500, 500, 479.5, 299.5]\n    dist",
            13,
            "positive",
        ),
        (
            "K: [500, 500, 479.5, 299.5]\n    dist",
            "K: [500, 500, 479.5]\n    dist",
            13,
            "4 numbers",
        ),
        (
            "    width: 960\n    height: 600\n    K: [500, 500, 479.5, 299.5]\n    dist",
            "    width: 0\n    height: 600\n    K: [500, 500, 479.5, 299.5]\n    dist",
            11,
            "positive integer",
        ),
        ("t: [0.05, 0, 0]", "t: [0.05, .nan, 0]", 16, "finite"),
        ("t: [0.05, 0, 0]", "t: [9, 0, 0]", 10, "sphere"),
        ("name: right", "name: front", 10, "two cameras are named `front`"),
        ("name: right", "name: a/b", 10, "file name"),
        ("    dist:", "    distortion:", 14, "unknown key `distortion`"),
        ("sphere_radius: 6", "sphere_radius: -1", 2, "sphere_radius"),
        ("sphere_radius: 6", "sphere_radius: 6\nrigs: 2", 3, "unknown key `rigs`"),
        (
            "    t: [0, 0, 0]\n  - name: right",
            "    t: [0, 0.1, 0]\n  - name: right",
            4,
            "reference camera",
        ),
        ("t: [0.05, 0, 0]\n", "t: [0.05, 0, 0]\n  - 7\n", 17, "mapping"),
    ],
)
def test_rig_mistakes(old: str, new: str, line: int, words: str) -> None:
    assert old in GOOD
    found = problems(GOOD.replace(old, new, 1))
    assert any(code == "E601" and at == line and words in message for code, at, message in found), (
        found
    )


def test_a_broken_camera_zero_is_reported_once() -> None:
    found = problems(
        GOOD.replace("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]", "[[1, 0, 0.5], [0, 1, 0], [0, 0, 1]]")
    )
    assert len(found) == 1 and "not a rotation" in found[0][2]


def test_missing_key_and_did_you_mean() -> None:
    found = problems(GOOD.replace("    t: [0.05, 0, 0]\n", "    tt: [0.05, 0, 0]\n"))
    messages = [m for _, _, m in found]
    assert any("has no `t`" in m for m in messages), messages


def test_unknown_key_suggests(tmp_path: Path) -> None:
    with pytest.raises(DiagnosticError) as caught:
        parse_rig(GOOD.replace("    dist:", "    dst:"), "rig.yaml", Path("rig.yaml"))
    assert any(d.help == "did you mean `dist`?" for d in caught.value.diagnostics)


def test_bad_yaml_and_missing_file(tmp_path: Path) -> None:
    found = problems("cameras: [\n")
    assert found[0][0] == "E601" and "not valid YAML" in found[0][2]
    assert problems("cameras: []\n")[0][2] == "`cameras` must be a non-empty list"
    with pytest.raises(DiagnosticError) as caught:
        load_rig(tmp_path / "nope.yaml")
    assert caught.value.diagnostics[0].code == "E600"
