"""`navlang explain --from` explains the path `navlang compile --from` writes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from navlang.cli import main

OFFICE = Path(__file__).resolve().parents[2] / "programs" / "office"


def test_explain_from_adds_up_to_the_compiled_path(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    program = str(OFFICE / "mcs1.nav")
    target = tmp_path / "p.json"
    assert main(["compile", program, "--from", "exit", "-o", str(target)]) == 0
    path = json.loads(target.read_text(encoding="utf-8"))
    capsys.readouterr()
    assert main(["explain", program, "--from", "exit", "--format", "json"]) == 0
    explained = json.loads(capsys.readouterr().out)
    assert (explained["length"], explained["duration"]) == (path["length"], path["duration"])
    assert main(["explain", program, "--format", "json"]) == 0  # from `start at`: shorter
    assert json.loads(capsys.readouterr().out)["length"] < path["length"]
