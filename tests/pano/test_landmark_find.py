"""`navlang landmark find`, on a world whose truth is known by construction: a colourful
poster pasted through known homographies into textured grey camera images."""

from __future__ import annotations

import json
import os
from pathlib import Path

import cv2
import numpy as np
import pytest
from pano_rigs import ring, write_world

from navlang import cli
from navlang.pano import feature_cache
from navlang.pano.feature_cache import FeatureCache
from navlang.pano.search import search
from navlang.world.ambiguity import overlap
from navlang.world.landmarks import read_landmark_file
from navlang.world.load import load_world_file

RIG = ring(2, fov=90, width=640, height=400)
POSTER = (160, 120)  # width, height
DECLARED = (40, 50)  # where the poster is in keyframe 0, camera 0
BLANK = [400, 120, 120, 90]  # a flat patch of keyframe 0, camera 1
# (keyframe, camera) -> homography taking poster pixels into that image.
PLACED = {
    (0, 0): np.array([[1, 0, DECLARED[0]], [0, 1, DECLARED[1]], [0, 0, 1]], float),
    (1, 0): np.array([[1.25, 0, 300], [0, 1.25, 80], [0, 0, 1]], float),
    (2, 1): cv2.getPerspectiveTransform(
        np.float32([[-0.5, -0.5], [159.5, -0.5], [159.5, 119.5], [-0.5, 119.5]]),
        np.float32([[200, 90], [330, 110], [330, 230], [200, 250]]),
    ),
    # A look-alike 28 m away from the others (keyframe 3 is at x = 30).
    (3, 0): np.array([[0.9, 0, 380], [0, 0.9, 200], [0, 0, 1]], float),
}
LANDMARKS = """# landmarks of the poster world
landmarks:
  poster:   # the one on the left wall
    keyframe: 0
    camera: 0
    bbox: [40, 50, 160, 120]
  # a patch of bare wall
  wall: {keyframe: 0, camera: 1, bbox: [400, 120, 120, 90]}
  dock: {node: 2}
"""
POSES = """VERTEX_SE2 0 0 0 0
VERTEX_SE2 1 1 0 0
VERTEX_SE2 2 2 0 0
VERTEX_SE2 3 30 0 0
EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1
EDGE_SE2 1 2 1 0 0 1 0 0 1 0 1
EDGE_SE2 2 3 28 0 0 1 0 0 1 0 1
"""


def poster() -> np.ndarray:
    rng = np.random.default_rng(7)
    hues = rng.integers(0, 180, size=(8, 10)).astype(np.uint8)
    hsv = np.dstack([hues, np.full_like(hues, 220), rng.integers(120, 255, (8, 10), np.uint8)])
    blocks = cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)
    image = cv2.resize(blocks, POSTER, interpolation=cv2.INTER_NEAREST).astype(np.int16)
    image += rng.integers(-20, 20, size=image.shape, dtype=np.int16)
    return np.clip(image, 0, 255).astype(np.uint8)


