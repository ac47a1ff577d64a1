"""SARIF as GitHub code scanning reads it: valid against the SARIF 2.1.0 schema (draft-04,
with its `uri`/`uri-reference` formats checked) for every code navlang can emit and for file
names that need percent-encoding; locations relative to the repository root; rules with their
docs; fingerprints that survive unrelated edits."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from urllib.parse import unquote, unquote_to_bytes, urlsplit

import pytest

from navlang.cli import main
from navlang.cli.common import sarif_tool
from navlang.codes import all_codes
from navlang.diagnostics import Label, Severity, diagnostic
from navlang.report import render
from navlang.sarif import github_anchor
from navlang.source import Span

ROOT = Path(__file__).resolve().parent.parent
SCHEMA = ROOT.parent / "shared" / "schemas" / "sarif" / "sarif-schema-2.1.0.json"
AWKWARD_NAMES = [
    "plain.nav",
    "with space.nav",
    "50%.nav",
    "a,b.nav",
    "c:d.nav",
    "café/名前.nav",
    "#hash?query.nav",
]


@pytest.fixture(scope="module")
def validator():  # type: ignore[no-untyped-def]
    jsonschema = pytest.importorskip("jsonschema")
    if not SCHEMA.is_file():
        pytest.skip("../shared/schemas is not present")
    checker = jsonschema.FormatChecker()
    # Without rfc3986-validator these formats are silently not checked: fail, do not pass.
    assert {"uri", "uri-reference"} <= set(checker.checkers), "install rfc3986-validator"
    schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
    return jsonschema.Draft4Validator(schema, format_checker=checker)


def _errors(validator, log: dict) -> list[str]:  # type: ignore[no-untyped-def]
    """The schema's complaints, and code scanning's own rule on top of it: its upload refuses
    a result without a location ("locationFromSarifResult: expected at least one location")."""
    found = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(log)]
    for run in log["runs"]:
        for i, result in enumerate(run["results"]):
            if not result.get("locations"):
                found.append(f"result {i} ({result['ruleId']}) has no location")
    return found


def _every_code(file: str) -> list:  # type: ignore[type-arg]
    out = []
    for code in all_codes():
        severity = Severity.ERROR if code.startswith("E") else Severity.WARNING
        out.append(
            diagnostic(
                severity,
                code,
                f"the {code} problem, 100% sure: a, b",
                Span(file, 3, 2, 3, 9),
                "here",
                secondary=[Label(Span("landmarks.yaml", 4, 3, 5, 1), "defined here")],
                notes=["a note"],
                help="a fix",
            )
        )
    out.append(diagnostic(Severity.ERROR, "E300", "cannot read", file=file))
    out.append(diagnostic(Severity.ERROR, "E402", "no world anywhere"))
    return out


@pytest.mark.parametrize("name", AWKWARD_NAMES)
def test_every_code_in_every_kind_of_file_name_is_valid(validator, name: str) -> None:  # type: ignore[no-untyped-def]
    log = json.loads(render(_every_code(name), "sarif", tool=sarif_tool()))
    assert _errors(validator, log) == []
    results = log["runs"][0]["results"]
    location = results[0]["locations"][0]["physicalLocation"]["artifactLocation"]
    assert location["uriBaseId"] == "%SRCROOT%"
    assert unquote(location["uri"]) == name  # the tests run in the repository root
    assert urlsplit(location["uri"]).path == location["uri"]  # no scheme, query or fragment


def test_rules_and_driver_carry_what_code_scanning_shows(validator) -> None:  # type: ignore[no-untyped-def]
    log = json.loads(render(_every_code("p.nav"), "sarif", tool=sarif_tool()))
    driver = log["runs"][0]["tool"]["driver"]
    assert driver["name"] == "navlang" and driver["informationUri"].startswith("https://")
    assert re.fullmatch(r"\d+\.\d+\.\d+", driver["semanticVersion"]) and driver["version"]
    headings = {
        github_anchor(line.removeprefix("### "))
        for line in (ROOT / "docs" / "errors.md").read_text(encoding="utf-8").splitlines()
        if line.startswith("### ")
    }
    assert [rule["id"] for rule in driver["rules"]] == sorted(all_codes())
    for rule in driver["rules"]:
        for key in ("shortDescription", "fullDescription", "help"):
            assert rule[key]["text"], (rule["id"], key)
        assert rule["defaultConfiguration"]["level"] == (
            "error" if rule["id"].startswith("E") else "warning"
        )
        page, anchor = rule["helpUri"].split("#")
        assert page.endswith("/docs/errors.md") and unquote(anchor) in headings, rule["id"]
    for result in log["runs"][0]["results"]:
        assert driver["rules"][result["ruleIndex"]]["id"] == result["ruleId"]


def test_github_anchor_follows_githubs_slugs() -> None:
    assert github_anchor("E201: unknown landmark") == "e201-unknown-landmark"
    assert github_anchor("E340: invalid `map_from_world`") == "e340-invalid-map_from_world"
    assert github_anchor("W102: `loop 1` runs once") == "w102-loop-1-runs-once"


def _repository(tmp_path: Path) -> Path:
    (tmp_path / ".git").mkdir()
    program = tmp_path / "programs" / "my tour, 2%.nav"
    program.parent.mkdir()
    program.write_text("start at door\ngo to\n", encoding="utf-8")
    return program


def test_uris_are_relative_to_the_repository_root_from_any_folder(
    validator, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:  # type: ignore[no-untyped-def]
    program = _repository(tmp_path)
    seen = []
    for folder, argv in (
        (tmp_path, "programs/my tour, 2%.nav"),
        (program.parent, "my tour, 2%.nav"),
        (tmp_path.parent, str(program)),
    ):
        monkeypatch.chdir(folder)
        assert main(["check", argv, "--format", "sarif"]) == 1
        log = json.loads(capsys.readouterr().out)
        assert _errors(validator, log) == []
        run = log["runs"][0]
        root = tmp_path if folder != tmp_path.parent else tmp_path.parent
        assert run["originalUriBaseIds"]["%SRCROOT%"]["uri"] == root.as_uri() + "/"
        seen.append(run["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"])
    # Outside the repository (the last run's current folder) the root is that folder.
    assert (
        seen[0] == seen[1] == {"uri": "programs/my%20tour%2C%202%25.nav", "uriBaseId": "%SRCROOT%"}
    )
    assert unquote(seen[2]["uri"]) == f"{tmp_path.name}/programs/my tour, 2%.nav"


def _fingerprints(program: Path, capsys: pytest.CaptureFixture[str]) -> list[str]:
    main(["check", str(program), "--format", "sarif"])
    results = json.loads(capsys.readouterr().out)["runs"][0]["results"]
    return [r["partialFingerprints"]["navlang/v1"] for r in results]


def test_fingerprints_survive_unrelated_edits_and_tell_repeats_apart(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = tmp_path / "world.toml"
    world.write_text('[world]\nposegraph = "p.g2o"\nlandmarks = "l.yaml"\n', encoding="utf-8")
    (tmp_path / "p.g2o").write_text("VERTEX_SE2 0 0 0 0\n", encoding="utf-8")
    (tmp_path / "l.yaml").write_text("landmarks:\n  door:\n    node: 0\n", encoding="utf-8")
    program = tmp_path / "p.nav"
    program.write_text("start at door\ngo to dor\ngo to sink\ngo to dor\n", encoding="utf-8")
    before = _fingerprints(program, capsys)
    assert len(before) == len(set(before)) == 3
    assert before[0].split(":")[0] == before[2].split(":")[0]  # the same mistake twice
    program.write_text(
        "# a comment\n\nstart at door\ngo to dor\ngo to sink\ngo to dor\n", encoding="utf-8"
    )
    assert _fingerprints(program, capsys) == before
    program.write_text("start at door\ngo to dor\ngo to sinks\ngo to dor\n", encoding="utf-8")
    after = _fingerprints(program, capsys)
    assert after[0] == before[0] and after[2] == before[2] and after[1] != before[1]


@pytest.mark.parametrize(
    "text", [b"start at door\ngo to\n", b"start at \xff door\n"], ids=["syntax", "not-utf8"]
)
def test_a_file_name_that_is_not_utf8_gets_a_uri_of_its_bytes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, text: bytes
) -> None:
    name = b"bad\xffname.nav"
    try:
        with open(os.path.join(os.fsencode(tmp_path), name), "wb") as file:
            file.write(text)
    except (OSError, UnicodeError):
        pytest.skip("this file system refuses a file name that is not UTF-8")
    (tmp_path / ".git").mkdir()
    monkeypatch.chdir(tmp_path)
    assert main(["check", ".", "--format", "sarif"]) == 1
    out = capsys.readouterr().out
    log = json.loads(out.encode("utf-8"))  # strict: the log is UTF-8 text
    (result,) = log["runs"][0]["results"]
    location = result["locations"][0]["physicalLocation"]["artifactLocation"]
    assert location["uriBaseId"] == "%SRCROOT%"
    assert unquote_to_bytes(location["uri"]) == name


@pytest.mark.parametrize(
    "flags",
    [
        ["--format", "sarif", "--error-format", "json"],
        ["--error-format", "json", "--format", "sarif"],
    ],
)
def test_two_different_diagnostic_formats_are_a_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], flags: list[str]
) -> None:
    program = tmp_path / "p.nav"
    program.write_text("start at door\n", encoding="utf-8")
    with pytest.raises(SystemExit) as exit_:
        main(["check", str(program), *flags])
    captured = capsys.readouterr()
    assert exit_.value.code == 2 and captured.out == ""
    assert (
        "json conflicts with sarif" in captured.err or "sarif conflicts with json" in captured.err
    )


def test_the_same_diagnostic_format_twice_is_fine(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    program = tmp_path / "p.nav"
    program.write_text("start at door\n", encoding="utf-8")
    assert main(["check", str(program), "--format", "sarif", "--error-format", "sarif"]) == 0
    assert json.loads(capsys.readouterr().out)["runs"][0]["results"] == []


@pytest.mark.parametrize("fmt", ["json", "github"])
def test_json_and_github_diagnostics_stay_utf8_for_a_name_that_is_not(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, fmt: str
) -> None:
    try:
        with open(os.path.join(os.fsencode(tmp_path), b"bad\xffname.nav"), "wb") as file:
            file.write(b"go to\n")
    except (OSError, UnicodeError):
        pytest.skip("this file system refuses a file name that is not UTF-8")
    monkeypatch.chdir(tmp_path)
    assert main(["check", ".", "--format", fmt]) == 1
    out = capsys.readouterr().out
    assert "bad\ufffdname.nav" in out.encode("utf-8").decode("utf-8")  # strict both ways


def test_a_problem_with_no_file_is_a_notification_of_the_run(validator) -> None:  # type: ignore[no-untyped-def]
    problems = [
        diagnostic(Severity.ERROR, "E201", "unknown landmark", Span("p.nav", 1, 1, 1, 5), "here"),
        diagnostic(Severity.ERROR, "E402", "no world anywhere"),
        diagnostic(Severity.WARNING, "W620", "drawn with the built-in font"),
    ]
    log = json.loads(render(problems, "sarif", tool=sarif_tool()))
    assert _errors(validator, log) == []
    run = log["runs"][0]
    assert [r["ruleId"] for r in run["results"]] == ["E201"]
    assert [rule["id"] for rule in run["tool"]["driver"]["rules"]] == ["E201"]
    (invocation,) = run["invocations"]
    assert invocation["executionSuccessful"] is False
    assert [
        (n["descriptor"]["id"], n["level"]) for n in invocation["toolExecutionNotifications"]
    ] == [
        ("E402", "error"),
        ("W620", "warning"),
    ]
    only_a_warning = json.loads(render(problems[2:], "sarif", tool=sarif_tool()))
    assert only_a_warning["runs"][0]["invocations"][0]["executionSuccessful"] is True
    assert (
        "invocations" not in json.loads(render(problems[:1], "sarif", tool=sarif_tool()))["runs"][0]
    )
