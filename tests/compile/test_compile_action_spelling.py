"""Outputs write an action's name as `world.toml` spells it (DECISIONS Round 2: Names), while
programs are compared with it after NFC normalisation."""

from __future__ import annotations

import json
import unicodedata
from pathlib import Path

import pytest

from navlang.cli import main

DECOMPOSED = unicodedata.normalize("NFD", "café")  # `e` and a combining acute: 5 code points
COMPOSED = unicodedata.normalize("NFC", "café")


@pytest.mark.parametrize("fmt", ["json", "rmf-task"])
def test_an_action_is_written_as_world_toml_spells_it(
    golden_tree: Path, fmt: str, capsys: pytest.CaptureFixture[str]
) -> None:
    world = golden_tree / "world" / "world.toml"
    with world.open("a", encoding="utf-8") as out:
        out.write(f'\n[actions."{DECOMPOSED}"]\nduration = 2\n')
    program = golden_tree / "world" / "spelling.nav"
    program.write_text(f'start at door\ndo "{COMPOSED}"\ngo to exit\n', encoding="utf-8")
    target = golden_tree / f"out.{fmt}.json"
    assert main(["compile", str(program), "--format", fmt, "-o", str(target)]) == 0, (
        capsys.readouterr()
    )
    document = json.loads(target.read_text(encoding="utf-8"))
    if fmt == "json":
        (action,) = document["actions"]
        assert action["name"] == DECOMPOSED
    else:
        performed = [
            activity["description"]
            for phase in document["request"]["description"]["phases"]
            for activity in phase["activity"]["description"]["activities"]
            if activity["category"] == "perform_action"
        ]
        assert [(p["category"], p["description"]["detail"]) for p in performed] == [
            (DECOMPOSED, DECOMPOSED)
        ]
