"""Reading a program file: size limit before reading, UTF-8 and NUL checks with line numbers."""

from __future__ import annotations

from pathlib import Path

from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.files import ReadError, read_regular
from navlang.source import SourceFile

MAX_BYTES = 4 * 2**20


def read_source(
    path: Path, display: str, max_bytes: int = MAX_BYTES, kind: str = "a .nav file"
) -> SourceFile:
    """The file's text as a `SourceFile` named `display` (the path as the user gave it).
    Raises `DiagnosticError` for a file over `max_bytes`, one that is not a regular file (a
    folder, FIFO, device: E060), invalid UTF-8 or NUL bytes; `FileNotFoundError` when nothing
    is there and `OSError` when the system refuses to read it."""
    try:
        data = read_regular(path, max_bytes)
    except ReadError as exc:
        if exc.kind == "size":
            raise DiagnosticError([too_large(display, max_bytes)]) from None
        if exc.kind == "type":
            raise DiagnosticError([not_a_file(display, exc.reason, kind)]) from None
        raise (FileNotFoundError if exc.missing else OSError)(exc.reason) from None
    return decode(data, display)


def not_a_file(display: str, reason: str, kind: str) -> Diagnostic:
    return error("E060", f"`{display}` {reason}", file=display, help=f"give the path of {kind}")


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
