"""The shipped sample worlds: every landmark's crop shows its object (by the object's colour in
the rendered keyframe), its box survives the trip through the panorama, and the panorama tools
run on them."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest
from pano_rigs import pano_box_of

from navlang import cli
from navlang.pano.boxes import map_box
from navlang.samples.raycast import MATERIALS
from navlang.world.landmarks import read_landmark_file
from navlang.world.rig import load_rig

ROOT = Path(__file__).resolve().parents[2]
WORLDS = [ROOT / "programs" / "office", ROOT / "programs" / "garage"]
CASES = [
    (world, name)
    for world in WORLDS
    if (world / "landmarks.yaml").is_file()
    for name in read_landmark_file(world / "landmarks.yaml").names
]


def object_pixels(image: np.ndarray, name: str) -> np.ndarray:
    """Pixels whose colour points the way the object's material colours do (shading and JPEG
    change brightness, not direction), and which are saturated: structure is grey."""
    material = MATERIALS[name]
    pixels = image.astype(np.float64)
    norm = np.linalg.norm(pixels, axis=2) + 1e-9
    saturated = (pixels.max(axis=2) - pixels.min(axis=2)) > 40
    close = np.zeros(image.shape[:2], dtype=bool)
    for colour in (material.colour, material.alternate):
        c = np.array(colour, dtype=np.float64)
        cosine = (pixels @ c) / (norm * np.linalg.norm(c))
        close |= cosine > 0.985
    return close & saturated


@pytest.mark.parametrize(("world", "name"), CASES, ids=[f"{w.name}-{n}" for w, n in CASES])
def test_crop_of_every_shipped_landmark_contains_its_object(world: Path, name: str) -> None:
    entry = read_landmark_file(world / "landmarks.yaml").entries[name]
    assert entry.keyframe is not None and entry.camera is not None and entry.bbox is not None
    rig = load_rig(world / "rig.yaml")
    folder = world / "keyframes" / str(entry.keyframe)
    (path,) = [p for p in folder.iterdir() if p.stem == rig.cameras[entry.camera].name]
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    x, y, w, h = (int(v) for v in entry.bbox)
    found = object_pixels(image, name)
    inside = np.zeros_like(found)
    inside[y : y + h, x : x + w] = True
    assert found[inside].mean() > 0.5, "the crop is mostly not the object"
    # JPEG ringing may put a few look-alike pixels just outside; the object is inside.
    assert found[inside].sum() / found.sum() > 0.99, "the object reaches outside its crop"


@pytest.mark.parametrize(("world", "name"), CASES, ids=[f"{w.name}-{n}" for w, n in CASES])
def test_pano_box_of_every_shipped_landmark_recovers_its_box(world: Path, name: str) -> None:
    entry = read_landmark_file(world / "landmarks.yaml").entries[name]
    assert entry.camera is not None and entry.bbox is not None
    rig = load_rig(world / "rig.yaml")
    known = tuple(int(v) for v in entry.bbox)
    found, warnings = map_box(rig, pano_box_of(rig, entry.camera, known))  # type: ignore[arg-type]
    assert found.camera == entry.camera and not warnings
    assert np.abs(np.array(found.bbox) - np.array(known)).max() <= 1


@pytest.mark.parametrize("world", [w for w in WORLDS if (w / "world.toml").is_file()])
def test_panorama_tools_run_on_the_sample_world(
    world: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(cli, "COMMANDS", ("pano", "landmark"))
    monkeypatch.chdir(world)
    first = read_landmark_file(world / "landmarks.yaml").names[0]
    keyframe = str(read_landmark_file(world / "landmarks.yaml").entries[first].keyframe)
    out = tmp_path / "view.png"
    assert (
        cli.main(["pano", "view", "--keyframe", keyframe, "--size", "96x60", "-o", str(out)]) == 0
    )
    assert cv2.imread(str(out)).shape == (60, 96, 3)
    out = tmp_path / "show.png"
    assert cli.main(["landmark", "show", first, "--width", "256", "-o", str(out)]) == 0
    assert cv2.imread(str(out)).shape == (128, 256, 3)
    capsys.readouterr()
