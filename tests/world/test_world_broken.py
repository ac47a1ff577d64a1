"""The broken-file corpus: every case under tests/data/broken/ fails with its expected text.

Each case is a world folder (`world.toml` and the files it names); `expected.txt` beside it
is the rendered diagnostic text (`pytest --update-goldens` rewrites it). Loading must raise
diagnostics only, each naming a file, and must write nothing.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from navlang.codes import all_codes
from navlang.diagnostics import DiagnosticError, Severity
from navlang.report import Sources, render_text
from navlang.world.load import load_world_file

ROOT = Path(__file__).resolve().parents[2]
BROKEN = ROOT / "tests" / "data" / "broken"
CASES = sorted(p.name for p in BROKEN.iterdir() if (p / "world.toml").is_file())


def test_corpus_is_large_enough() -> None:
    assert len(CASES) >= 30


@pytest.mark.parametrize("case", CASES)
def test_broken_world(case: str, golden, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    folder = Path("tests/data/broken") / case
    before = sorted(p.name for p in folder.rglob("*"))
    with pytest.raises(DiagnosticError) as caught:
        load_world_file(folder / "world.toml")
    diagnostics = caught.value.diagnostics
    assert any(d.severity is Severity.ERROR for d in diagnostics)
    registered = all_codes()
    for d in diagnostics:
        assert d.code in registered, d.code
        assert d.path and d.path.startswith(folder.as_posix()), d
    golden.check(BROKEN / case / "expected.txt", render_text(diagnostics, Sources()))
    assert sorted(p.name for p in folder.rglob("*")) == before


@pytest.mark.parametrize("case", CASES)
def test_broken_world_exits_1_on_the_command_line(
    case: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from navlang.cli import main

    monkeypatch.chdir(ROOT)
    folder = Path("tests/data/broken") / case
    assert main(["roadmap", "--world", str(folder / "world.toml")]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err
    assert f"--> {folder.as_posix()}/" in err
