"""What the panorama tools say: one line naming the file each one wrote, and one E602 naming
every camera whose image of a keyframe is missing."""

from __future__ import annotations

from pathlib import Path

import pytest
from pano_rigs import ring, write_world

from navlang import cli

RIG = ring(4, fov=100)


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def world(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    write_world(tmp_path / "w", RIG)
    monkeypatch.chdir(tmp_path / "w")
    return tmp_path / "w"


def test_build_and_view_say_what_they_wrote(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(
        capsys, "pano", "build", "--keyframe", "0", "--width", "256", "-o", "p.png"
    )
    assert code == 0 and out + err == "wrote p.png: keyframe 0, 256×128\n"
    argv = ["pano", "view", "--pano", "p.png", "--yaw", "45", "--size", "64x32", "-o", "v.jpg"]
    code, out, err = run(capsys, *argv)
    assert code == 0
    assert out + err == "wrote v.jpg: p.png, looking 45° right, 0° up, 90° wide, 64×32\n"
    assert (world / "v.jpg").exists()


def test_missing_images_are_one_diagnostic(world: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for name in ("cam1", "cam3"):
        (world / "keyframes" / "0" / f"{name}.png").unlink()
    code, _, err = run(capsys, "pano", "build", "--keyframe", "0", "-o", "p.png")
    assert code == 1
    assert err.count("error[E602]") == 1
    assert "keyframe 0 has no image for cameras `cam1`, `cam3`" in err


def test_a_keyframe_without_images(world: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "pano", "build", "--keyframe", "2", "-o", "p.png")
    assert code == 1 and err.count("error[E602]") == 1
    assert "keyframe 2 has no camera image (`cam0`, `cam1`, `cam2`, `cam3`)" in err
    assert not (world / "p.png").exists()


@pytest.mark.parametrize(
    ("option", "value", "said"),
    [
        ("--yaw", "nan", "--yaw nan: the yaw must be a finite number of degrees"),
        ("--fov", "180", "--fov 180: the field of view must lie between 0 and 180 degrees"),
        ("--fov", "0", "--fov 0: the field of view must lie between 0 and 180 degrees"),
    ],
)
def test_a_bad_view_names_the_option_that_is_wrong(
    world: Path, capsys: pytest.CaptureFixture[str], option: str, value: str, said: str
) -> None:
    argv = ["pano", "view", "--keyframe", "0", option, value, "-o", "v.jpg"]
    code, out, err = run(capsys, *argv)
    assert (code, out, err) == (2, "", f"navlang: error: {said}\n")
    assert not (world / "v.jpg").exists()
