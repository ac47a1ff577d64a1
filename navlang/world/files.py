"""Reading world files: the name shown in diagnostics, and text or bytes with E300 on failure."""

from __future__ import annotations

from pathlib import Path

from navlang.diagnostics import DiagnosticError, error


def display_name(path: Path) -> str:
    """The file name diagnostics show: the path as given, in POSIX form, so goldens and
    messages do not depend on the machine when the caller passes relative paths."""
    return path.as_posix()


def read_bytes(path: Path, display: str | None = None) -> bytes:
    shown = display or display_name(path)
    if path.is_dir():
        raise DiagnosticError([error("E300", f"`{shown}` is a folder, not a file", file=shown)])
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise DiagnosticError(
            [error("E300", f"file `{shown}` does not exist", file=shown)]
        ) from None
    except OSError as exc:
        reason = (exc.strerror or str(exc)).lower()
        raise DiagnosticError(
            [error("E300", f"cannot read `{shown}`: {reason}", file=shown)]
        ) from None


def read_text(path: Path, display: str | None = None) -> str:
    shown = display or display_name(path)
    data = read_bytes(path, shown)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise DiagnosticError(
            [error("E300", f"`{shown}` is not UTF-8 text (bad byte on line {line})", file=shown)]
        ) from None
    return text.removeprefix("\ufeff")
