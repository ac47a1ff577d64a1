"""Where each command's output goes (DECISIONS Round 2): with a machine-readable diagnostic
format, stdout holds exactly one diagnostics document, so `navlang ... > out.sarif` works,
and every line for people (`wrote ...`, reports, summaries) is on stderr."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from navlang.cli import main

ROOT = Path(__file__).resolve().parent.parent
OFFICE = ROOT / "programs" / "office"


def _commands(out: Path) -> dict[str, list[str]]:
    office = OFFICE.as_posix()
    return {
        "check": ["check", f"{office}/mcs1.nav"],
        "compile": ["compile", f"{office}/mcs1.nav", "-o", str(out / "p.json")],
        "compile-broken": ["compile", f"{office}/broken.nav", "-o", str(out / "b.json")],
        "roadmap": ["roadmap", "--world", office, "--export", str(out / "r.geojson")],
        "render": ["render", f"{office}/mcs1.nav", "-o", str(out / "p.svg")],
        "graph": ["graph", f"{office}/mcs1.nav", "--format", "json", "-o", str(out / "g.json")],
        "fmt": ["fmt", "--check", f"{office}/mcs1.nav"],
    }


@pytest.mark.parametrize("command", sorted(_commands(Path())))
@pytest.mark.parametrize("fmt", ["json", "sarif", "github"])
def test_stdout_holds_only_the_diagnostics_document(
    command: str, fmt: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main([*_commands(tmp_path)[command], "--error-format", fmt])
    out, err = capsys.readouterr()
    assert code == (1 if command == "compile-broken" else 0), err
    if fmt == "github":
        assert all(line.startswith("::") for line in out.splitlines()), out
        assert ("E503" in out) == (command == "compile-broken")
    else:
        document = json.loads(out)  # one document and nothing else
        assert ("E503" in out) == (command == "compile-broken")
        assert document["version" if fmt == "sarif" else "format"]
    if command in ("compile", "roadmap", "render"):
        assert "wrote " in err
    if command == "roadmap":
        assert "pose-graph edges" in err  # the text report is for people


def test_graph_format_json_is_the_graph_not_a_diagnostics_document(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # `graph --format` is its output format; only --error-format picks the diagnostics.
    target = tmp_path / "g.json"
    assert (
        main(["graph", f"{OFFICE.as_posix()}/mcs1.nav", "--format", "json", "-o", str(target)]) == 0
    )
    assert capsys.readouterr() == ("", "")
    assert json.loads(target.read_text(encoding="utf-8"))["format"].startswith("navlang.graph/")


@pytest.mark.parametrize(
    "argv",
    [
        ["graph", "programs/office/mcs1.nav"],
        ["compile", "programs/office/mcs1.nav", "-o", "-"],
        ["roadmap", "--world", "programs/office", "--format", "json"],
        ["fmt", "--diff", "programs/office/mcs1.nav"],
    ],
    ids=lambda argv: " ".join(argv[:2]),
)
def test_a_main_output_on_stdout_and_a_document_there_is_a_usage_error(
    argv: list[str], capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    assert main([*argv, "--error-format", "json"]) == 2
    out, err = capsys.readouterr()
    assert "writes the diagnostics to stdout" in err
    (problem,) = json.loads(out)["diagnostics"]  # stdout holds the document alone
    assert problem["code"] == "E900" and "writes the diagnostics to stdout" in problem["message"]
    assert main(argv) == 0  # without it, the output goes to stdout as before
    assert capsys.readouterr().out or argv[0] == "fmt"  # (a formatted file has no diff)


def test_check_says_what_it_checked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    assert main(["check", "programs/office"]) == 0
    out, err = capsys.readouterr()
    count = len(list((ROOT / "programs" / "office").glob("*.nav")))
    assert (out, err) == (
        "",
        f"{count} programs checked against programs/office/world.toml: no problems\n",
    )
    assert main(["check", "programs"]) == 0
    assert capsys.readouterr().err.endswith(" checked against 2 worlds: no problems\n")

    lone = tmp_path / "lone.nav"
    lone.write_text("start at a\ngo to b\n", encoding="utf-8")
    assert main(["check", str(lone)]) == 0
    first, note = capsys.readouterr().err.splitlines()
    assert first == "1 program checked: no problems"
    assert "landmark names and `do` actions were not checked" in note and "--world PATH" in note
    assert main(["check", str(lone), "--world", "programs/office"]) == 1  # a and b are unknown
    assert capsys.readouterr().err.endswith(
        "1 program checked against programs/office/world.toml: 2 errors\n"
    )


def test_check_says_why_names_went_unchecked_when_a_world_was_found(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("p.nav").write_text("start at a\n", encoding="utf-8")
    Path("world.toml").write_text("[world\n", encoding="utf-8")  # E301
    assert main(["check", "p.nav"]) == 1
    note = capsys.readouterr().err.splitlines()[-1]
    assert note.startswith("note: landmark names were not checked against world.toml: it gave")
    assert "no `world.toml`" not in note  # it was found: its errors are the reason
    Path("names.yaml").write_text("landmarks: [\n", encoding="utf-8")
    assert main(["check", "p.nav", "--landmarks", "names.yaml"]) == 1
    note = capsys.readouterr().err.splitlines()[-1]
    assert note == (
        "note: landmark names were not checked against names.yaml: it could not be read as a "
        "landmark file (see the errors above)"
    )
    Path("site.toml").write_text("[world\n", encoding="utf-8")
    assert main(["check", "p.nav", "--world", "site.toml"]) == 1
    assert "error[E301]: `site.toml` is not valid TOML" in capsys.readouterr().err
    assert main(["check", "p.nav", "--world", "p.nav"]) == 2
    assert "--world p.nav: give a world file (world.toml)" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv",
    [
        ["check", "nosuch.nav"],
        ["compile", "programs/office/mcs1.nav", "--from", "nosuch"],
        ["test", "programs/office", "--shard", "5/4"],
        ["roadmap", "--world", "nosuch"],
    ],
    ids=lambda argv: " ".join(argv[:2]),
)
@pytest.mark.parametrize("fmt", ["json", "sarif", "github"])
def test_a_usage_error_reaches_the_diagnostics_document(
    argv: list[str], fmt: str, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    assert main([*argv, "--error-format", fmt]) == 2
    out, err = capsys.readouterr()
    message = err.removeprefix("navlang: error: ").rstrip("\n")
    assert message != err and "\n" not in message  # one line for people, as without a format
    if fmt == "json":
        (problem,) = json.loads(out)["diagnostics"]
        assert (problem["code"], problem["severity"], problem["message"]) == (
            "E900",
            "error",
            message,
        )
    elif fmt == "sarif":
        (run,) = json.loads(out)["runs"]
        assert run["results"] == []  # code scanning refuses results without a location
        (invocation,) = run["invocations"]
        assert invocation["executionSuccessful"] is False
        (note,) = invocation["toolExecutionNotifications"]
        assert (note["descriptor"]["id"], note["message"]["text"]) == ("E900", message)
    else:
        assert out.startswith("::error title=navlang E900::") and out.count("\n") == 1


def test_a_usage_error_in_text_leaves_stdout_empty(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    assert main(["check", "nosuch.nav"]) == 2
    assert capsys.readouterr() == ("", "navlang: error: no such file or folder: nosuch.nav\n")


def test_a_failed_write_reaches_the_document_as_e901(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    # A folder that exists but takes no new files, even for root.
    if not Path("/proc/self").is_dir():
        pytest.skip("needs Linux's /proc")
    monkeypatch.chdir(ROOT)
    target = "/proc/self/p.path.json"
    argv = ["compile", "programs/office/mcs1.nav", "-o", target, "--error-format", "json"]
    assert main(argv) == 2
    (problem,) = json.loads(capsys.readouterr().out)["diagnostics"]
    assert problem["code"] == "E901" and target in problem["message"]
