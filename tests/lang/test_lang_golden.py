"""Golden cases: tests/golden/lang/<case>.nav beside the expected `navlang check` stderr
(<case>.stderr), formatted text (<case>.fmt.nav) and graph (<case>.graph.json).

Cases named `names_*` are checked against tests/golden/lang/landmarks.yaml; `fmtcheck_*`
cases also record `navlang fmt --check` (<case>.fmtcheck.stderr).
`pytest --update-goldens` rewrites the expected files.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from navlang.cli import main
from navlang.diagnostics import DiagnosticError
from navlang.lang.formatter import format_program
from navlang.lang.graph_json import dump_graph, load_graph
from navlang.lang.parser import parse
from navlang.lang.pipeline import front_end
from navlang.lang.reader import read_source
from navlang.report import Sources, render_text
from navlang.source import SourceFile

ROOT = Path(__file__).resolve().parents[2]
FOLDER = Path("tests/golden/lang")
CASES = sorted(p.stem for p in (ROOT / FOLDER).glob("*.nav") if not p.name.endswith(".fmt.nav"))


@pytest.fixture(autouse=True)
def _at_root(monkeypatch: pytest.MonkeyPatch) -> None:
    # Diagnostics show paths as given: relative to the project root, like a user would type.
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("NO_COLOR", "1")


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(argv)
    return code, capsys.readouterr().err


def test_there_are_enough_cases() -> None:
    assert len(CASES) >= 40


@pytest.mark.parametrize("case", CASES)
def test_golden(case: str, golden, capsys: pytest.CaptureFixture[str]) -> None:
    path = FOLDER / f"{case}.nav"
    argv = ["check", str(path)]
    if case.startswith("names_"):
        argv += ["--landmarks", str(FOLDER / "landmarks.yaml")]
    code, stderr = _run(argv, capsys)
    golden.check(ROOT / FOLDER / f"{case}.stderr", stderr)
    assert code == (1 if "error[" in stderr else 0)

    try:
        source = read_source(path, str(path))
    except Exception:
        return  # unreadable programs (bad bytes) only have the stderr golden
    result = front_end(source)
    if result.program is not None:
        formatted = format_program(result.program, source)
        golden.check(ROOT / FOLDER / f"{case}.fmt.nav", formatted)
        again = parse(SourceFile(str(path), formatted)).program
        assert again == result.program, "formatting changed the meaning"
        assert again is not None and format_program(again, SourceFile("x", formatted)) == formatted
    if result.graph is not None and not case.startswith("names_"):
        text = dump_graph(result.graph)
        golden.check(ROOT / FOLDER / f"{case}.graph.json", text)
        assert load_graph(text, "x.graph.json") == result.graph
    if case.startswith("fmtcheck_"):
        code, stderr = _run(["fmt", "--check", str(path)], capsys)
        golden.check(ROOT / FOLDER / f"{case}.fmtcheck.stderr", stderr)
        assert code == 1


LOADS = sorted(p.stem for p in (ROOT / FOLDER).glob("load_*.json"))


@pytest.mark.parametrize("case", LOADS)
def test_golden_graph_file_errors(case: str, golden) -> None:
    """Broken graph files (tests/golden/lang/load_*.json) and the diagnostics they give."""
    name = f"{FOLDER.as_posix()}/{case}.json"
    text = (ROOT / name).read_text(encoding="utf-8")
    with pytest.raises(DiagnosticError) as caught:
        load_graph(text, name)
    sources = Sources({name: SourceFile(name, text)})
    golden.check(ROOT / FOLDER / f"{case}.stderr", render_text(caught.value.diagnostics, sources))


def test_golden_too_large(tmp_path: Path, golden, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "big.nav").write_bytes(b"go to pillar\n" * (4 * 2**20 // 13 + 1))
    os.chdir(tmp_path)  # the autouse fixture restores the folder
    code, stderr = _run(["check", "big.nav"], capsys)
    assert code == 1
    golden.check(ROOT / FOLDER / "too_large.stderr", stderr)
