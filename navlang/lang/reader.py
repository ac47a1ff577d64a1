"""Reading a program file: size limit before reading, UTF-8 and NUL checks with line numbers."""

from __future__ import annotations

from pathlib import Path

from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.source import SourceFile

MAX_BYTES = 4 * 2**20


def read_source(path: Path, display: str, max_bytes: int = MAX_BYTES) -> SourceFile:
    """The file's text as a `SourceFile` named `display` (the path as the user gave it).
    Raises `DiagnosticError` for a file over `max_bytes`, invalid UTF-8 or NUL bytes, and
    `OSError` when the file cannot be read at all."""
    with path.open("rb") as handle:
        data = handle.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise DiagnosticError([too_large(display, max_bytes)])
    return decode(data, display)


def too_large(display: str, max_bytes: int) -> Diagnostic:
    return error(
        "E020",
        f"program is larger than {_size(max_bytes)}",
        file=display,
        help="split the program, or use loops instead of repeated statements",
    )


def decode(data: bytes, display: str) -> SourceFile:
    """Bytes -> SourceFile, or `DiagnosticError` for invalid UTF-8 or NUL bytes."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        line_start = data.rfind(b"\n", 0, exc.start) + 1
        column = len(data[line_start : exc.start].decode("utf-8", "replace")) + 1
        raise DiagnosticError(
            [
                error(
                    "E010",
                    f"`{display}` is not UTF-8 text: byte 0x{data[exc.start]:02X} on line {line}, "
                    f"column {column}",
                    file=display,
                    help="save the file as UTF-8",
                )
            ]
        ) from None
    text = text.removeprefix("\ufeff")
    nul = text.find("\0")
    if nul != -1:
        source = SourceFile(display, text)
        raise DiagnosticError(
            [
                error(
                    "E011",
                    "program contains a NUL byte",
                    source.span(nul, nul + 1),
                    "NUL byte",
                    help="program files are plain text; is this file binary or UTF-16?",
                )
            ]
        )
    return SourceFile(display, text)


def _size(n: int) -> str:
    if n % 2**20 == 0:
        return f"{n // 2**20} MB"
    if n % 2**10 == 0:
        return f"{n // 2**10} KB"
    return f"{n} bytes"
