"""Renderers for diagnostics: text (rustc style), json, github annotations, sarif 2.1.0."""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from navlang.diagnostics import Diagnostic, Label, Severity
from navlang.files import ReadError, read_regular
from navlang.source import SourceFile

if TYPE_CHECKING:
    from navlang.sarif import Tool

FORMATS = ("text", "json", "github", "sarif")
SURROGATE = re.compile("[\ud800-\udfff]")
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
    # no-color.org: NO_COLOR turns colour off when it is set and not empty.
    return stream_is_tty and not os.environ.get("NO_COLOR") and os.environ.get("TERM") != "dumb"


def render(
    diagnostics: Sequence[Diagnostic],
    fmt: str,
    sources: Sources | None = None,
    *,
    colour: bool = False,
    omitted: int = 0,
    tool: Tool | None = None,
) -> str:
    """`tool` is SARIF's view of navlang (version, repository root, rule docs); without it,
    SARIF rules carry no docs and URIs are relative to the current folder's repository."""
    sources = sources or Sources()
    if fmt == "json":
        return utf8_text(render_json(diagnostics))
    if fmt == "github":
        return utf8_text(render_github(diagnostics))
    if fmt == "sarif":
        # SARIF's imports (json, hashlib, urllib) are kept off `check`'s start-up.
        from navlang.sarif import Tool, render_sarif, repository_root

        if tool is None:
            tool = Tool(version="0", root=repository_root(Path.cwd()), rules={})
        return render_sarif(diagnostics, tool, sources)
    return render_text(diagnostics, sources, colour=colour, omitted=omitted)


def utf8_text(text: str) -> str:
    """`text` with U+FFFD for each surrogate escape: a message naming a file whose name is not
    UTF-8 holds them, and a machine-read document must stay UTF-8 text."""
    return SURROGATE.sub("\ufffd", text)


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
        # Spans count code points; a terminal draws wide characters in two columns and
        # combining marks in none, so the marks are placed by drawn width.
        indent = terminal_width(shown[: start - 1])
        covered = shown[start - 1 : start - 1 + carets]
        drawn = terminal_width(covered)
        if covered and drawn == 0 and indent > 0:
            indent -= 1  # a lone combining mark is drawn on the character before it
        mark = ("^" if primary else "-") * max(1, drawn)
        style = _COLOURS[d.severity] if primary else _BLUE
        lines.append(f"{gutter} {bar}")
        lines.append(f"{_paint(str(span.line).rjust(width), _BLUE, colour)} {bar} {shown}")
        pointer = " " * indent + mark + (f" {label.message}" if label.message else "")
        lines.append(f"{gutter} {bar} {_paint(pointer, style, colour)}")
    for note in d.notes:
        lines.append(f"{gutter} = note: {note}")
    if d.help:
        lines.append(f"{gutter} = {_paint('help', _BOLD, colour)}: {d.help}")
    return ("\n".join(lines) + "\n").translate(_BIDI)


# Bidirectional controls reorder what a terminal shows after them (a right-to-left override
# in a name can make a line read as something else): shown as U+FFFD wherever text is shown.
_BIDI = dict.fromkeys(
    [0x061C, 0x200E, 0x200F, *range(0x202A, 0x202F), *range(0x2066, 0x206A)], 0xFFFD
)
# Control characters would garble the terminal; show them as their Unicode pictures (one
# column each, so carets still line up).
_VISIBLE = {c: 0x2400 + c for c in range(0x20)} | {0x7F: 0x2421} | _BIDI


def visible(text: str) -> str:
    """`text` with control characters as their pictures and bidirectional controls as U+FFFD,
    for a line of human output that names a file (a name may hold a newline)."""
    return text.translate(_VISIBLE)


_MAX_SHOWN = 120
_CONTEXT = 40


def terminal_width(text: str) -> int:
    """Columns `text` takes on a terminal: East Asian wide and fullwidth characters two,
    combining marks and zero-width format characters (ZWJ, ZWNJ, BOM) none, others one."""
    import unicodedata  # only on the text path, and only when a line is shown

    total = 0
    for c in text:
        if c.isascii():
            total += 1
        elif unicodedata.combining(c) or unicodedata.category(c) in ("Mn", "Me", "Cf"):
            continue
        elif unicodedata.east_asian_width(c) in ("W", "F"):
            total += 2
        else:
            total += 1
    return total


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


def github_properties(d: Diagnostic) -> list[tuple[str, str]]:
    """The annotation's properties, unescaped. GitHub's columns are 1-based and both ends
    inclusive (like the checks API's `start_column`/`end_column`), so the last column is the
    span's exclusive end minus one; a span over several lines gives `line`/`endLine` only,
    since the runner would apply the columns to both lines. `file` is absolute: the runner
    makes a path under the workspace relative to it but reads a relative one from the
    repository root, which is wrong whenever navlang ran in a subfolder."""
    props = []
    if d.path:
        props.append(("file", os.path.abspath(d.path)))
    if d.primary:
        s = d.primary.span
        props.append(("line", str(s.line)))
        if s.end_line == s.line:
            props += [("col", str(s.column)), ("endColumn", str(max(s.column, s.end_column - 1)))]
        props.append(("endLine", str(s.end_line)))
    props.append(("title", f"navlang {d.code}"))
    return props


def render_github(diagnostics: Sequence[Diagnostic]) -> str:
    out = []
    for d in diagnostics:
        kind = {"error": "error", "warning": "warning", "note": "notice"}[d.severity.value]
        props = ",".join(f"{key}={_gh_property(value)}" for key, value in github_properties(d))
        out.append(f"::{kind} {props}::{_gh_data(d.plain_text())}")
    return "".join(line + "\n" for line in out)
