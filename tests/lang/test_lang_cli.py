"""`navlang check`, `fmt` and `graph` end to end: exit codes, formats, files, worlds."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from navlang.cli import main

ROOT = Path(__file__).resolve().parents[2]
PROGRAMS = ROOT / "programs"
GOOD = "start at door\nloop 2 < go to pillar; go to exit >\nstop at door\n"


@pytest.fixture(autouse=True)
def _quiet(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NO_COLOR", "1")


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def test_check_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good = write(tmp_path, "good.nav", GOOD)
    warn = write(tmp_path, "warn.nav", "start at door\nloop 1 < go to a >\n")
    bad = write(tmp_path, "bad.nav", "start at door\ngo to\n")
    code, out, err = run(["check", str(good)], capsys)
    assert (code, out) == (0, "") and err.startswith("1 program checked: no problems\nnote: ")
    code, _, err = run(["check", str(warn)], capsys)
    assert code == 0 and "warning[W102]" in err and "\n1 program checked: 1 warning\n" in err
    code, _, err = run(["check", str(bad)], capsys)
    assert code == 1 and "error[E001]" in err
    code, _, err = run(["check", str(tmp_path / "nope.nav")], capsys)
    assert code == 2 and "no such file" in err


def test_check_folders_and_paths_as_given(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    write(tmp_path, "progs/a.nav", "go to a\n")
    write(tmp_path, "progs/sub/b.nav", "start at a\nstop at\n")
    write(tmp_path, "progs/notes.txt", "not a program")
    monkeypatch.chdir(tmp_path)
    code, _, err = run(["check", "./progs/"], capsys)
    assert code == 1
    assert "--> ./progs/a.nav:1:1" in err and "--> ./progs/sub/b.nav:2:8" in err
    assert err.index("a.nav") < err.index("b.nav")
    write(tmp_path, "empty/readme.txt", "")
    code, _, err = run(["check", "empty"], capsys)
    assert code == 2 and "no .nav files in empty" in err


def test_check_machine_formats(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = write(tmp_path, "bad.nav", "start at door\ngo to@ x\n")
    # The document alone on stdout (so `> out.sarif` works), the summary on stderr.
    code, out, err = run(["check", "--format", "json", str(bad)], capsys)
    payload = json.loads(out)
    assert code == 1 and payload["diagnostics"][0]["code"] == "E004"
    assert err.startswith("1 program checked: 1 error\n")
    code, out, err = run(["check", "--error-format", "sarif", str(bad)], capsys)
    assert json.loads(out)["version"] == "2.1.0" and "{" not in err
    code, out, err = run(["check", "--format", "github", str(bad)], capsys)
    assert out.startswith(f"::error file={bad},line=2,col=6,") and "::" not in err


def test_check_max_steps(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, "p.nav", "start at a\nloop 101 < go to b >\n")
    assert run(["check", str(path)], capsys)[0] == 0
    code, _, err = run(["check", "--max-steps", "100", str(path)], capsys)
    assert code == 1 and "more than the limit of 100" in err
    with pytest.raises(SystemExit) as caught:
        main(["check", "--max-steps", "0", str(path)])
    assert caught.value.code == 2


LANDMARKS = "landmarks:\n  door:\n    keyframe: 0\n  pillar:\n    keyframe: 1\n"


def test_world_discovery_and_overrides(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(tmp_path, "w/world.toml", '[world]\nposegraph = "pg.g2o"\nlandmarks = "lm.yaml"\n')
    write(tmp_path, "w/pg.g2o", "VERTEX_SE2 0 0 0 0\n")
    write(tmp_path, "w/lm.yaml", LANDMARKS)
    program = write(tmp_path, "w/progs/p.nav", "start at door\ngo to pilar\n")
    code, _, err = run(["check", str(program)], capsys)
    assert code == 1 and "unknown landmark `pilar`" in err and "did you mean `pillar`?" in err
    assert "lm.yaml:4:3" in err
    other = write(
        tmp_path, "lm2.yaml", "landmarks:\n  door:\n    keyframe: 0\n  pilar:\n    keyframe: 1\n"
    )
    assert run(["check", "--landmarks", str(other), str(program)], capsys)[0] == 0
    code, _, err = run(["check", "--world", str(tmp_path / "w"), str(program)], capsys)
    assert code == 1 and "pilar" in err
    lonely = write(tmp_path, "alone/p.nav", "start at anywhere\n")
    assert run(["check", str(lonely)], capsys)[0] == 0


def test_broken_landmark_file_is_an_input_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    program = write(tmp_path, "p.nav", GOOD)
    dup = write(
        tmp_path, "lm.yaml", "landmarks:\n  door:\n    keyframe: 0\n  door:\n    keyframe: 1\n"
    )
    code, _, err = run(["check", "--landmarks", str(dup), str(program)], capsys)
    assert code == 1 and "door" in err


def test_fmt_rewrites_checks_and_diffs(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, "p.nav", "start at door;go to  pillar # hi\n")
    code, out, err = run(["fmt", "--check", str(path)], capsys)
    assert code == 1 and "error[E050]" in err and out == ""
    code, out, _ = run(["fmt", "--diff", str(path)], capsys)
    assert code == 1 and "+go to pillar  # hi\n" in out
    assert path.read_text() == "start at door;go to  pillar # hi\n"
    code, _, err = run(["fmt", str(path)], capsys)
    assert code == 0 and path.read_text() == "start at door\ngo to pillar  # hi\n"
    assert "reformatted" in err
    assert run(["fmt", "--check", str(path)], capsys) == (0, "", "")
    broken = write(tmp_path, "broken.nav", "go to\n")
    code, _, err = run(["fmt", str(broken)], capsys)
    assert code == 1 and broken.read_text() == "go to\n" and "E001" in err


def test_graph_outputs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    write(tmp_path, "progs/p.nav", GOOD)
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(["graph", "progs/p.nav"], capsys)
    assert code == 0 and json.loads(out)["program"] == "progs/p.nav"
    code, _, err = run(["graph", "progs/p.nav", "-o", "out/g.json"], capsys)
    assert code == 2 and "does not exist" in err  # -o creates no folders
    (tmp_path / "out").mkdir()
    assert run(["graph", "progs/p.nav", "-o", "out/g.json"], capsys)[0] == 0
    assert json.loads((tmp_path / "out/g.json").read_text())["program"] == "../progs/p.nav"
    assert run(["graph", "progs/p.nav", "-o", "g.dot"], capsys)[0] == 0
    assert (tmp_path / "g.dot").read_text().startswith('digraph "progs/p.nav" {')
    code, out, _ = run(["graph", "progs/p.nav", "--format", "dot"], capsys)
    assert out.startswith("digraph")
    write(tmp_path, "bad.nav", "go to a\n")
    code, out, err = run(["graph", "bad.nav", "-o", "bad.json"], capsys)
    assert code == 1 and out == "" and not (tmp_path / "bad.json").exists() and "E101" in err


def test_check_imports_no_numeric_graph_or_parser_generator_libraries(tmp_path: Path) -> None:
    program = write(tmp_path, "p.nav", GOOD)
    landmarks = write(tmp_path, "lm.yaml", LANDMARKS + "  exit:\n    keyframe: 2\n")
    script = (
        "import sys\n"
        "from navlang.cli import main\n"
        f"code = main(['check', {str(program)!r}, '--landmarks', {str(landmarks)!r}])\n"
        "heavy = ('numpy', 'scipy', 'cv2', 'networkx', 'lark')\n"
        "print(code, sorted(m for m in heavy if m in sys.modules))\n"
    )
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, env=env, check=True
    )
    assert done.stdout.strip() == "0 []", done.stdout + done.stderr


def test_check_in_a_world_reads_world_toml_without_the_world_model() -> None:
    # What `check` needs of a world is `world.toml` and the landmark names: the world model's
    # classes, the map and pose-graph readers and `logging` (lark's runtime used it) are
    # start-up no check pays for (benchmarks/bench_check.py times it).
    script = (
        "import sys\n"
        "from navlang.cli import main\n"
        "code = main(['check', 'programs/office/mcs1.nav'])\n"
        "heavy = ('numpy', 'cv2', 'lark', 'logging', 'navlang.world.model', 'navlang.world.g2o')\n"
        "print(code, sorted(m for m in heavy if m in sys.modules))\n"
    )
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        text=True,
        env=env,
        check=True,
        cwd=ROOT,
    )
    assert done.stdout.strip() == "0 []", done.stdout + done.stderr


def _front_end_codes(stderr: str) -> set[str]:
    codes = set(re.findall(r"^(?:error|warning)\[([EW]\d{3})\]", stderr, re.MULTILINE))
    return {c for c in codes if int(c[1:]) < 300}


def _corpus() -> list[Path]:
    return sorted(PROGRAMS.rglob("*.nav")) if PROGRAMS.is_dir() else []


@pytest.mark.parametrize("program", _corpus(), ids=lambda p: str(p.relative_to(ROOT)))
def test_shipped_programs_check_clean_and_are_formatted(
    program: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    shown = program.relative_to(ROOT).as_posix()
    expected = program.with_suffix(".stderr")
    code, _, err = run(["check", shown], capsys)
    world = f"{program.parent.relative_to(ROOT).as_posix()}/world.toml"
    if expected.exists() and _front_end_codes(expected.read_text(encoding="utf-8")):
        # A deliberately broken example whose mistake `check` finds.
        assert err.startswith(expected.read_text(encoding="utf-8"))
        return
    # Clean, or broken only in ways a later stage finds (world, path): `check` passes.
    assert (code, err) == (0, f"1 program checked against {world}: no problems\n"), err
    assert run(["fmt", "--check", shown], capsys) == (0, "", "")


def test_there_is_a_corpus() -> None:
    assert _corpus(), "programs/ holds no .nav files"
