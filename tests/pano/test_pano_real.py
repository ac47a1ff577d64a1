"""Smoke tests on a real equirectangular photo (../shared/datasets/panoramas, skipped when absent):
looking around it gives the asked sizes, the seam is seamless, and a world whose keyframes are
panoramas supports every command."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest
from pano_rigs import POSEGRAPH

from navlang import cli
from navlang.pano.view import sample_panorama, view_directions


@pytest.fixture
def photo(datasets: Path) -> Path:
    path = datasets / "panoramas" / "pannellum" / "examplepano.jpg"
    if not path.is_file():
        pytest.skip("the pannellum example panorama is not present")
    return path


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str]:
    try:
        code = cli.main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    return code, capsys.readouterr().err


@pytest.fixture(autouse=True)
def only_ours(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cli, "COMMANDS", ("pano", "landmark"))


@pytest.fixture
def pano_world(tmp_path: Path, photo: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    world = tmp_path / "w"
    (world / "keyframes").mkdir(parents=True)
    (world / "keyframes" / "0.jpg").symlink_to(photo)  # never copied into the project
    (world / "poses.g2o").write_text(POSEGRAPH, encoding="utf-8")
    (world / "landmarks.yaml").write_text("landmarks:\n", encoding="utf-8")
    (world / "world.toml").write_text(
        '[world]\nposegraph = "poses.g2o"\nlandmarks = "landmarks.yaml"\n'
        'keyframes = "keyframes"\nkeyframes_are_panoramas = true\n',
        encoding="utf-8",
    )
    monkeypatch.chdir(world)
    return world


@pytest.mark.parametrize(
    ("yaw", "pitch", "fov", "size"),
    [
        (0, 0, 90, "320x200"),
        (-90, 0, 60, "200x200"),
        (180, 90, 120, "64x48"),
        (33, -90, 10, "17x9"),
    ],
)
def test_pano_view_of_a_real_panorama(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    photo: Path,
    yaw: int,
    pitch: int,
    fov: int,
    size: str,
) -> None:
    out = tmp_path / "view.png"
    code, err = run(
        capsys,
        "pano",
        "view",
        "--pano",
        str(photo),
        "--yaw",
        str(yaw),
        "--pitch",
        str(pitch),
        "--fov",
        str(fov),
        "--size",
        size,
        "-o",
        str(out),
    )
    assert code == 0, err
    width, height = (int(v) for v in size.split("x"))
    image = cv2.imread(str(out))
    assert image.shape == (height, width, 3) and image.std() > 1.0


def test_the_seam_is_seamless(photo: Path) -> None:
    pano = cv2.imread(str(photo))
    rolled = np.roll(pano, pano.shape[1] // 2, axis=1)  # u -> u + 0.5
    at_seam = sample_panorama(pano, view_directions(-90.0, 0.0, 40.0, 200, 120))
    in_middle = sample_panorama(rolled, view_directions(90.0, 0.0, 40.0, 200, 120))
    assert np.abs(at_seam.astype(int) - in_middle.astype(int)).max() <= 1


def test_world_of_panorama_keyframes(capsys: pytest.CaptureFixture[str], pano_world: Path) -> None:
    code, err = run(capsys, "pano", "view", "--keyframe", "0", "--size", "160x100", "-o", "v.png")
    assert code == 0, err
    assert cv2.imread("v.png").shape == (100, 160, 3)
    code, err = run(capsys, "pano", "build", "--keyframe", "0", "--width", "512", "-o", "p.png")
    assert code == 0, err
    assert cv2.imread("p.png").shape == (256, 512, 3)
    # A box across the seam: 0.05 of 4096 columns on each side.
    code, err = run(
        capsys, "landmark", "add", "seam", "--keyframe", "0", "--pano-box", "0.95,0.25,0.05,0.5"
    )
    assert code == 0, err
    text = (pano_world / "landmarks.yaml").read_text(encoding="utf-8")
    assert "seam:\n    keyframe: 0\n    bbox: [3891, 512, 410, 512]\n" in text
    thumb = cv2.imread("thumbnails/seam.png")
    photo = cv2.imread("keyframes/0.jpg")
    assert thumb.shape == (512, 410, 3)
    assert np.array_equal(thumb[:, :205], photo[512:1024, 3891:])
    assert np.array_equal(thumb[:, 205:], photo[512:1024, :205])
    code, err = run(
        capsys, "landmark", "add", "x", "--keyframe", "0", "--camera", "0", "--box", "1,1,4,4"
    )
    assert code == 2 and "--pano-box" in err
    code, err = run(capsys, "landmark", "show", "seam", "--width", "512", "-o", "s.png")
    assert code == 0, err
    shown, plain = cv2.imread("s.png").astype(int), cv2.imread("p.png").astype(int)
    changed = np.abs(shown - plain).max(axis=2) > 20
    assert changed[100:120, :20].all() and changed[100:120, -20:].all()  # both sides of the seam
    assert not changed[100:120, 100:400].any()