def background(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    grey = rng.integers(60, 200, size=(50, 80)).astype(np.uint8)
    image = cv2.resize(grey, (RIG.cameras[0].width, RIG.cameras[0].height))
    return np.dstack([image] * 3)


def true_box(homography: np.ndarray) -> tuple[int, int, int, int]:
    w, h = POSTER
    corners = np.float32([[-0.5, -0.5], [w - 0.5, -0.5], [w - 0.5, h - 0.5], [-0.5, h - 0.5]])
    mapped = cv2.perspectiveTransform(corners.reshape(-1, 1, 2), homography).reshape(-1, 2)
    x0, y0 = np.floor(mapped.min(axis=0) + 0.5).astype(int)
    x1, y1 = np.floor(mapped.max(axis=0) + 0.5).astype(int)
    return int(x0), int(y0), int(x1 - x0), int(y1 - y0)


def image(keyframe: int, camera: int) -> np.ndarray:
    out = background(10 * keyframe + camera)
    if (keyframe, camera) == (0, 1):
        x, y, w, h = BLANK
        out[y : y + h, x : x + w] = 128
    homography = PLACED.get((keyframe, camera))
    if homography is not None:
        size = (out.shape[1], out.shape[0])
        warped = cv2.warpPerspective(poster(), homography, size, flags=cv2.INTER_LINEAR)
        mask = cv2.warpPerspective(np.full(POSTER[::-1], 255, np.uint8), homography, size)
        out[mask > 127] = warped[mask > 127]
    return out


@pytest.fixture(scope="module")
def shared_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One feature cache for the tests of this module that are not about the cache: their
    images are the same, so each is described once."""
    return tmp_path_factory.mktemp("features")


@pytest.fixture
def world(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, shared_cache: Path) -> Path:
    monkeypatch.setenv("NAVLANG_CACHE_DIR", str(shared_cache))
    folder = tmp_path / "w"
    write_world(folder, RIG, keyframes=())
    (folder / "poses.g2o").write_text(POSES, encoding="utf-8")
    (folder / "landmarks.yaml").write_text(LANDMARKS, encoding="utf-8")
    for keyframe in range(4):
        (folder / "keyframes" / str(keyframe)).mkdir(parents=True)
        for index, camera in enumerate(RIG.cameras):
            path = folder / "keyframes" / str(keyframe) / f"{camera.name}.png"
            cv2.imwrite(str(path), image(keyframe, index))
    monkeypatch.chdir(folder)
    return folder


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    try:
        code = cli.main(["landmark", "find", *argv])
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def test_found_where_placed_with_the_true_box_and_nowhere_else(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(capsys, "poster", "--format", "json")
    assert code == 0, err
    [found] = json.loads(out)
    seen = {(s["keyframe"], s["camera"]): s for s in found["sightings"]}
    assert sorted(seen) == sorted(PLACED)
    for where, homography in PLACED.items():
        assert overlap(seen[where]["bbox"], true_box(homography)) >= 0.85, where
        assert seen[where]["inliers"] >= 10
    assert seen[(0, 0)]["distance"] == 0.0
    assert seen[(3, 0)]["distance"] == 30.0
    # The look-alike at keyframe 3 is far from every other sighting.
    assert "W631" in err and "keyframes 0…2 (3); keyframe 3" in err


def test_a_blank_crop_is_a_warning_not_a_list_of_matches(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(capsys, "wall")
    assert code == 0
    assert "warning[W630]: landmark `wall` has too little texture to be found reliably" in err
    assert "landmarks.yaml:8:3" in err
    # Nothing is left to search for, so no image is read (there are 8).
    assert out.splitlines() == ["wall: not searched (see the warning)"]


def test_an_entry_without_a_box_and_an_unknown_name(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(capsys, "dock")
    assert code == 0 and "W632" in err
    code, _, err = run(capsys, "postr")
    assert code == 1 and "E615" in err and "did you mean `poster`?" in err


def test_save_writes_seen_from_and_keeps_the_comments(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(capsys, "--all", "--save")
    assert code == 0, err
    text = (world / "landmarks.yaml").read_text(encoding="utf-8")
    for comment in ("# landmarks of the poster world", "# the one on the left wall", "# a patch"):
        assert comment in text
    declared = (
        "    bbox: [40, 50, 160, 120]\n    seen_from:\n      - {keyframe: 0, camera: 0, bbox: ["
    )
    assert declared in text
    marks = read_landmark_file(world / "landmarks.yaml").entries
    assert [(s.keyframe, s.camera) for s in marks["poster"].seen_from] == sorted(PLACED)
    # Not searched (too plain, no box): the file says nothing about them.
    assert "seen_from" not in text.split("wall:")[1]


def test_the_output_is_the_same_cold_warm_and_without_cache(
    world: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    outputs = []
    for folder in ("", str(world.parent / "cache"), str(world.parent / "cache")):
        monkeypatch.setenv("NAVLANG_CACHE_DIR", folder)
        code, out, _ = run(capsys, "--all", "--format", "json")
        assert code == 0
        outputs.append(out)
    assert outputs[0] == outputs[1] == outputs[2]
    assert len(list((world.parent / "cache" / feature_cache.FOLDER).glob("*.bin"))) == 8


def test_a_pool_of_processes_finds_the_same_and_fills_the_cache(
    world: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Many missing images are described by worker processes; the sightings, their order,
    the diagnostics (an unreadable image's among them) and the cache entries are those of a
    search in this process."""
    from navlang.pano import image_features

    (world / "keyframes" / "2" / "cam1.png").write_bytes(b"not an image")
    loaded = load_world_file(world / "world.toml")
    spans = read_landmark_file(world / "landmarks.yaml").spans
    alone = search(loaded, ["poster"], spans, FeatureCache(tmp_path / "alone"))
    assert alone.diagnostics, "the broken image is reported"
    monkeypatch.setattr(image_features, "POOL_FROM", 2)
    monkeypatch.setattr(image_features, "_workers", lambda: 2)
    started = []
    real_pool = image_features.ProcessPoolExecutor

    def pool(*args: object) -> object:
        started.append(args)
        return real_pool(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(image_features, "ProcessPoolExecutor", pool)
    cache = FeatureCache(tmp_path / "pooled")
    pooled = search(loaded, ["poster"], spans, cache)
    assert started, "the pool was used"
    assert pooled.sightings == alone.sightings
    assert pooled.diagnostics == alone.diagnostics
    assert (cache.hits, cache.misses) == (0, 8)
    names = sorted(p.name for p in (tmp_path / "pooled").glob("*.bin"))
    assert names == sorted(p.name for p in (tmp_path / "alone").glob("*"))
    assert len(names) == 7


def test_workers_that_die_leave_the_search_to_this_process(
    world: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Every worker exits as it starts (as one killed for memory would): the search still
    describes every image, here, and finds what a search without a pool finds."""
    import functools
    import os

    from navlang.pano import image_features

    loaded = load_world_file(world / "world.toml")
    spans = read_landmark_file(world / "landmarks.yaml").spans
    alone = search(loaded, ["poster"], spans, None)
    monkeypatch.setattr(image_features, "POOL_FROM", 2)
    monkeypatch.setattr(image_features, "_workers", lambda: 2)
    monkeypatch.setattr(image_features, "_one_thread", functools.partial(os._exit, 3))
    cache = FeatureCache(tmp_path / "features")
    assert search(loaded, ["poster"], spans, cache).sightings == alone.sightings
    assert cache.misses == 8 and len(list((tmp_path / "features").glob("*.bin"))) == 8


def test_the_feature_cache_keeps_to_its_size_dropping_the_least_recently_used(
    world: Path, tmp_path: Path
) -> None:
    loaded = load_world_file(world / "world.toml")
    spans = read_landmark_file(world / "landmarks.yaml").spans
    folder = tmp_path / "features"
    search(loaded, ["poster"], spans, FeatureCache(folder))
    entries = sorted(folder.glob("features-*.bin"))
    assert len(entries) == 8
    for age, path in enumerate(entries):  # last used at 0 s, 1 s, ... after the epoch
        os.utime(path, ns=(age * 10**9, age * 10**9))
    keep = [entries[0], entries[6], entries[7]]
    cache = FeatureCache(folder, max_bytes=sum(p.stat().st_size for p in keep))
    # A hit is a use: the oldest entry, read now, becomes the newest.
    assert cache.load(entries[0].name[len("features-") : -len(".bin")]) is not None
    cache.trim()
    assert sorted(folder.glob("features-*.bin")) == keep
    cache = FeatureCache(folder)
    search(loaded, ["poster"], spans, cache)
    assert (cache.hits, cache.misses) == (3, 5)
    assert len(list(folder.glob("features-*.bin"))) == 8


def test_the_cache_misses_a_changed_image_and_survives_a_damaged_entry(
    world: Path, tmp_path: Path
) -> None:
    loaded = load_world_file(world / "world.toml")
    spans = read_landmark_file(world / "landmarks.yaml").spans
    cache = FeatureCache(tmp_path / "features")
    first = search(loaded, ["poster"], spans, cache)
    assert (cache.hits, cache.misses) == (0, 8)
    cache = FeatureCache(tmp_path / "features")
    assert search(loaded, ["poster"], spans, cache).sightings == first.sightings
    assert (cache.hits, cache.misses) == (8, 0)
    # Keyframe 1 no longer shows the poster; one entry is cut short.
    cv2.imwrite(str(world / "keyframes" / "1" / "cam0.png"), background(99))
    entry = sorted((tmp_path / "features").glob("*.bin"))[0]
    entry.write_bytes(entry.read_bytes()[:100])
    cache = FeatureCache(tmp_path / "features")
    again = search(loaded, ["poster"], spans, cache)
    assert (cache.hits, cache.misses) == (6, 2)
    seen = [(s.keyframe, s.camera) for s in again.sightings["poster"]]
    assert seen == sorted(set(PLACED) - {(1, 0)})


def test_check_warns_when_two_names_share_one_object(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(capsys, "poster", "--save")
    assert code == 0, err
    with (world / "landmarks.yaml").open("a", encoding="utf-8") as handle:
        handle.write("  painting: {keyframe: 1, camera: 0, bbox: [300, 80, 200, 150]}\n")
    (world / "go.nav").write_text("start at poster\ngo to painting\n", encoding="utf-8")
    try:
        code = cli.main(["check", "go.nav"])
    except SystemExit as exc:
        code = int(exc.code or 0)
    _, err = capsys.readouterr()
    assert code == 0
    assert "warning[W370]: landmarks `poster` and `painting` look like the same object" in err
    assert "`painting` is declared here" in err


def test_show_highlights_a_sighting(world: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "poster", "--save")
    assert code == 0, err
    try:
        code = cli.main(
            ["landmark", "show", "poster", "--seen-from", "1", "--width", "256", "-o", "s.png"]
        )
    except SystemExit as exc:
        code = int(exc.code or 0)
    _, err = capsys.readouterr()
    assert code == 0, err
    shown = cv2.imread(str(world / "s.png"))
    assert shown is not None and shown.shape == (128, 256, 3)
    try:
        code = cli.main(["landmark", "show", "poster", "--seen-from", "5", "-o", "t.png"])
    except SystemExit as exc:
        code = int(exc.code or 0)
    _, err = capsys.readouterr()
    assert code == 1 and "E630" in err and "it is seen from keyframes 0, 1, 2, 3" in err


def test_a_bad_seen_from_item_is_named(tmp_path: Path) -> None:
    from navlang.diagnostics import DiagnosticError
    from navlang.world.landmarks import parse_landmark_file

    text = (
        "landmarks:\n  door:\n    keyframe: 1\n    seen_from:\n"
        "      - {keyframe: 1, bbox: [1, 2, 3, 4]}\n      - {keyframe: 2, bbox: [1, 2, 0, 4]}\n"
    )
    with pytest.raises(DiagnosticError) as caught:
        parse_landmark_file(tmp_path / "l.yaml", "l.yaml", text)
    [problem] = caught.value.diagnostics
    assert problem.code == "E332" and "(item 2)" in problem.message
    assert problem.primary is not None
    span = problem.primary.span
    assert problem.primary.message == "this sighting"
    assert (span.line, span.column, span.end_column) == (6, 9, 42)  # the second item
    good = parse_landmark_file(tmp_path / "l.yaml", "l.yaml", text.replace("0, 4]", "5, 4]"))
    assert [(s.keyframe, s.line) for s in good.entries["door"].seen_from] == [(1, 5), (2, 6)]
