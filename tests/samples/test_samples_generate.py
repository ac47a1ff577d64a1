"""The world generator: determinism, the shipped worlds are current, and what it generates is
physically consistent (keyposes in free space, honest noise, loop closures)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from navlang.samples.drive import ODOMETRY_SIGMA, drive, g2o_text, relative
from navlang.samples.generate import PLANS, generate
from tests.conftest import ROOT

PROGRAMS = ROOT / "programs"
KINDS = ("office", "garage")
ROBOT_RADIUS = 0.2


def shipped_seed(kind: str) -> int:
    text = (PROGRAMS / kind / "world.toml").read_text(encoding="utf-8")
    found = re.search(r"--seed (\d+)", text)
    assert found, f"programs/{kind}/world.toml does not record its seed"
    return int(found.group(1))


def test_same_seed_gives_identical_bytes() -> None:
    first = generate("office", 7, keyframes=[3], landmark_keyframes=False)
    second = generate("office", 7, keyframes=[3], landmark_keyframes=False)
    assert sorted(first) == sorted(second)
    for name in first:
        assert first[name] == second[name], name
    other = g2o_text(drive(PLANS["office"](), np.random.default_rng(8)))
    assert other.encode() != first["posegraph.g2o"], "the seed matters"


def test_shipped_garage_equals_a_fresh_generation() -> None:
    """Guards against stale sample data: every generated file in programs/garage is what the
    generator makes today (images checked for one landmark keyframe, to stay fast; the office
    is checked in full through the command line below)."""
    kind = "garage"
    folder = PROGRAMS / kind
    seed = shipped_seed(kind)
    landmarks_text = (folder / "landmarks.yaml").read_text(encoding="utf-8")
    keyframes = sorted({int(k) for k in re.findall(r"keyframe: (\d+)", landmarks_text)})
    fresh = generate(kind, seed, keyframes=keyframes[:1], landmark_keyframes=False)
    for name, data in fresh.items():
        assert (folder / name).read_bytes() == data, f"programs/{kind}/{name} is stale"
    shipped = sorted(int(p.name) for p in (folder / "keyframes").iterdir())
    assert shipped == keyframes, "shipped keyframes are exactly those landmarks use"
    for keyframe in keyframes:
        assert len(list((folder / "keyframes" / str(keyframe)).glob("cam*.jpg"))) == 6


def read_map(folder: Path) -> tuple[np.ndarray, float, tuple[float, float]]:
    import cv2

    text = (folder / "map.yaml").read_text(encoding="utf-8")
    resolution = float(re.search(r"resolution: ([0-9.]+)", text).group(1))  # type: ignore[union-attr]
    ox, oy = (float(v) for v in re.search(r"origin: \[([-0-9.]+), ([-0-9.]+)", text).groups())  # type: ignore[union-attr]
    image = cv2.imread(str(folder / "map.pgm"), cv2.IMREAD_UNCHANGED)
    return np.flipud(image), resolution, (ox, oy)


def vertices(folder: Path) -> np.ndarray:
    rows = [
        line.split()[2:4]
        for line in (folder / "posegraph.g2o").read_text(encoding="utf-8").splitlines()
        if line.startswith("VERTEX_SE2")
    ]
    return np.array(rows, dtype=np.float64)


@pytest.mark.parametrize(("kind", "count"), [("office", 45), ("garage", 181)])
def test_keyposes_stay_in_free_space(kind: str, count: int) -> None:
    """Every keypose, and the robot's footprint around it, lies on free map cells."""
    folder = PROGRAMS / kind
    grid, resolution, (ox, oy) = read_map(folder)
    assert resolution == 0.05
    xy = vertices(folder)
    assert xy.shape == (count, 2)
    reach = int(np.ceil(ROBOT_RADIUS / resolution))
    offsets = [
        (dr, dc)
        for dr in range(-reach, reach + 1)
        for dc in range(-reach, reach + 1)
        if dr * dr + dc * dc <= reach * reach
    ]
    cols = np.floor((xy[:, 0] - ox) / resolution).astype(int)
    rows = np.floor((xy[:, 1] - oy) / resolution).astype(int)
    for dr, dc in offsets:
        assert (grid[rows + dr, cols + dc] == 254).all()


