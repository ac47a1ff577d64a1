"""Every command example in docs/panorama.md runs (in a copy of the world it names)."""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest

from navlang import cli

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "panorama.md"


def examples() -> list[tuple[str, list[str]]]:
    """(world folder, command lines) of each fenced block that starts with `cd`."""
    found = []
    for block in re.findall(r"```\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S):
        lines = block.strip().splitlines()
        if lines and lines[0].startswith("cd "):
            found.append((lines[0][3:].strip(), lines[1:]))
    return found


def test_the_doc_has_examples() -> None:
    assert len(examples()) >= 4


@pytest.mark.parametrize("index", range(len(examples())))
def test_doc_example_runs(
    index: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    folder, lines = examples()[index]
    world = tmp_path / "world"
    shutil.copytree(ROOT / folder, world)
    monkeypatch.chdir(world)
    monkeypatch.setattr(cli, "COMMANDS", ("pano", "landmark"))
    # Outputs the doc sends to /tmp go to this test's folder instead; earlier blocks' outputs
    # that later ones read are made first.
    reads_a_panorama = any("--pano /tmp/" in line for line in lines)
    for earlier in examples()[:index] if reads_a_panorama else []:
        for line in earlier[1]:
            if "pano build" in line:
                assert cli.main(shlex.split(line.replace("/tmp/", f"{tmp_path}/"))[1:]) == 0
    for line in lines:
        argv = shlex.split(line.replace("/tmp/", f"{tmp_path}/"))
        assert argv[0] == "navlang"
        code = cli.main(argv[1:])
        assert code == 0, (line, capsys.readouterr().err)
        assert "warning" not in capsys.readouterr().err, line
