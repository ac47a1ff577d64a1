"""LSP positions and navlang's: LSP counts a line's characters in the code units of the
negotiated encoding (UTF-16 unless the client offers another), navlang in code points from 1.
Characters outside the Basic Multilingual Plane (emoji) are two UTF-16 units but one code point;
CJK characters are one of each."""

from __future__ import annotations

from lsprotocol import types

from navlang.source import SourceFile, Span


def _units(character: str, encoding: str) -> int:
    code = ord(character)
    if encoding == types.PositionEncodingKind.Utf8:
        return 1 if code < 0x80 else 2 if code < 0x800 else 3 if code < 0x10000 else 4
    if encoding == types.PositionEncodingKind.Utf32:
        return 1
    return 2 if code >= 0x10000 else 1


def to_units(line: str, column: int, encoding: str) -> int:
    """0-based code-unit offset of the 1-based code-point `column` of `line`."""
    return sum(_units(c, encoding) for c in line[: max(0, column - 1)])


def to_column(line: str, units: int, encoding: str) -> int:
    """1-based code-point column of a 0-based code-unit offset (one inside a character, or
    past the line's end, gives the character's start, or the end)."""
    count = 0
    for index, character in enumerate(line):
        size = _units(character, encoding)
        if count + size > units:
            return index + 1
        count += size
    return len(line) + 1


def position(source: SourceFile, line: int, column: int, encoding: str) -> types.Position:
    text = source.line_text(line)
    return types.Position(max(0, line - 1), to_units(text, column, encoding))


def span_range(source: SourceFile, span: Span, encoding: str) -> types.Range:
    return types.Range(
        position(source, span.line, span.column, encoding),
        position(source, span.end_line, span.end_column, encoding),
    )


def from_position(source: SourceFile, where: types.Position, encoding: str) -> tuple[int, int]:
    """(1-based line, 1-based code-point column) of an LSP position."""
    line = where.line + 1
    return line, to_column(source.line_text(line), where.character, encoding)
