"""`landmark find` on a rendered sample world, scored against the ray caster's object-id buffer
(as benchmarks/bench_recognition.py does on every keyframe, with the issue's targets): a guard
that the method keeps working on the images the sample worlds really have."""

from __future__ import annotations

from pathlib import Path

import pytest

from navlang.files import write_atomic
from navlang.pano.search import search
from navlang.samples.generate import generate
from navlang.samples.visibility import visibility
from navlang.world.ambiguity import overlap
from navlang.world.landmarks import read_landmark_file
from navlang.world.load import load_world_file

# Every third office keyframe, and the landmarks' own: 19 of 45 (about 20 s to render and search).
KEYFRAMES = range(0, 45, 3)
MIN_COVERAGE = 0.02  # as the benchmark: views where the landmark is at least 2 % of the image
SAME_BOX = 0.3


@pytest.fixture(scope="module")
def office(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("office")
    for relative, data in generate("office", keyframes=KEYFRAMES).items():
        write_atomic(folder / relative, data, parents=True)
    return folder


def test_the_office_landmarks_are_found_where_the_renderer_shows_them(office: Path) -> None:
    world = load_world_file(office / "world.toml")
    spans = read_landmark_file(office / "landmarks.yaml").spans
    result = search(world, list(world.landmarks), spans, None)
    rendered = {int(p.name) for p in (office / "keyframes").iterdir()}
    truth = {(s.name, s.keyframe, s.camera): s for s in visibility("office", keyframes=rendered)}
    found = {
        (name, s.keyframe, s.camera): s.bbox
        for name, sightings in result.sightings.items()
        for s in sightings
    }
    correct = {
        where
        for where, box in found.items()
        if where in truth and overlap(box, truth[where].bbox) >= SAME_BOX
    }
    visible = {where for where, seen in truth.items() if seen.coverage >= MIN_COVERAGE}
    # Measured on this selection: 31 of 32 sightings correct, 30 of 35 views found.
    assert len(correct) / len(found) >= 0.9, sorted(set(found) - correct)
    assert len(correct & visible) / len(visible) >= 0.75, sorted(visible - correct)
