"""`navlang test` as CI users expect it (issues 12 and 18), on a copy of the golden world."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from junitparser import Error, Failure, JUnitXml, Skipped

from navlang.cli import main

NEW = "start at door\ngo to exit\n"


def programs_of(tree: Path) -> Path:
    return tree / "world" / "programs"


def count(tree: Path) -> int:
    return len(list(programs_of(tree).glob("*.nav")))


def test_a_new_program_is_counted_and_bless_writes_its_first_expected_file(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    programs = programs_of(tree)
    n = count(tree)
    (programs / "new.nav").write_text(NEW)
    assert main(["test", "world/programs"]) == 0
    out = capsys.readouterr().out
    assert "no expected file: world/programs/new.nav" in out
    assert out.endswith(f"{n} passed, 0 failed, 1 without expected file\n")

    assert main(["test", "world/programs", "--bless"]) == 0
    out = capsys.readouterr().out
    assert "blessed world/programs/new.path.json" in out
    written = json.loads((programs / "new.path.json").read_text())
    assert written["program"] == "new.nav"
    assert main(["test", "world/programs"]) == 0
    assert capsys.readouterr().out == f"{n + 1} passed, 0 failed\n"


def test_a_program_named_on_the_command_line_without_expected_file_is_an_error(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    new = programs_of(tree) / "new.nav"
    new.write_text("start at nowhere\n")
    assert main(["test", "world/programs/new.nav"]) == 1
    captured = capsys.readouterr()
    assert captured.out.endswith("no expected file: world/programs/new.nav\n0 passed, 1 failed\n")
    assert "error[E092]: `world/programs/new.nav` has no expected file" in captured.err
    assert "navlang test --bless world/programs/new.nav" in captured.err
    # A program that does not compile gets an expected .stderr on its first bless.
    assert main(["test", "world/programs/new.nav", "--bless"]) == 0
    assert "error[E201]" in new.with_suffix(".stderr").read_text()
    assert not new.with_suffix(".path.json").exists()


def test_a_failure_says_how_to_accept_the_new_output(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    expected = programs_of(tree) / "tour.path.json"
    expected.write_text(expected.read_text().replace('"length": 0.0', '"length": 9.0', 1))
    assert main(["test", "world/programs"]) == 1
    out = capsys.readouterr().out
    assert "FAIL world/programs/tour.nav\n--- world/programs/tour.path.json (expected)" in out
    assert "accept it with `navlang test --bless world/programs/tour.nav`" in out


def test_a_non_utf8_expected_file_fails_its_test_and_the_others_run(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = programs_of(tree) / "E503_turn.stderr"
    bad.write_bytes(b"error[E503]: caf\xe9\n")
    assert main(["test", "world/programs"]) == 1
    captured = capsys.readouterr()
    assert captured.out.endswith(f"{count(tree) - 1} passed, 1 failed\n")
    assert "FAIL world/programs/E503_turn.nav" in captured.out
    assert (
        "error[E090]: the expected file `world/programs/E503_turn.stderr` is not UTF-8 text: "
        "byte 0xE9 on line 1, column 17" in captured.err
    )
    # --bless rewrites it, as its help says.
    assert main(["test", "world/programs/E503_turn.nav", "--bless"]) == 0
    assert bad.read_text(encoding="utf-8").startswith("error[E503]: cannot turn")


def test_a_crlf_expected_file_is_not_byte_identical(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    expected = programs_of(tree) / "tour.path.json"
    lf = expected.read_bytes()
    expected.write_bytes(lf.replace(b"\n", b"\r\n"))
    assert main(["test", "world/programs/tour.nav"]) == 1
    out = capsys.readouterr().out
    assert "the files differ only in line endings" in out
    assert out.endswith("0 passed, 1 failed\n")
    assert main(["test", "world/programs/tour.nav", "--bless"]) == 0
    assert expected.read_bytes() == lf


def test_an_expected_file_that_is_a_folder_fails(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    expected = programs_of(tree) / "tour.path.json"
    expected.unlink()
    expected.mkdir()
    assert main(["test", "world/programs/tour.nav"]) == 1
    captured = capsys.readouterr()
    assert captured.out.endswith("0 passed, 1 failed\n")
    assert (
        "error[E091]: the expected file `world/programs/tour.path.json` is a folder, not a file"
        in captured.err
    )
    # --bless does not remove a folder; the test stays failed.
    assert main(["test", "world/programs/tour.nav", "--bless"]) == 1
    assert expected.is_dir()


def test_junit_xml_has_one_case_per_program_with_the_diff(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    programs = programs_of(tree)
    n = count(tree)
    expected = programs / "tour.path.json"
    expected.write_text(expected.read_text().replace('"length": 0.0', '"length": 9.0', 1))
    (programs / "E503_turn.stderr").write_bytes(b"\xff\n")
    (programs / "new.nav").write_text(NEW)
    report = tree / "reports" / "navlang.xml"
    report.parent.mkdir()
    assert main(["test", "world/programs", "--junit-xml", str(report)]) == 1
    first = report.read_bytes()
    assert main(["test", "world/programs", "--junit-xml", str(report)]) == 1
    assert report.read_bytes() == first  # no times: the same results are the same bytes

    suites = JUnitXml.fromfile(str(report))
    cases = {case.name: case for suite in suites for case in suite}
    assert len(cases) == n + 1
    assert all(case.classname == "world/programs" for case in cases.values())
    (failure,) = cases["tour.nav"].result
    assert isinstance(failure, Failure)
    assert '\n+    {"command": "start at door"' in (failure.text or "")
    assert "navlang test --bless world/programs/tour.nav" in (failure.text or "")
    (broken,) = cases["E503_turn.nav"].result
    assert isinstance(broken, Error) and "E090" in (broken.text or "")
    (skipped,) = cases["new.nav"].result
    assert isinstance(skipped, Skipped)
    assert cases["E201_unknown_landmark.nav"].is_passed


def test_shards_run_every_program_exactly_once(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    n = count(tree)
    seen: list[str] = []
    for k in (1, 2, 3):
        report = tree / f"shard-{k}.xml"
        shard = ["--shard", f"{k}/3", "--junit-xml", str(report)]
        assert main(["test", "world/programs", *shard]) == 0
        out = capsys.readouterr().out
        share = [case.name for suite in JUnitXml.fromfile(str(report)) for case in suite]
        assert f"(shard {k}/3: {len(share)} of {n} programs)" in out
        assert n // 3 <= len(share) <= n // 3 + 1
        seen += share
    assert sorted(seen) == sorted(p.name for p in programs_of(tree).glob("*.nav"))


@pytest.mark.parametrize(
    "bad", ["0/3", "4/3", "1/0", "a/b", "2", " 1/2", "1/2 ", "\u0661/\u0662", "+1/2"]
)
def test_a_bad_shard_is_a_usage_error(
    bad: str, tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["test", "world/programs", "--shard", bad]) == 2
    assert f"--shard: `{bad}` is not a shard: give K/N" in capsys.readouterr().err


def test_machine_readable_diagnostics_keep_stdout_to_themselves(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (programs_of(tree) / "E503_turn.stderr").write_bytes(b"\xff\n")
    assert main(["test", "world/programs", "--error-format", "json"]) == 1
    captured = capsys.readouterr()
    document = json.loads(captured.out)
    assert [d["code"] for d in document["diagnostics"]] == ["E090"]
    assert "FAIL world/programs/E503_turn.nav" in captured.err


def test_a_fifo_as_expected_file_fails_without_hanging(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    expected = programs_of(tree) / "tour.path.json"
    expected.unlink()
    os.mkfifo(expected)
    assert main(["test", "world/programs"]) == 1
    captured = capsys.readouterr()
    assert captured.out.endswith(f"{count(tree) - 1} passed, 1 failed\n")
    assert "`world/programs/tour.path.json` is a FIFO (named pipe), not a regular file" in (
        captured.err
    )


def test_a_passing_program_shows_its_warnings(
    tree: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A path file holds no warnings, so a passing test would otherwise hide `W521` and kin."""
    (programs_of(tree) / "again.nav").write_text("start at door\ngo to door\n")
    assert main(["test", "--bless", "world/programs/again.nav"]) == 0
    capsys.readouterr()
    assert main(["test", "world/programs/again.nav"]) == 0
    captured = capsys.readouterr()
    assert captured.out == "1 passed, 0 failed\n"
    assert captured.err.count("warning[W501]: the robot is already at `door`") == 1
    assert "--> world/programs/again.nav:2:1" in captured.err
    assert main(["test", "world/programs/again.nav", "--error-format", "json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert [(d["code"], d["file"]) for d in shown["diagnostics"]] == [
        ("W501", "world/programs/again.nav")
    ]
