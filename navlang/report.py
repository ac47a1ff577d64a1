"""Renderers for diagnostics: text (rustc style), json, github annotations, sarif 2.1.0."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from navlang.diagnostics import Diagnostic, Label, Severity
from navlang.files import ReadError, read_regular
from navlang.source import SourceFile

FORMATS = ("text", "json", "github", "sarif")
# The program size limit (navlang.lang.reader): no snippet comes from a larger file.
SNIPPET_LIMIT = 4 * 2**20

_COLOURS = {
    Severity.ERROR: "\x1b[1;31m",
    Severity.WARNING: "\x1b[1;33m",
    Severity.NOTE: "\x1b[1;36m",
}
_BOLD = "\x1b[1m"
_BLUE = "\x1b[1;34m"
_RESET = "\x1b[0m"


class Sources:
    """Source text by file name: the files the run parsed, else read from disk on demand."""

    def __init__(self, files: Mapping[str, SourceFile] | None = None) -> None:
        self._files: dict[str, SourceFile | None] = dict(files or {})

    def add(self, source: SourceFile) -> None:
        self._files[source.name] = source

    def withhold(self, name: str) -> None:
        """Show no snippets of `name` (a file that is not the one the diagnostics are about)."""
        self._files[name] = None

    def get(self, name: str) -> SourceFile | None:
        if name not in self._files:
            try:
                # Only a regular file under the program size limit: a name in a diagnostic
                # may come from a graph JSON, and a FIFO or device there must not hang us.
                data = read_regular(Path(name), SNIPPET_LIMIT)
            except (ReadError, ValueError):
                self._files[name] = None
            else:
                self._files[name] = SourceFile(name, data.decode("utf-8", "replace"))
        return self._files[name]


def use_colour(stream_is_tty: bool) -> bool:
    return stream_is_tty and "NO_COLOR" not in os.environ and os.environ.get("TERM") != "dumb"


def render(
    diagnostics: Sequence[Diagnostic],
    fmt: str,
    sources: Sources | None = None,
    *,
    colour: bool = False,
    omitted: int = 0,
) -> str:
    sources = sources or Sources()
    if fmt == "json":
        return render_json(diagnostics)
    if fmt == "github":
        return render_github(diagnostics)
    if fmt == "sarif":
        return render_sarif(diagnostics)
    return render_text(diagnostics, sources, colour=colour, omitted=omitted)


# --- text -------------------------------------------------------------------------------


def render_text(
    diagnostics: Sequence[Diagnostic], sources: Sources, *, colour: bool = False, omitted: int = 0
) -> str:
    out = [_text_one(d, sources, colour) for d in diagnostics]
    if omitted:
        out.append(f"note: {omitted} more diagnostics not shown\n")
    return "\n".join(out)


def _paint(text: str, style: str, colour: bool) -> str:
    return f"{style}{text}{_RESET}" if colour else text


def _text_one(d: Diagnostic, sources: Sources, colour: bool) -> str:
    head = _paint(f"{d.severity.value}[{d.code}]", _COLOURS[d.severity], colour)
    lines = [f"{head}: {_paint(d.message, _BOLD, colour) if colour else d.message}"]
    labels = [d.primary] if d.primary else []
    labels += list(d.secondary)
    width = max((len(str(label.span.line)) for label in labels), default=1)
    gutter = " " * width
    bar = _paint("|", _BLUE, colour)
    if d.primary is None and d.file:
        lines.append(f"{gutter}{_paint('-->', _BLUE, colour)} {d.file}")
    for index, label in enumerate(labels):
        primary = index == 0 and d.primary is not None
        span = label.span
        arrow = "-->" if primary else ":::"
        where = f"{span.file}:{span.line}:{span.column}"
        lines.append(f"{gutter}{_paint(arrow, _BLUE, colour)} {where}")
        source = sources.get(span.file)
        text = source.line_text(span.line) if source else ""
        if not text:
            if label.message:
                lines.append(f"{gutter} = {label.message}")
            continue
        shown = text.expandtabs(1).translate(_VISIBLE)
        end = span.end_column if span.end_line == span.line else len(shown) + 1
        start = min(max(span.column, 1), len(shown) + 1)
        carets = max(1, min(end, len(shown) + 1) - start)
        shown, start, carets = _window(shown, start, carets)
        mark = ("^" if primary else "-") * carets
        style = _COLOURS[d.severity] if primary else _BLUE
        lines.append(f"{gutter} {bar}")
        lines.append(f"{_paint(str(span.line).rjust(width), _BLUE, colour)} {bar} {shown}")
        pointer = " " * (start - 1) + mark + (f" {label.message}" if label.message else "")
        lines.append(f"{gutter} {bar} {_paint(pointer, style, colour)}")
    for note in d.notes:
        lines.append(f"{gutter} = note: {note}")
    if d.help:
        lines.append(f"{gutter} = {_paint('help', _BOLD, colour)}: {d.help}")
    return "\n".join(lines) + "\n"


# Control characters would garble the terminal; show them as their Unicode pictures (one
# column each, so carets still line up).
_VISIBLE = {c: 0x2400 + c for c in range(0x20)} | {0x7F: 0x2421}
_MAX_SHOWN = 120
_CONTEXT = 40


def _window(text: str, start: int, carets: int) -> tuple[str, int, int]:
    """Cut a long source line to the part around the span, marked with `...`."""
    if len(text) <= _MAX_SHOWN:
        return text, start, carets
    first = max(0, start - 1 - _CONTEXT)
    last = min(len(text), first + _MAX_SHOWN)
    cut = ("..." if first else "") + text[first:last] + ("..." if last < len(text) else "")
    offset = start - first + (3 if first else 0)
    return cut, offset, max(1, min(carets, last - (start - 1)))


def summary_line(errors: int, warnings: int) -> str:
    parts = []
    if errors:
        parts.append(f"{errors} error{'s' if errors != 1 else ''}")
    if warnings:
        parts.append(f"{warnings} warning{'s' if warnings != 1 else ''}")
    return ", ".join(parts)


# --- json ------------------------------------------------------------------------------


def _label_json(label: Label) -> dict[str, object]:
    s = label.span
    return {
        "file": s.file,
        "line": s.line,
        "column": s.column,
        "end_line": s.end_line,
        "end_column": s.end_column,
        "message": label.message,
    }


def diagnostic_json(d: Diagnostic) -> dict[str, object]:
    return {
        "code": d.code,
        "severity": d.severity.value,
        "message": d.message,
        "file": d.path,
        "primary": _label_json(d.primary) if d.primary else None,
        "secondary": [_label_json(label) for label in d.secondary],
        "notes": list(d.notes),
        "help": d.help,
    }


def render_json(diagnostics: Sequence[Diagnostic]) -> str:
    import json  # only the json and sarif formats need it; keep it off the start-up path

    payload = {
        "format": "navlang.diagnostics/1",
        "diagnostics": [diagnostic_json(d) for d in diagnostics],
    }
    return json.dumps(payload, indent=2, ensure_ascii=False) + "\n"


# --- github ----------------------------------------------------------------------------


def _gh_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _gh_property(text: str) -> str:
    return _gh_data(text).replace(":", "%3A").replace(",", "%2C")


def render_github(diagnostics: Sequence[Diagnostic]) -> str:
    out = []
    for d in diagnostics:
        kind = {"error": "error", "warning": "warning", "note": "notice"}[d.severity.value]
        props = []
        if d.path:
            props.append(f"file={_gh_property(d.path)}")
        if d.primary:
            s = d.primary.span
            props += [f"line={s.line}", f"col={s.column}", f"endLine={s.end_line}"]
            if s.end_line == s.line:
                props.append(f"endColumn={s.end_column}")
        props.append(f"title={_gh_property(f'navlang {d.code}')}")
        body = d.message
        if d.help:
            body += f"\nhelp: {d.help}"
        out.append(f"::{kind} {','.join(props)}::{_gh_data(body)}")
    return "".join(line + "\n" for line in out)


# --- sarif -----------------------------------------------------------------------------


def _sarif_location(label: Label) -> dict[str, object]:
    s = label.span
    location: dict[str, object] = {
        "physicalLocation": {
            "artifactLocation": {"uri": Path(s.file).as_posix()},
            "region": {
                "startLine": s.line,
                "startColumn": s.column,
                "endLine": s.end_line,
                "endColumn": s.end_column,
            },
        }
    }
    if label.message:
        location["message"] = {"text": label.message}
    return location


def render_sarif(diagnostics: Sequence[Diagnostic]) -> str:
    import json

    rule_ids = sorted({d.code for d in diagnostics})
    results = []
    for d in diagnostics:
        text = d.message + (f"\nhelp: {d.help}" if d.help else "")
        result: dict[str, object] = {
            "ruleId": d.code,
            "ruleIndex": rule_ids.index(d.code),
            "level": d.severity.value,
            "message": {"text": text},
        }
        if d.primary:
            result["locations"] = [_sarif_location(d.primary)]
        elif d.file:
            result["locations"] = [
                {"physicalLocation": {"artifactLocation": {"uri": Path(d.file).as_posix()}}}
            ]
        if d.secondary:
            result["relatedLocations"] = [
                {"id": i, **_sarif_location(label)} for i, label in enumerate(d.secondary)
            ]
        results.append(result)
    log = {
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [
            {
                "tool": {
                    "driver": {
                        "name": "navlang",
                        "rules": [{"id": code} for code in rule_ids],
                    }
                },
                "columnKind": "unicodeCodePoints",
                "results": results,
            }
        ],
    }
    return json.dumps(log, indent=2, ensure_ascii=False) + "\n"
