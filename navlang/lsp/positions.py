"""LSP positions and navlang's.

navlang's spans are in the text as the front end reads it: without a leading byte order mark,
lines ending at LF (a CR before it is no part of the line; a bare CR is no line end), columns
counted in code points from 1. LSP positions are in the client's text as the client sent it:
a BOM there is its first character, lines end at CR LF, CR or LF, and columns count the code
units of the negotiated encoding (UTF-16 unless the client offers another) from 0. Characters
outside the Basic Multilingual Plane (emoji) are two UTF-16 units but one code point; CJK
characters are one of each.

Every function here takes `document`, the client's text (its `SourceFile`), and converts
between the two. Text without a BOM and without bare CRs has the same lines in both.
"""

from __future__ import annotations

import bisect
import functools
import re
from dataclasses import dataclass

from lsprotocol import types

from navlang.source import SourceFile, Span

# A line as LSP counts lines: only CR LF, CR and LF end one. `str.splitlines` also breaks at
# U+2028, U+0085, form feeds and others, which may sit in a comment or a quoted name.
_LINE = re.compile(r"[^\r\n]*(?:\r\n|\r|\n)|[^\r\n]+\Z")
_BARE_CR = re.compile(r"\r(?!\n)")
_BOM = "\ufeff"


def lsp_lines(text: str) -> list[str]:
    """The lines of `text` as LSP counts them, each with its line end."""
    return _LINE.findall(text)


def _units(character: str, encoding: str) -> int:
    code = ord(character)
    if encoding == types.PositionEncodingKind.Utf8:
        return 1 if code < 0x80 else 2 if code < 0x800 else 3 if code < 0x10000 else 4
    if encoding == types.PositionEncodingKind.Utf32:
        return 1
    return 2 if code >= 0x10000 else 1


def units(text: str, encoding: str) -> int:
    """The code units of `text` in the encoding."""
    return sum(_units(c, encoding) for c in text)


def to_units(line: str, column: int, encoding: str) -> int:
    """0-based code-unit offset of the 1-based code-point `column` of `line`."""
    return units(line[: max(0, column - 1)], encoding)


def to_column(line: str, count: int, encoding: str) -> int:
    """1-based code-point column of a 0-based code-unit offset (one inside a character, or
    past the line's end, gives the character's start, or the end)."""
    total = 0
    for index, character in enumerate(line):
        size = _units(character, encoding)
        if total + size > count:
            return index + 1
        total += size
    return len(line) + 1


@dataclass(frozen=True)
class _Lines:
    """Where the client's lines start in its text, for a text whose lines or first columns
    are not navlang's; `lead` is the length of the BOM before navlang's text (0 or 1)."""

    lead: int
    starts: tuple[int, ...]


# Keyed by the text (a string keeps its hash): the document and the files its diagnostics point
# into. An entry keeps its text alive, so only a few.
@functools.lru_cache(maxsize=4)
def _client_lines(text: str) -> _Lines | None:
    """None when the client's lines and columns are navlang's (no BOM, no bare CR)."""
    lead = 1 if text.startswith(_BOM) else 0
    if not lead and ("\r" not in text or _BARE_CR.search(text) is None):
        return None
    starts = [0]
    for line in lsp_lines(text):
        starts.append(starts[-1] + len(line))
    if text and not text.endswith(("\n", "\r")):
        starts.pop()  # the last line has no line end: no line starts after it
    return _Lines(lead, tuple(starts))


def same_lines(document: SourceFile) -> bool:
    """Whether the client's lines and columns are navlang's (no BOM, no bare CR): then a
    position's line is its span's line less one."""
    return _client_lines(document.text) is None


def _line_end(text: str, start: int, end: int) -> int:
    """The end of a line's text (before its line end) for the line `text[start:end]`."""
    while end > start and text[end - 1] in "\r\n":
        end -= 1
    return end


def position(document: SourceFile, line: int, column: int, encoding: str) -> types.Position:
    """The client's position of navlang's 1-based `line`:`column` in `document`."""
    lines = _client_lines(document.text)
    if lines is None:
        text = document.line_text(line)
        return types.Position(max(0, line - 1), to_units(text, column, encoding))
    # navlang's line `line` is the client text's line by LF, after the BOM on the first one.
    index = max(0, min(line, document.line_count) - 1)
    start = document.line_starts[index] + (lines.lead if index == 0 else 0)
    past = line > document.line_count
    width = 0 if past else len(document.line_text(line)) - (lines.lead if index == 0 else 0)
    offset = len(document.text) if past else start + min(max(0, column - 1), width)
    row = bisect.bisect_right(lines.starts, offset) - 1
    return types.Position(row, units(document.text[lines.starts[row] : offset], encoding))


def span_range(document: SourceFile, span: Span, encoding: str) -> types.Range:
    return types.Range(
        position(document, span.line, span.column, encoding),
        position(document, span.end_line, span.end_column, encoding),
    )


def from_position(document: SourceFile, where: types.Position, encoding: str) -> tuple[int, int]:
    """navlang's (1-based line, 1-based code-point column) of the client's position in
    `document`."""
    lines = _client_lines(document.text)
    if lines is None:
        line = where.line + 1
        return line, to_column(document.line_text(line), where.character, encoding)
    text = document.text
    if where.line >= len(lines.starts):
        offset = len(text)
    else:
        start = lines.starts[where.line]
        following = (
            lines.starts[where.line + 1] if where.line + 1 < len(lines.starts) else len(text)
        )
        shown = text[start : _line_end(text, start, following)]
        offset = start + to_column(shown, where.character, encoding) - 1
    offset = max(offset, lines.lead)  # on the BOM: the first character after it
    index = bisect.bisect_right(document.line_starts, offset) - 1
    column = offset - document.line_starts[index] + 1 - (lines.lead if index == 0 else 0)
    return index + 1, column


def line_start(document: SourceFile, line: int, encoding: str) -> types.Position:
    """The client's position where the text of its 0-based `line` begins: after a BOM on the
    first line, so an edit of the whole line keeps it."""
    if line == 0 and document.text.startswith(_BOM):
        return types.Position(0, _units(_BOM, encoding))
    return types.Position(line, 0)
