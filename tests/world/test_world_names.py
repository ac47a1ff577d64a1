"""Landmark names compared after Unicode NFC normalisation (DECISIONS: Round 2, Names)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from navlang.cli import main
from navlang.names import normal_name
from navlang.world.landmarks import read_landmark_file

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "world"
OFFICE = ROOT / "programs" / "office"
PRECOMPOSED = "caf\u00e9"
COMBINING = "cafe\u0301"


def test_the_two_spellings_have_one_normal_form() -> None:
    assert PRECOMPOSED != COMBINING
    assert normal_name(COMBINING) == normal_name(PRECOMPOSED) == PRECOMPOSED
    assert normal_name("door") == "door"


def test_entries_are_keyed_by_the_normal_form_and_keep_their_spelling(tmp_path: Path) -> None:
    path = tmp_path / "landmarks.yaml"
    path.write_text(f"landmarks:\n  {COMBINING}:\n    node: 1\n", encoding="utf-8")
    marks = read_landmark_file(path)
    assert list(marks.entries) == [PRECOMPOSED]
    assert marks.entries[PRECOMPOSED].name == COMBINING


def test_names_equal_after_normalisation_are_a_duplicate(
    golden, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("NO_COLOR", "1")
    folder = GOLDEN.relative_to(ROOT)
    program, landmarks = folder / "nfc_duplicate.nav", folder / "nfc_duplicate.yaml"
    code = main(["check", str(program), "--landmarks", str(landmarks)])
    err = capsys.readouterr().err
    golden.check(GOLDEN / "nfc_duplicate.stderr", err)
    assert code == 1 and "error[E331]" in err


def test_a_compiled_path_writes_the_landmark_file_spelling(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = tmp_path / "office"
    shutil.copytree(OFFICE, world, ignore=shutil.ignore_patterns("*.nav", "*.path.json"))
    landmarks = world / "landmarks.yaml"
    text = landmarks.read_text(encoding="utf-8")
    landmarks.write_text(text.replace("  pillar:", f"  {COMBINING}:"), encoding="utf-8")
    program = world / "p.nav"
    program.write_text(f'start at door\ngo to "{PRECOMPOSED}"\n', encoding="utf-8")
    assert main(["compile", str(program)]) == 0
    capsys.readouterr()
    path = json.loads((world / "p.path.json").read_text(encoding="utf-8"))
    assert path["waypoints"][-1]["landmark"] == COMBINING
