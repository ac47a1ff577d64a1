"""W530 counts the actions a poses-only format drops, and says so when a loop ran them."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from navlang.cli import main

OFFICE = Path(__file__).resolve().parents[2] / "programs" / "office"


def test_runs_and_statements_are_told_apart(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    shutil.copytree(OFFICE, tmp_path / "office")
    program = tmp_path / "office" / "w.nav"
    program.write_text(
        "start at door\nloop 3 < wait 1 s; go to pillar; go to door >\nwait 2 s\n",
        encoding="utf-8",
    )
    target = tmp_path / "w.yaml"
    assert main(["compile", str(program), "--format", "nav2-yaml", "-o", str(target)]) == 0
    err = capsys.readouterr().err
    assert "cannot carry actions: 4 dropped (2 statements, run 4 times in all)" in err
    assert "dropped: `wait 1 s` at 2:10, `wait 2 s` at 3:1" in err
