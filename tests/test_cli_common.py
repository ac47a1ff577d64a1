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


def test_an_output_folder_that_is_a_file_or_a_loop_says_what_it_is(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from navlang.cli import main

    monkeypatch.chdir(tmp_path)
    Path("p.nav").write_text("start at a\n", encoding="utf-8")
    Path("afile").write_text("x", encoding="utf-8")
    os.symlink("loop", "loop")
    for folder, said in (("afile", "a regular file"), ("loop", "a symlink loop")):
        assert main(["graph", "p.nav", "-o", f"{folder}/g.dot"]) == 2
        assert f"-o {folder}/g.dot: {folder} is {said}, not a folder" in capsys.readouterr().err
