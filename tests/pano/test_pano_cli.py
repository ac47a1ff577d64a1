"""`navlang pano` and `navlang landmark` end to end on a synthetic world written here."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import cv2
import numpy as np
import pytest
from pano_rigs import LANDMARKS, pano_box_of, ring, texture, write_world

from navlang import cli
from navlang.pano.show import camera_region
from navlang.world.rig import load_rig

RIG = ring(4, fov=100)


class Run:
    def __init__(self, capsys: pytest.CaptureFixture[str]) -> None:
        self.capsys = capsys

    def __call__(self, *argv: str) -> tuple[int, str, str]:
        try:
            code = cli.main(list(argv))
        except SystemExit as exc:  # argparse rejects the command line
            code = int(exc.code or 0)
        out, err = self.capsys.readouterr()
        return code, out, err


@pytest.fixture
def navlang(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> Run:
    # Only the commands under test, so these tests do not depend on the other subcommands.
    monkeypatch.setattr(cli, "COMMANDS", ("pano", "landmark"))
    return Run(capsys)


@pytest.fixture
def world(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    write_world(tmp_path / "w", RIG)
    monkeypatch.chdir(tmp_path / "w")
    return tmp_path / "w"


def read(path: Path) -> np.ndarray:
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    assert image is not None, path
    return image


def test_pano_build_size_and_camera_zero_at_u_quarter(navlang: Run, world: Path) -> None:
    code, _, err = navlang("pano", "build", "--keyframe", "0", "--width", "512", "-o", "p.png")
    assert code == 0, err
    pano = read(world / "p.png")
    assert pano.shape == (256, 512, 3)
    centre = texture(RIG.cameras[0], 0)[100, 160]
    assert np.abs(pano[128, 128].astype(int) - centre).max() <= 2  # u = 0.25, v = 0.5
    right = texture(RIG.cameras[1], 1)[100, 160]
    assert np.abs(pano[128, 256].astype(int) - right).max() <= 2  # u = 0.5: camera 1 (+x)
    assert (pano[0] == 0).all()  # the zenith is seen by no camera: black


def test_pano_build_blend_and_jpeg(navlang: Run, world: Path) -> None:
    code, _, err = navlang(
        "pano", "build", "--keyframe", "1", "--width", "256", "--blend", "-o", "p.jpg"
    )
    assert code == 0, err
    assert read(world / "p.jpg").shape == (128, 256, 3)


def test_pano_view_sizes_from_rig_and_from_panorama(navlang: Run, world: Path) -> None:
    args = ("--yaw", "90", "--pitch", "0", "--fov", "60", "--size", "200x120")
    code, _, err = navlang("pano", "view", "--keyframe", "0", *args, "-o", "v.png")
    assert code == 0, err
    view = read(world / "v.png")
    assert view.shape == (120, 200, 3)
    right = texture(RIG.cameras[1], 1)
    assert np.abs(view[60, 100].astype(int) - right[100, 160]).max() <= 2
    navlang("pano", "build", "--keyframe", "0", "--width", "1024", "-o", "p.png")
    code, _, err = navlang("pano", "view", "--pano", "p.png", *args, "-o", "v2.png")
    assert code == 0, err
    assert read(world / "v2.png").shape == (120, 200, 3)


def test_world_discovery_from_a_subfolder_and_with_world(
    navlang: Run, world: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (world / "deep" / "er").mkdir(parents=True)
    monkeypatch.chdir(world / "deep" / "er")
    assert navlang("pano", "build", "--keyframe", "0", "--width", "64", "-o", "a.png")[0] == 0
    monkeypatch.chdir(tmp_path)
    code, _, err = navlang("pano", "build", "--keyframe", "0", "--width", "64", "-o", "b.png")
    assert code == 2 and "no world.toml" in err
    args = ("--world", "w", "--keyframe", "0", "--width", "64", "-o", "c.png")
    assert navlang("pano", "build", *args)[0] == 0


def test_landmark_add_pano_box_recovers_the_camera_box(navlang: Run, world: Path) -> None:
    known = (120, 40, 70, 90)
    box = pano_box_of(RIG, 1, known)
    text = ",".join(repr(float(x)) for x in (box.u0, box.v0, box.u1, box.v1))
    code, out, err = navlang(
        "landmark", "add", "sign", "--keyframe", "1", "--pano-box", text, "--label", "Exit sign"
    )
    assert code == 0, err
    after = (world / "landmarks.yaml").read_text(encoding="utf-8")
    assert after.startswith(LANDMARKS)  # comments and the other entries kept
    added = after[len(LANDMARKS) :]
    assert added.startswith("  sign: {keyframe: 1, camera: 1, bbox: [")
    bbox = [int(v) for v in added.split("bbox: [")[1].split("]")[0].split(",")]
    assert np.abs(np.array(bbox) - np.array(known)).max() <= 1
    assert "thumbnail: thumbnails/sign.png, label: Exit sign}" in added
    thumb = read(world / "thumbnails" / "sign.png")
    x, y, w, h = bbox
    assert np.array_equal(thumb, texture(RIG.cameras[1], 1 + 10)[y : y + h, x : x + w])
    assert out.startswith(
        "wrote landmarks.yaml and thumbnails/sign.png: `sign` at keyframe 1, camera 1"
    )


def test_landmark_add_camera_box_replace_and_duplicates(navlang: Run, world: Path) -> None:
    before = (world / "landmarks.yaml").read_bytes()
    code, _, err = navlang(
        "landmark", "add", "door", "--keyframe", "0", "--camera", "2", "--box", "1,2,30,40"
    )
    assert code == 1 and "E613" in err and "already exists" in err
    assert (world / "landmarks.yaml").read_bytes() == before
    assert not (world / "thumbnails").exists()
    code, _, err = navlang(
        "landmark",
        "add",
        "door",
        "--keyframe",
        "0",
        "--camera",
        "2",
        "--box",
        "1,2,30,40",
        "--replace",
    )
    assert code == 0, err
    text = (world / "landmarks.yaml").read_text(encoding="utf-8")
    assert '    camera: 2\n    bbox: [1, 2, 30, 40]\n    label: "Front door"\n' in text
    assert read(world / "thumbnails" / "door.png").shape == (40, 30, 3)


def test_landmark_add_clips_a_camera_box_with_a_warning(navlang: Run, world: Path) -> None:
    code, _, err = navlang(
        "landmark", "add", "edge", "--keyframe", "0", "--camera", "0", "--box", "300,180,40,40"
    )
    assert code == 0 and "W610" in err
    assert "bbox: [300, 180, 20, 20]" in (world / "landmarks.yaml").read_text(encoding="utf-8")
    code, _, err = navlang(
        "landmark", "add", "left", "--keyframe", "0", "--camera", "0", "--box=-20,10,100,80"
    )
    assert code == 0 and "W610" in err
    assert "bbox: [0, 10, 80, 80]" in (world / "landmarks.yaml").read_text(encoding="utf-8")


def test_thumbnail_names_are_sanitised(navlang: Run, world: Path) -> None:
    code, _, err = navlang(
        "landmark", "add", "../up stairs", "--keyframe", "0", "--camera", "0", "--box", "0,0,9,9"
    )
    assert code == 0, err
    (made,) = (world / "thumbnails").iterdir()
    assert made.name.startswith("___up_stairs-") and made.suffix == ".png"
    assert not (world.parent / "up stairs.png").exists()


def _untouched(world: Path, before: bytes) -> None:
    assert (world / "landmarks.yaml").read_bytes() == before
    assert not (world / "thumbnails").exists()


@pytest.mark.parametrize(
    ("damage", "code", "words"),
    [
        ("missing", "E602", "no image for camera `cam2`"),
        ("size", "E604", "is 100×50 but the rig says camera `cam2` is 320×200"),
        ("corrupt", "E603", "is corrupt or not an image"),
        ("singular", "E601", "is singular"),
    ],
)
def test_bad_input_is_a_clear_error_and_nothing_is_written(
    navlang: Run, world: Path, damage: str, code: str, words: str
) -> None:
    image = world / "keyframes" / "0" / "cam2.png"
    if damage == "missing":
        image.unlink()
    elif damage == "size":
        cv2.imwrite(str(image), np.zeros((50, 100, 3), np.uint8))
    elif damage == "corrupt":
        image.write_bytes(b"\x89PNG\r\n\x1a\nnot really")
    else:
        rig = world / "rig.yaml"
        text = rig.read_text(encoding="utf-8").splitlines()
        line = next(i for i, t in enumerate(text) if t.strip().startswith("R:") and i > 10)
        text[line] = "    R: [[1, 0, 0], [0, 1, 0], [0, 0, 0]]"
        rig.write_text("\n".join(text) + "\n", encoding="utf-8")
    before = (world / "landmarks.yaml").read_bytes()
    exit_code, _, err = navlang(
        "landmark", "add", "sign", "--keyframe", "0", "--camera", "0", "--box", "1,1,5,5"
    )
    assert exit_code == 1 and code in err and words in err, err
    _untouched(world, before)
    exit_code, _, err = navlang("pano", "build", "--keyframe", "0", "--width", "64", "-o", "p.png")
    assert exit_code == 1 and code in err and not (world / "p.png").exists()
    if damage == "singular":
        assert "rig.yaml:" in err  # file:line


@pytest.mark.parametrize(
    ("box", "exit_code", "words"),
    [
        ("0.1,0.2,1.3,0.4", 2, "outside the panorama"),
        ("0.1,0.4,0.2,0.3", 2, "empty"),
        ("0.1,0.2,0.3", 2, "expected 4 numbers"),
        ("0.30,0.45,0.40,0.55", 1, "spans cameras 0 (`cam0`) and 1 (`cam1`)"),
        ("0.2,0.0,0.3,0.04", 1, "no camera of the rig sees this box"),
    ],
)
def test_bad_boxes(navlang: Run, world: Path, box: str, exit_code: int, words: str) -> None:
    before = (world / "landmarks.yaml").read_bytes()
    code, _, err = navlang("landmark", "add", "x", "--keyframe", "0", f"--pano-box={box}")
    assert code == exit_code and words in err, err
    _untouched(world, before)


def test_bad_camera_boxes(navlang: Run, world: Path) -> None:
    before = (world / "landmarks.yaml").read_bytes()
    for argv, words in [
        (("--camera", "7", "--box", "1,1,5,5"), "not a camera of the rig"),
        (("--camera", "0", "--box", "400,1,5,5"), "outside camera `cam0`'s 320×200 image"),
        (("--box", "1,1,5,5"), "--box needs --camera"),
        (("--camera", "0", "--box", "1,1,0,5"), "positive width"),
    ]:
        code, _, err = navlang("landmark", "add", "x", "--keyframe", "0", *argv)
        assert code == 2 and words in err, err
    _untouched(world, before)


def test_landmark_show_highlights_the_region(navlang: Run, world: Path) -> None:
    assert navlang("pano", "build", "--keyframe", "0", "--width", "512", "-o", "p.png")[0] == 0
    code, _, err = navlang("landmark", "show", "door", "--width", "512", "-o", "door.png")
    assert code == 0, err
    plain, shown = read(world / "p.png").astype(int), read(world / "door.png").astype(int)
    assert shown.shape == plain.shape
    changed = np.abs(shown - plain).max(axis=2) > 20
    region = camera_region(RIG, 0, (10, 10, 40, 60), 512)
    assert region.sum() > 100 and changed[region].mean() > 0.95  # the region is coloured
    near = cv2.dilate(region.astype(np.uint8), np.ones((7, 7), np.uint8)).astype(bool)
    top = int(np.nonzero(region)[0].min())
    assert not changed[top:][~near[top:]].any()  # below the label only the region changed
    assert changed[:top].any()  # the label sits above it
    code, _, err = navlang("landmark", "show", "dor", "-o", "x.png")
    assert code == 1 and "E615" in err and "did you mean `door`?" in err


def test_landmark_list_json_has_exactly_the_keys(navlang: Run, world: Path) -> None:
    pytest.importorskip("navlang.world.load")
    code, out, err = navlang("landmark", "list", "--format", "json")
    assert code == 0, err
    rows = json.loads(out)
    assert [r["name"] for r in rows] == ["door", "pillar"]
    for row in rows:
        assert list(row) == [
            "name",
            "label",
            "keyframe",
            "camera",
            "bbox",
            "node",
            "component",
            "seen_from",
        ]
        assert row["seen_from"] == []
    assert rows[0]["bbox"] == [10, 10, 40, 60] and rows[0]["label"] == "Front door"
    assert rows[0]["node"] == 0 and rows[1]["node"] == 1
    code, out, _ = navlang("landmark", "list")
    assert code == 0 and out.splitlines()[0].split() == list(rows[0])


def test_rig_written_by_the_test_helper_is_valid(world: Path) -> None:
    assert len(load_rig(world / "rig.yaml").cameras) == 4


def test_landmark_add_needs_a_pose_graph_keyframe(navlang: Run, world: Path) -> None:
    shutil.copytree(world / "keyframes" / "0", world / "keyframes" / "7")
    before = (world / "landmarks.yaml").read_bytes()
    code, _, err = navlang(
        "landmark", "add", "x", "--keyframe", "7", "--camera", "0", "--box", "1,1,5,5"
    )
    assert code == 1 and "E617" in err and "keyframe 7 is not a vertex" in err
    _untouched(world, before)


def test_landmark_add_refuses_a_broken_landmark_file(navlang: Run, world: Path) -> None:
    (world / "landmarks.yaml").write_text(LANDMARKS + "  door: {keyframe: 2}\n", encoding="utf-8")
    before = (world / "landmarks.yaml").read_bytes()
    code, _, err = navlang(
        "landmark", "add", "x", "--keyframe", "0", "--camera", "0", "--box", "1,1,5,5"
    )
    assert code == 1 and "landmarks.yaml:" in err and "door" in err, err
    _untouched(world, before)


def test_outputs_are_byte_identical_across_runs(navlang: Run, world: Path) -> None:
    for name in ("a.png", "b.png"):
        assert (
            navlang("pano", "build", "--keyframe", "0", "--width", "256", "--blend", "-o", name)[0]
            == 0
        )
    assert (world / "a.png").read_bytes() == (world / "b.png").read_bytes()
    for name in ("a.png", "b.png"):
        assert navlang("landmark", "show", "door", "--width", "256", "-o", name)[0] == 0
    assert (world / "a.png").read_bytes() == (world / "b.png").read_bytes()
