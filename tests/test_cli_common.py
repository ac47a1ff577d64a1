"""Shared CLI plumbing: atomic writes and the internal-error message."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from navlang.files import WriteError, write_atomic


def test_written_file_has_the_mode_a_plain_open_gives(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        write_atomic(tmp_path / "out.json", "{}\n")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "out.json").stat().st_mode) == 0o644
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_a_failed_write_is_a_usage_error_and_leaves_no_temporary(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(WriteError, match="cannot write"):
        write_atomic(blocker / "inside.json", "{}")
    assert [p.name for p in tmp_path.iterdir()] == ["file"]
