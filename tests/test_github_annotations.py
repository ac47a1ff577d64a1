"""GitHub workflow annotations read back by the runner's own rules: `ActionCommand.TryParseV2`
and its unescaping in actions/runner (src/Runner.Common/ActionCommand.cs), ported here, so
names holding `%`, `,`, `:`, `=`, `::` and newlines come back exactly; columns are 1-based and
inclusive (DECISIONS Round 2), and a span over several lines gives lines only."""

from __future__ import annotations

import os

import pytest

from navlang.diagnostics import Severity, diagnostic
from navlang.report import render
from navlang.source import Span

COMMANDS = {"error", "warning", "notice"}
# The runner's unescape tables, in its order (`%25` last, so `%253A` stays `%3A`).
PROPERTY_UNESCAPES = [("%0D", "\r"), ("%0A", "\n"), ("%3A", ":"), ("%2C", ","), ("%25", "%")]
DATA_UNESCAPES = [("%0D", "\r"), ("%0A", "\n"), ("%25", "%")]


def _unescape(text: str, table: list[tuple[str, str]]) -> str:
    for escaped, token in table:
        text = text.replace(escaped, token)
    return text


def parse_v2(line: str) -> tuple[str, dict[str, str], str] | None:
    """The runner's TryParseV2: `::command k=v,k=v::data`, or None when it is not a command."""
    message = line.lstrip()
    if not message.startswith("::"):
        return None
    end = message.find("::", 2)
    if end < 0:
        return None
    info = message[2:end]
    space = info.find(" ")
    name = info if space < 0 else info[:space]
    if name not in COMMANDS:
        return None
    properties: dict[str, str] = {}
    if space > 0:
        for item in (p for p in info[space + 1 :].strip().split(",") if p):
            pair = [p for p in item.split("=", 1) if p]
            if len(pair) == 2:
                properties[pair[0].lower()] = _unescape(pair[1], PROPERTY_UNESCAPES)
    return name, properties, _unescape(message[end + 2 :], DATA_UNESCAPES)


def _one(file: str, message: str, span: Span | None = None, help: str | None = None):  # type: ignore[no-untyped-def]
    d = diagnostic(Severity.ERROR, "E201", message, span, help=help, file=None if span else file)
    text = render([d], "github")
    assert text.endswith("\n") and text.count("\n") == 1  # one workflow command per line
    parsed = parse_v2(text.rstrip("\n"))
    assert parsed is not None, text
    return parsed


NAMES = [
    "plain.nav",
    "50%25 done%.nav",
    "a,b=c.nav",
    "x:y::z.nav",
    "new\nline\r.nav",
    "café 名前.nav",
    "%0A%3A%2C%25.nav",  # text that looks escaped already
]


@pytest.mark.parametrize("name", NAMES)
def test_file_name_and_message_round_trip_through_the_runner(name: str) -> None:
    message = f"unknown landmark `{name}`: 100%, a::b\r\nnext"
    command, props, data = _one(name, message, Span(name, 2, 3, 2, 7), help="did you mean x?")
    assert command == "error"
    # Absolute: the runner makes it relative to the workspace (IssueCommandExtension).
    assert props["file"] == os.path.abspath(name) and props["title"] == "navlang E201"
    assert data == message + "\nhelp: did you mean x?"


def test_notes_and_help_follow_the_message_on_their_own_lines() -> None:
    d = diagnostic(
        Severity.WARNING,
        "W521",
        "drives through a wall",
        Span("p.nav", 2, 1, 2, 8),
        notes=["first blocked cell at (2.05, 0.55)", "driven 2 times"],
        help="set drop_pose_edges_through_obstacles",
    )
    _, _, data = parse_v2(render([d], "github").rstrip("\n"))  # type: ignore[misc]
    assert data.splitlines() == [
        "drives through a wall",
        "note: first blocked cell at (2.05, 0.55)",
        "note: driven 2 times",
        "help: set drop_pose_edges_through_obstacles",
    ]


def test_single_line_columns_are_inclusive() -> None:
    # Columns 3..6 hold the four characters of the span [3, 7).
    _, props, _ = _one("p.nav", "m", Span("p.nav", 2, 3, 2, 7))
    assert (props["line"], props["col"], props["endline"], props["endcolumn"]) == (
        "2",
        "3",
        "2",
        "6",
    )
    _, props, _ = _one("p.nav", "m", Span("p.nav", 4, 5, 4, 5))  # an empty span: one column
    assert (props["col"], props["endcolumn"]) == ("5", "5")


def test_a_multi_line_span_gives_lines_only() -> None:
    _, props, _ = _one("p.nav", "m", Span("p.nav", 2, 3, 5, 2))
    assert (props["line"], props["endline"]) == ("2", "5")
    assert "col" not in props and "endcolumn" not in props


def test_a_file_without_a_span_and_no_file_at_all() -> None:
    _, props, _ = _one("w,1.toml", "cannot read")
    assert props == {"file": os.path.abspath("w,1.toml"), "title": "navlang E201"}
    text = render([diagnostic(Severity.WARNING, "W402", "m")], "github")
    assert parse_v2(text.rstrip("\n")) == ("warning", {"title": "navlang W402"}, "m")
