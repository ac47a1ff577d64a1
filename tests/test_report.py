"""The diagnostic renderers: text layout, colour rules, github escaping, sarif and json."""

from __future__ import annotations

import json
import os

import pytest

from navlang.diagnostics import Label, error, warning
from navlang.report import Sources, render, render_text, use_colour
from navlang.source import SourceFile, Span

SOURCE = SourceFile("dir/p.nav", "start at door\n\tgo to pilar\n")
SOURCES = Sources({SOURCE.name: SOURCE})


def _unknown() -> object:
    return error(
        "E201",
        "unknown landmark `pilar`",
        SOURCE.span(21, 26),
        "not in the landmark file",
        secondary=[Label(Span("lm.yaml", 3, 3, 3, 9), "`pillar` is defined here")],
        notes=["names are case-sensitive"],
        help="did you mean `pillar`?",
    )


def test_text_layout_with_tab_secondary_note_and_help() -> None:
    text = render_text([_unknown()], SOURCES)  # type: ignore[list-item]
    assert text == (
        "error[E201]: unknown landmark `pilar`\n"
        " --> dir/p.nav:2:8\n"
        "  |\n"
        "2 |  go to pilar\n"
        "  |        ^^^^^ not in the landmark file\n"
        " ::: lm.yaml:3:3\n"
        "  = `pillar` is defined here\n"
        "  = note: names are case-sensitive\n"
        "  = help: did you mean `pillar`?\n"
    )


def test_control_characters_are_shown_visibly_and_long_lines_are_cut() -> None:
    source = SourceFile("p.nav", "go to a\x00b\n" + "x" * 300 + " go to\n")
    sources = Sources({"p.nav": source})
    nul = render_text([error("E011", "nul", source.span(7, 8), "here")], sources)
    assert "1 | go to a\u2400b\n" in nul and "  |        ^ here" in nul
    at = len("go to a\x00b\n") + 300 + len(" go to")  # the end of line 2
    cut = render_text([error("E001", "long", source.span(at, at + 1), "here")], sources)
    line = next(x for x in cut.splitlines() if x.startswith("2 | "))
    pointer = next(x for x in cut.splitlines() if x.endswith("^ here"))
    assert line.startswith("2 | ...x") and len(line) < 140
    assert pointer.index("^") == len(line) and line.endswith(" go to")


def test_bidirectional_controls_and_invisible_characters_are_shown_as_what_they_are() -> None:
    # A right-to-left override would make the terminal show the rest of the line reversed.
    source = SourceFile("p.nav", "go to \u202eab\n")
    shown = render_text(
        [error("E201", "unknown landmark `\u202eab`", source.span(6, 9), "here")],
        Sources({"p.nav": source}),
    )
    assert "\u202e" not in shown and "unknown landmark `\ufffdab`" in shown
    assert "1 | go to \ufffdab\n" in shown and "  |       ^^^ here" in shown
    from navlang.lang.pipeline import front_end

    for text, named, fix in [
        ("go\u00a0to a\n", "U+00A0 (no-break space)", "replace it with a plain space"),
        ("go to\u200b a\n", "U+200B (zero width space)", "delete it: it is invisible"),
    ]:
        (found,) = front_end(SourceFile("p.nav", text)).diagnostics
        assert found.message == f"unexpected character {named}"
        assert found.help is not None and found.help.startswith(fix)


def test_colour_only_on_a_tty_without_no_color(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("NO_COLOR", raising=False)
    monkeypatch.setenv("TERM", "xterm")
    assert use_colour(True) and not use_colour(False)
    monkeypatch.setenv("NO_COLOR", "")  # no-color.org: an empty value does not count
    assert use_colour(True)
    monkeypatch.setenv("NO_COLOR", "1")
    assert not use_colour(True)
    painted = render([_unknown()], "text", SOURCES, colour=True)  # type: ignore[list-item]
    assert "\x1b[1;31merror[E201]" in painted


def test_github_annotations_escape_properties_and_data() -> None:
    d = warning("W101", "50% done, a:b\nnext", Span("a,b:c.nav", 2, 3, 2, 7), help="x")
    here = os.getcwd().replace("%", "%25").replace(":", "%3A").replace(",", "%2C")
    assert render([d], "github") == (
        f"::warning file={here}/a%2Cb%3Ac.nav,line=2,col=3,endColumn=6,endLine=2,"
        "title=navlang W101::50%25 done, a:b%0Anext%0Ahelp: x\n"
    )


def test_sarif_and_json_carry_positions_and_related_locations() -> None:
    sarif = json.loads(render([_unknown()], "sarif"))  # type: ignore[list-item]
    run = sarif["runs"][0]
    assert sarif["version"] == "2.1.0" and run["columnKind"] == "unicodeCodePoints"
    result = run["results"][0]
    region = result["locations"][0]["physicalLocation"]["region"]
    assert (region["startLine"], region["startColumn"], region["endColumn"]) == (2, 8, 13)
    assert result["relatedLocations"][0]["physicalLocation"]["artifactLocation"]["uri"] == "lm.yaml"
    payload = json.loads(render([_unknown()], "json"))  # type: ignore[list-item]
    only = payload["diagnostics"][0]
    assert payload["format"] == "navlang.diagnostics/1" and only["primary"]["column"] == 8
    assert only["secondary"][0]["file"] == "lm.yaml"
