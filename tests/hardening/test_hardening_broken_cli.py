"""WORLD's broken-file corpus (tests/data/broken/) through the real command line.

tests/world/test_world_broken.py checks each case's diagnostics at the `load_world` level and
that `navlang roadmap` exits 1 without a traceback; this checks what a user of `navlang
compile` sees: exit 1, every headline of the case's expected diagnostics, a `file:line`
location inside the case folder, no traceback, nothing written (no path file, the case folder
unchanged), also as a separate process. The cases are read in place, never copied.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from navlang.cli import main

ROOT = Path(__file__).resolve().parents[2]
BROKEN = ROOT / "tests" / "data" / "broken"
# The installed console script when there is one (what a user runs), else the same entry point.
SCRIPT = shutil.which("navlang", path=str(Path(sys.executable).parent))
NAVLANG = (
    [SCRIPT]
    if SCRIPT
    else [sys.executable, "-c", "import sys; from navlang.cli import main; sys.exit(main())"]
)
CASES = sorted(p.name for p in BROKEN.iterdir() if (p / "world.toml").is_file())
PROGRAM = "start at door\n"  # every case that has a landmark file defines `door`
# Problems of a whole file have no line to name: an empty or unrecognisable pose graph, a map
# YAML without its required keys. Every other case must name `file:line`.
WHOLE_FILE = {"g2o-empty", "g2o-only-unknown-tags", "map-missing-keys", "posegraph-unknown-format"}


def headlines(case: str) -> list[str]:
    expected = (BROKEN / case / "expected.txt").read_text(encoding="utf-8")
    return [line for line in expected.splitlines() if re.match(r"(error|warning)\[[EW]\d+\]", line)]


def snapshot(folder: Path) -> dict[str, bytes]:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()
    }


def check_output(case: str, code: int, err: str) -> None:
    folder = f"tests/data/broken/{case}/"
    assert code == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    for line in headlines(case):
        assert line in err, f"missing {line!r} in:\n{err}"
    located = re.findall(r"^ *--> (\S+?)(?::(\d+))?(?::\d+)?$", err, re.MULTILINE)
    inside = [line for path, line in located if path.startswith(folder)]
    assert inside, err
    assert case in WHOLE_FILE or any(inside), err


def test_corpus_has_cases() -> None:
    assert len(CASES) >= 30
    assert all(headlines(case) for case in CASES)


@pytest.mark.parametrize("case", CASES)
def test_compile_on_a_broken_world(
    case: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(ROOT)
    program = tmp_path / "p.nav"
    program.write_text(PROGRAM, encoding="utf-8")
    before = snapshot(BROKEN / case)
    code = main(["compile", str(program), "--world", f"tests/data/broken/{case}"])
    check_output(case, code, capsys.readouterr().err)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.nav"]
    assert snapshot(BROKEN / case) == before


@pytest.mark.parametrize("case", ["g2o-nan", "map-absurd-size", "toml-typos"])
def test_a_separate_process_exits_1_without_traceback(case: str, tmp_path: Path) -> None:
    program = tmp_path / "p.nav"
    program.write_text(PROGRAM, encoding="utf-8")
    done = subprocess.run(
        [*NAVLANG, "compile", str(program), "--world", f"tests/data/broken/{case}"],
        capture_output=True, text=True, cwd=ROOT, check=False, timeout=60,
    )  # fmt: skip
    check_output(case, done.returncode, done.stderr)
    assert done.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.nav"]
