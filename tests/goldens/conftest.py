"""Golden-test tests work on a copy of the golden compile world in a temporary folder."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

GOLDEN_WORLD = Path(__file__).resolve().parents[1] / "golden" / "compile" / "world"


@pytest.fixture
def tree(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """`world/` (world.toml, pose graph, landmarks, programs/ with expected files) under a fresh
    folder that is also the current folder."""
    shutil.copytree(GOLDEN_WORLD, tmp_path / "world")
    monkeypatch.chdir(tmp_path)
    return tmp_path
