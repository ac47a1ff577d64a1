"""Shared test fixtures: golden files (updated only with --update-goldens) and datasets."""

from __future__ import annotations

import difflib
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DATASETS = ROOT.parent / "shared" / "datasets"

# Tests never write to the user's cache folder (nor use a roadmap cache by default); the cache
# tests set their own folder.
os.environ["NAVLANG_CACHE_DIR"] = ""


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-goldens",
        action="store_true",
        default=False,
        help="rewrite expected golden files from the current output instead of comparing",
    )


class Golden:
    def __init__(self, update: bool) -> None:
        self.update = update

    def check(self, expected_path: Path, actual: str) -> None:
        """Compare `actual` with the file; with --update-goldens, rewrite it instead."""
        if self.update:
            expected_path.parent.mkdir(parents=True, exist_ok=True)
            if not expected_path.exists() or expected_path.read_text(encoding="utf-8") != actual:
                expected_path.write_text(actual, encoding="utf-8", newline="\n")
            return
        if not expected_path.exists():
            pytest.fail(f"missing golden file {expected_path} (run pytest --update-goldens)")
        expected = expected_path.read_text(encoding="utf-8")
        if expected != actual:
            diff = "".join(
                difflib.unified_diff(
                    expected.splitlines(keepends=True),
                    actual.splitlines(keepends=True),
                    fromfile=f"{expected_path} (expected)",
                    tofile="actual",
                )
            )
            pytest.fail(
                f"golden mismatch for {expected_path} (if the change is intended, rewrite it "
                f"with pytest --update-goldens):\n{diff}",
                pytrace=False,
            )


@pytest.fixture
def golden(request: pytest.FixtureRequest) -> Golden:
    return Golden(bool(request.config.getoption("--update-goldens")))


@pytest.fixture
def datasets() -> Path:
    if not DATASETS.is_dir():
        pytest.skip("../shared/datasets is not present")
    return DATASETS
