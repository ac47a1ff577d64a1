"""Compile tests import the networkx reference from benchmarks/ (one copy, also the benchmark
baseline) and the hand-built fixtures beside this file; `golden_tree` is a scratch copy of the
golden world."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
for folder in (HERE, HERE.parent.parent / "benchmarks"):
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))


@pytest.fixture
def golden_tree(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A copy of the golden world (tests/golden/compile/world, programs included) under a fresh
    folder that is also the current folder, with plain-text diagnostics."""
    shutil.copytree(HERE.parent / "golden" / "compile" / "world", tmp_path / "world")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("NO_COLOR", "1")
    return tmp_path
