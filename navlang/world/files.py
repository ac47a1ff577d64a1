"""Reading world files: the name shown in diagnostics, and text or bytes with E300 on failure.

Every world file is read through `navlang.files.read_regular`: a folder, FIFO, device or symlink
loop is named for what it is, and no file is read past its kind's limit (docs/cli.md, Limits).
"""

from __future__ import annotations

from pathlib import Path

from navlang.diagnostics import DiagnosticError, error
from navlang.files import ReadError, read_regular

# Far above any real file of the kind (the largest public pose graph navlang reads is a few MB);
# low enough that a mistaken path to a disk image is refused before it fills memory.
TEXT_LIMIT = 64 * 2**20
POSEGRAPH_LIMIT = 2**30
IMAGE_LIMIT = 256 * 2**20
CONFIG_LIMIT = 2**20


def display_name(path: Path) -> str:
    """The file name diagnostics show: the path as given, in POSIX form, so goldens and
    messages do not depend on the machine when the caller passes relative paths."""
    return path.as_posix()


def read_bytes(path: Path, display: str | None = None, limit: int = TEXT_LIMIT) -> bytes:
    shown = display or display_name(path)
    try:
        return read_regular(path, limit)
    except ReadError as exc:
        message = f"file `{shown}` {exc.reason}" if exc.missing else f"`{shown}` {exc.reason}"
        raise DiagnosticError([error("E300", message, file=shown)]) from None


def read_text(path: Path, display: str | None = None, limit: int = TEXT_LIMIT) -> str:
    shown = display or display_name(path)
    data = read_bytes(path, shown, limit)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise DiagnosticError(
            [error("E300", f"`{shown}` is not UTF-8 text (bad byte on line {line})", file=shown)]
        ) from None
    return text.removeprefix("\ufeff")


def file_stamp(path: Path) -> tuple[int, int] | None:
    """(size, mtime in ns) of `path`, None when it cannot be looked at."""
    try:
        info = path.stat()
    except OSError:
        return None
    return info.st_size, info.st_mtime_ns
