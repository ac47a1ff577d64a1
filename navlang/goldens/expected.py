"""A program's expected file and the verdict of comparing it with the actual output.

`X.nav` is tested against `X.path.json` (the canonical path file) or `X.stderr` (the text
diagnostics of a program expected to fail). The comparison is of bytes: a file that decodes to
the same text with other line endings is stale, because `navlang compile` would write other
bytes. Problems with an expected file are that program's failure, never the run's.
"""

from __future__ import annotations

import difflib
import enum
from dataclasses import dataclass
from pathlib import Path

from navlang.diagnostics import Diagnostic, error
from navlang.files import ReadError, read_regular, write_atomic

PATH_SUFFIX = ".path.json"
STDERR_SUFFIX = ".stderr"
# Far above any real path file (a 100000-waypoint path is about 15 MB).
MAX_BYTES = 256 * 1024 * 1024


class Status(enum.StrEnum):
    PASSED = "passed"
    FAILED = "failed"  # the output differs: `diff` says how
    MISSING = "missing"  # no expected file at all
    BROKEN = "broken"  # the expected file (or the program) could not be read: `problem`


@dataclass(frozen=True)
class Verdict:
    status: Status
    expected: Path | None = None
    diff: str = ""
    problem: Diagnostic | None = None


def expected_files(program: Path) -> list[Path]:
    """`X.path.json` and `X.stderr` beside `X.nav`, in that order."""
    stem = program.name.removesuffix(".nav")
    return [program.with_name(stem + suffix) for suffix in (PATH_SUFFIX, STDERR_SUFFIX)]


def has_expected(program: Path) -> bool:
    return any(_present(p) for p in expected_files(program))


def _present(path: Path) -> bool:
    # A dangling link or a folder still stands at the name: it is reported, not ignored.
    return path.exists() or path.is_symlink()


def compare(program: Path, target: Path, actual: str) -> Verdict:
    """`actual` is the output for `target`, one of `expected_files(program)`; it is compared
    with `target` when that exists, else with the other expected file (a program that used to
    fail now compiles, or the other way round)."""
    present = [p for p in expected_files(program) if _present(p)]
    if not present:
        return Verdict(Status.MISSING)
    source = target if target in present else present[0]
    data = _read(source)
    if isinstance(data, Diagnostic):
        return Verdict(Status.BROKEN, source, problem=data)
    new = actual.encode("utf-8")
    if source == target and data == new:
        return Verdict(Status.PASSED, source)
    try:
        old = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        return Verdict(Status.BROKEN, source, problem=_not_utf8(source, data, exc))
    return Verdict(Status.FAILED, source, diff=unified_diff(old, actual, source, target))


def _read(path: Path) -> bytes | Diagnostic:
    try:
        # Regular files only: a FIFO at the name would block a plain read.
        return read_regular(path, MAX_BYTES)
    except ReadError as exc:
        reason = exc.reason
    return error(
        "E091",
        f"the expected file `{path.as_posix()}` {reason}",
        file=path.as_posix(),
        help=f"remove it, then `navlang test --bless {_program_of(path)}` writes a new one",
    )


def _not_utf8(path: Path, data: bytes, exc: UnicodeDecodeError) -> Diagnostic:
    line = data.count(b"\n", 0, exc.start) + 1
    line_start = data.rfind(b"\n", 0, exc.start) + 1
    column = len(data[line_start : exc.start].decode("utf-8", "replace")) + 1
    return error(
        "E090",
        f"the expected file `{path.as_posix()}` is not UTF-8 text: byte "
        f"0x{data[exc.start]:02X} on line {line}, column {column}",
        file=path.as_posix(),
        help=f"rewrite it with `navlang test --bless {_program_of(path)}`",
    )


def _program_of(expected: Path) -> str:
    name = expected.name
    for suffix in (PATH_SUFFIX, STDERR_SUFFIX):
        name = name.removesuffix(suffix)
    return expected.with_name(name + ".nav").as_posix()


def unified_diff(old: str, new: str, old_file: Path, new_file: Path) -> str:
    """The diff from the expected text to the actual one; a difference only of line endings
    (invisible in a diff) is said in words."""
    text = "".join(
        difflib.unified_diff(
            old.splitlines(keepends=True),
            new.splitlines(keepends=True),
            fromfile=f"{old_file.as_posix()} (expected)",
            tofile=f"{new_file.as_posix()} (actual)",
        )
    )
    if text and not text.endswith("\n"):
        text += "\n\\ No newline at end of file\n"
    if old.replace("\r\n", "\n") == new.replace("\r\n", "\n"):
        text = (
            f"--- {old_file.as_posix()} (expected)\n+++ {new_file.as_posix()} (actual)\n"
            "the files differ only in line endings: the expected file has CRLF (\\r\\n), "
            "navlang writes LF (\\n)\n"
        )
    return text


def bless(program: Path, target: Path, actual: str) -> None:
    """Write `actual` to `target` and remove the program's other expected file (raises
    `WriteError`)."""
    write_atomic(target, actual)
    for other in expected_files(program):
        if other != target and other.is_file():
            other.unlink()


def accept_hint(program: str) -> str:
    """How to accept the new output, as a failure says it."""
    return f"if the new output is right, accept it with `navlang test --bless {program}`"
