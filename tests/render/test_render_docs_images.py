"""The pictures in docs/images are what `navlang render` draws today (pixel for pixel):
`pytest tests/render --update-goldens` redraws them after a change to the renderer or the
sample worlds."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from navlang.cli import main
from tests.conftest import ROOT

IMAGES = ROOT / "docs" / "images"
# The commands as docs/formats.md gives them, run from the project folder.
PICTURES = {
    "office-mcs2.png": ["render", "programs/office/mcs2.nav", "-o", "docs/images/office-mcs2.png"],
    "garage-mcs3.png": ["render", "programs/garage/mcs3.nav", "-o", "docs/images/garage-mcs3.png"],
    "garage-mcs3-graph.png": [
        "graph",
        "programs/garage/mcs3.nav",
        "-o",
        "docs/images/garage-mcs3-graph.png",
    ],
    "garage-roadmap.png": [
        "render",
        "--roadmap-only",
        "--world",
        "programs/garage",
        "-o",
        "docs/images/garage-roadmap.png",
    ],
}


@pytest.mark.parametrize("name", sorted(PICTURES))
def test_docs_picture_is_current(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, request: pytest.FixtureRequest
) -> None:
    if not (ROOT / "programs" / "office" / "world.toml").is_file():
        pytest.skip("the sample worlds are not generated")
    monkeypatch.chdir(ROOT)
    command = PICTURES[name]
    if request.config.getoption("--update-goldens"):
        assert main(command) == 0
        return
    fresh = tmp_path / name
    assert main([*command[:-1], str(fresh)]) == 0
    committed = IMAGES / name
    assert committed.is_file(), f"{committed} is missing: run pytest tests/render --update-goldens"
    want = cv2.imread(str(committed), cv2.IMREAD_COLOR)
    got = cv2.imread(str(fresh), cv2.IMREAD_COLOR)
    assert want.shape == got.shape and np.array_equal(want, got), (
        f"{committed} is out of date: run pytest tests/render --update-goldens"
    )
