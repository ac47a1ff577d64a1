"""The second round of `landmark find` (navlang.pano.expand): a view too oblique for the
declared crop is found through a sighting between the two, in a world whose truth is known by
construction (the poster of test_landmark_find, pasted through known affine maps)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest
from pano_rigs import ring, write_world
from test_landmark_find import POSTER, background, poster, true_box

from navlang.pano import boxes, expand
from navlang.pano.expand import Candidate, choose_seeds, restrict
from navlang.pano.features import IMAGE_FEATURES, IMAGE_SCALE, describe
from navlang.pano.recognise import find, make_crop, sighting_crop
from navlang.pano.search import search
from navlang.world.ambiguity import overlap
from navlang.world.landmarks import read_landmark_file
from navlang.world.load import load_world_file

RIG = ring(2, fov=90, width=640, height=400)
SIZE = (640, 400)


def squeezed(tilt: float) -> np.ndarray:
    """The poster 1.6 times its size, squeezed by `tilt` along the direction 30° below the
    horizontal (a view from the side and below), centred in the image. Up to a tilt of 2
    SIFT's own invariance carries it; the crop's squeezed copies are along the image axes."""
    a = np.deg2rad(30.0)
    turn = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    linear = turn @ np.diag([1.0 / tilt, 1.0]) @ turn.T * 1.6
    shift = np.array([320.0, 200.0]) - linear @ (np.array(POSTER) / 2 - 0.5)
    return np.vstack([np.hstack([linear, shift[:, None]]), [0.0, 0.0, 1.0]])


DECLARED = np.array([[1.0, 0, 60], [0, 1.0, 70], [0, 0, 1]])
# keyframe -> the poster's map into its camera 0 image: declared, a little oblique, very.
PLACED = {0: DECLARED, 1: squeezed(1.3), 2: squeezed(2.0)}
LANDMARKS = "landmarks:\n  poster: {keyframe: 0, camera: 0, bbox: [60, 70, 160, 120]}\n"
POSES = """VERTEX_SE2 0 0 0 0
VERTEX_SE2 1 2 0 0
VERTEX_SE2 2 4 0 0
EDGE_SE2 0 1 2 0 0 1 0 0 1 0 1
EDGE_SE2 1 2 2 0 0 1 0 0 1 0 1
"""


def image(keyframe: int, camera: int) -> np.ndarray:
    out = background(20 + 10 * keyframe + camera)
    if camera == 0:
        homography = PLACED[keyframe]
        warped = cv2.warpPerspective(poster(), homography, SIZE, flags=cv2.INTER_LINEAR)
        mask = cv2.warpPerspective(np.full(POSTER[::-1], 255, np.uint8), homography, SIZE)
        out[mask > 127] = warped[mask > 127]
    return out


@pytest.fixture
def world(tmp_path: Path) -> Path:
    folder = tmp_path / "w"
    write_world(folder, RIG, keyframes=())
    (folder / "poses.g2o").write_text(POSES, encoding="utf-8")
    (folder / "landmarks.yaml").write_text(LANDMARKS, encoding="utf-8")
    for keyframe in PLACED:
        (folder / "keyframes" / str(keyframe)).mkdir(parents=True)
        for index, camera in enumerate(RIG.cameras):
            path = folder / "keyframes" / str(keyframe) / f"{camera.name}.png"
            cv2.imwrite(str(path), image(keyframe, index))
    return folder


def sightings(world: Path) -> dict[tuple[int, int | None], tuple[int, int, int, int]]:
    loaded = load_world_file(world / "world.toml")
    spans = read_landmark_file(world / "landmarks.yaml").spans
    found = search(loaded, ["poster"], spans, None).sightings["poster"]
    return {(s.keyframe, s.camera): s.bbox for s in found}


def test_a_view_too_oblique_for_the_crop_is_found_through_a_nearer_sighting(
    world: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    found = sightings(world)
    assert sorted(found) == [(0, 0), (1, 0), (2, 0)]
    for keyframe, homography in PLACED.items():
        assert overlap(found[(keyframe, 0)], true_box(homography)) >= 0.8
    loaded = load_world_file(world / "world.toml")
    result = search(loaded, ["poster"], {}, None).sightings["poster"]
    assert [s.via for s in result] == [None, None, (1, 0)]  # the far view through keyframe 1
    monkeypatch.setattr(expand, "SEEDS", 0)
    assert sorted(sightings(world)) == [(0, 0), (1, 0)], "the first round alone misses it"


def test_a_search_from_a_seed_sees_the_same_in_the_restricted_features() -> None:
    """The first round keeps only the keypoints of the crops' colours for the second."""
    declared = make_crop(poster())
    middle = image(1, 0)
    match = find(declared, describe(middle, IMAGE_SCALE, IMAGE_FEATURES))
    assert match is not None
    seed = sighting_crop(boxes.crop(middle, match.bbox), declared)
    assert set(np.unique(seed.features.colours)) <= set(declared.near)
    far = image(2, 0)
    # A blue sticker away from the poster: keypoints of a colour no crop of it can match.
    blocks = np.random.default_rng(3).integers(80, 255, size=(10, 15)).astype(np.uint8)
    far[:100, 480:630, 0] = cv2.resize(blocks, (150, 100), interpolation=cv2.INTER_NEAREST)
    far[:100, 480:630, 1:] = 0
    whole = describe(far, IMAGE_SCALE, IMAGE_FEATURES)
    part = restrict(whole, declared.near)
    assert part.points.shape[0] < len(whole) and part.descriptors.dtype == np.uint8
    assert find(seed, part.features()) == find(seed, whole) is not None


POSITION = {k: np.array([float(k), 0.0, 0.0]) for k in range(8)}
SIZES = {(k, 0): (640, 400) for k in range(8)}


def candidate(
    keyframe: int, inliers: int = 30, box: tuple[int, ...] = (10, 10, 50, 50)
) -> Candidate:
    x, y, w, h = box
    return Candidate(keyframe, 0, (x, y, w, h), inliers)


def test_seeds_are_sound_sightings_far_from_the_declaration_and_each_other() -> None:
    found = [
        candidate(1),
        candidate(3),
        candidate(7, inliers=expand.SEED_INLIERS - 1),  # furthest, but doubtful
        candidate(6, box=(600, 10, 40, 50)),  # touches the right edge
        candidate(5),
        candidate(4, inliers=90),
    ]
    seeds = choose_seeds(found, 0, POSITION, SIZES)
    assert [s.keyframe for s in seeds] == [5, 3][: expand.SEEDS]


def test_no_seed_next_to_the_declaration_and_ties_go_to_more_inliers() -> None:
    near = [candidate(0, inliers=90)]
    assert choose_seeds(near, 0, POSITION, SIZES) == []
    tied = [candidate(2, inliers=20), Candidate(2, 1, (10, 10, 50, 50), 40)]
    sizes = {**SIZES, (2, 1): (640, 400)}
    assert choose_seeds(tied, 0, POSITION, sizes)[0].camera == 1


def test_the_command_says_which_sighting_found_one(
    world: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    from navlang import cli

    monkeypatch.chdir(world)
    monkeypatch.setenv("NAVLANG_CACHE_DIR", "")
    assert cli.main(["landmark", "find", "poster", "--format", "json"]) == 0
    [entry] = json.loads(capsys.readouterr().out)
    assert [s["via"] for s in entry["sightings"]] == [None, None, {"keyframe": 1, "camera": 0}]
    assert cli.main(["landmark", "find", "poster"]) == 0
    assert capsys.readouterr().out.count("(via keyframe 1 camera 0)") == 1