def test_map_marks_walls_and_leaves_outside_unknown() -> None:
    grid, resolution, (ox, oy) = read_map(PROGRAMS / "office")

    def cell(x: float, y: float) -> int:
        return int(grid[int((y - oy) / resolution), int((x - ox) / resolution)])

    assert cell(0.9, 5.0) == 0  # the west outer wall
    assert cell(1.2, 8.2) == 0  # the pillar
    assert cell(2.0, 5.0) == 254  # the corridor
    assert cell(0.2, 5.0) == 205  # outside the building


@pytest.mark.parametrize("kind", KINDS)
def test_information_matrices_match_the_noise(kind: str) -> None:
    """Whitened residuals of the measurements against the true poses have unit variance: the
    information matrices are the inverse covariances of the noise actually added."""
    result = drive(PLANS[kind](), np.random.default_rng(11))
    whitened = []
    for edge in result.edges:
        residual = np.array(edge.measurement) - relative(result.truth, edge.i, edge.j)
        residual[2] = (residual[2] + np.pi) % (2 * np.pi) - np.pi
        whitened.append(residual * np.sqrt(np.array(edge.information)))
    variance = float(np.mean(np.square(whitened)))
    assert 0.7 < variance < 1.4
    odometry = [e for e in result.edges if e.j == e.i + 1]
    assert odometry[0].information == tuple(1 / s**2 for s in ODOMETRY_SIGMA)


@pytest.mark.parametrize(("kind", "least"), [("office", 1), ("garage", 5)])
def test_sequential_edges_and_loop_closures(kind: str, least: int) -> None:
    result = drive(PLANS[kind](), np.random.default_rng(1))
    n = result.truth.shape[0]
    pairs = [(e.i, e.j) for e in result.edges]
    assert pairs[: n - 1] == [(k, k + 1) for k in range(n - 1)]
    closures = pairs[n - 1 :]
    assert len(closures) >= least
    for i, j in closures:
        assert j - i >= 10
        assert np.hypot(*(result.truth[i, :2] - result.truth[j, :2])) <= 1.05
    spacing = np.hypot(*np.diff(result.truth[:, :2], axis=0).T)
    assert spacing.min() > 0.9 and spacing.max() < 1.1


def test_cli_regenerates_the_shipped_office(tmp_path: Path) -> None:
    """`navlang world generate` with the recorded seed writes exactly the shipped files, all
    keyframe images included."""
    from navlang.cli import main

    target = tmp_path / "office"
    assert (
        main(["world", "generate", "office", str(target), "--seed", str(shipped_seed("office"))])
        == 0
    )
    written = sorted(p.relative_to(target) for p in target.rglob("*") if p.is_file())
    assert len(written) == 6 + 5 * 6
    for name in written:
        assert (target / name).read_bytes() == (PROGRAMS / "office" / name).read_bytes(), name


@pytest.mark.parametrize("keyframes", ["abc", "3,x", "999"])
def test_cli_rejects_bad_keyframes(
    tmp_path: Path, keyframes: str, capsys: pytest.CaptureFixture[str]
) -> None:
    from navlang.cli import main

    assert main(["world", "generate", "office", str(tmp_path / "w"), "--keyframes", keyframes]) == 2
    assert "keypose" in capsys.readouterr().err
    assert not (tmp_path / "w").exists()


def test_cli_rejects_a_negative_seed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from navlang.cli import main

    assert main(["world", "generate", "garage", str(tmp_path / "w"), "--seed", "-3"]) == 2
    assert "--seed" in capsys.readouterr().err
