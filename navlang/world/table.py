"""Fast parsing of line-oriented numeric files (g2o, TUM, KITTI).

The fast path classifies lines with numpy on the raw bytes and hands each group of same-shaped
lines to `numpy.loadtxt` in one call. Anything the fast path does not accept (a wrong token
count, a word where a number belongs) sends that group through a plain per-line parser whose
only job is to say exactly which line and token is wrong; it also parses odd-but-valid lines
(leading spaces, tabs), so the result never depends on which path ran.
"""

from __future__ import annotations

import io
import re
import unicodedata
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.source import Span

MAX_PROBLEMS = 50  # per file: enough to see the pattern, bounded for million-line files

Ints = NDArray[np.int64]
Floats = NDArray[np.float64]


@dataclass
class Rows:
    """Parsed lines of one shape: `values` (n, columns), `lines` (n,) 1-based line numbers."""

    values: Floats
    lines: Ints


class TextTable:
    """The bytes of a data file with its line index. Line numbers are 1-based."""

    def __init__(self, data: bytes, display: str) -> None:
        self.data = data
        self.display = display
        self.bytes = np.frombuffer(data, dtype=np.uint8)
        breaks = np.flatnonzero(self.bytes == 10)
        starts = np.concatenate(([0], breaks + 1)).astype(np.int64)
        if starts[-1] == len(data):
            starts = starts[:-1]
        self.starts: Ints = starts
        self.ends: Ints = np.concatenate((breaks, [len(data)]))[: len(starts)].astype(np.int64)
        self.problems: list[Diagnostic] = []
        self._padded: NDArray[np.uint8] | None = None

    @property
    def line_count(self) -> int:
        return len(self.starts)

    def _words(self, offset: int) -> NDArray[np.uint64]:
        """The 8 bytes from `offset` into every line, as little-endian integers."""
        if self._padded is None:
            self._padded = np.concatenate((self.bytes, np.zeros(24, dtype=np.uint8)))
        # an unaligned overlapping view: element k is bytes k..k+7
        view: NDArray[np.uint64] = np.ndarray(
            shape=(len(self.data) + 16,), dtype="<u8", buffer=self._padded, strides=(1,)
        )
        return view[self.starts + offset]

    def byte_at(self, offset: int) -> NDArray[np.uint8]:
        """The byte `offset` places into every line (0 past the end of the file)."""
        return (self._words(offset) & np.uint64(0xFF)).astype(np.uint8)

    def starts_with(self, prefix: bytes) -> NDArray[np.bool_]:
        """Lines whose first bytes are `prefix` (one gather per 8 bytes, no per-line Python)."""
        match = np.ones(self.line_count, dtype=bool)
        for offset in range(0, len(prefix), 8):
            part = prefix[offset : offset + 8]
            mask = np.uint64((1 << (8 * len(part))) - 1)
            match &= (self._words(offset) & mask) == np.uint64(int.from_bytes(part, "little"))
        return match

    def skippable(self) -> NDArray[np.bool_]:
        """Lines that are empty or start with `#` (the fast path's idea of blank)."""
        first = self.byte_at(0)
        empty = self.starts == self.ends
        return empty | (first == ord("#")) | ((first == 13) & (self.ends - self.starts == 1))

    def text(self, line: int) -> str:
        start, end = int(self.starts[line - 1]), int(self.ends[line - 1])
        return self.data[start:end].decode("utf-8", errors="replace").rstrip("\r")

    def span(self, line: int, token: int | None = None) -> Span:
        """The span of token `token` (0-based) of a line, or of the whole line."""
        text = self.text(line)
        if token is not None:
            found = _token_columns(text)
            if token < len(found):
                start, end = found[token]
                return Span(self.display, line, start + 1, line, end + 1)
        stripped = text.rstrip()
        indent = len(stripped) - len(stripped.lstrip())
        return Span(self.display, line, indent + 1, line, max(len(stripped), indent + 1) + 1)

    def problem(self, diagnostic: Diagnostic) -> None:
        self.problems.append(diagnostic)
        if len(self.problems) >= MAX_PROBLEMS:
            self.stop()

    def stop(self) -> None:
        if self.problems:
            raise DiagnosticError(self.problems)

    def rows(
        self, lines: Ints, columns: int, what: str, *, tag: bytes = b"", fast: bool = True
    ) -> Rows:
        """Parse the given lines as an optional `tag` followed by `columns` numbers.

        `lines` are 1-based, ascending. `what` names the line kind in messages. With `fast`,
        every line must start with `tag` exactly (it is cut out before `loadtxt`)."""
        if len(lines) == 0:
            return Rows(np.zeros((0, columns)), lines)
        values = self._fast(lines, columns, tag) if fast else None
        if values is None:
            values, keep = self._slow(lines, columns, bool(tag), what)
            values, lines = values[keep], lines[keep]
        bad = ~np.isfinite(values)
        if bad.any():
            for row, column in np.argwhere(bad)[:MAX_PROBLEMS]:
                line = int(lines[row])
                token = column + (1 if tag else 0)
                self.problem(
                    error(
                        "E312",
                        f"{what} on line {line} has a value that is not finite",
                        self.span(line, int(token)),
                        f"`{_tokens(self.text(line))[token]}` is not a finite number",
                    )
                )
        return Rows(values, lines)

    def _segment(self, lines: Ints) -> bytes:
        index = lines - 1
        if index[-1] - index[0] + 1 == len(index):
            return self.data[int(self.starts[index[0]]) : int(self.ends[index[-1]])]
        keep = np.zeros(self.line_count, dtype=bool)
        keep[index] = True
        lengths = np.diff(np.concatenate((self.starts, [len(self.data)])))
        return self.bytes[np.repeat(keep, lengths)].tobytes()

    def _fast(self, lines: Ints, columns: int, prefix: bytes) -> Floats | None:
        segment = self._segment(lines)
        if _PLAIN_BYTES.fullmatch(segment) is None:
            return None  # loadtxt would split at VT or FF: the slow path says what is wrong
        if prefix:
            segment = segment.replace(prefix, b"")
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # "input contained no data": the slow path says
                values = np.loadtxt(
                    io.BytesIO(segment), dtype=np.float64, comments="#", ndmin=2, encoding="ascii"
                )
        except (ValueError, UnicodeDecodeError):
            return None
        if values.shape != (len(lines), columns):
            return None
        return values

    def _slow(
        self, lines: Ints, columns: int, tagged: bool, what: str
    ) -> tuple[Floats, NDArray[np.bool_]]:
        """Values and which lines held data (lines of only spaces hold none)."""
        values = np.zeros((len(lines), columns))
        keep = np.ones(len(lines), dtype=bool)
        skip = 1 if tagged else 0
        for row, line in enumerate(lines.tolist()):
            text = self.text(line)
            odd = _NOT_ASCII_TEXT.search(text.split("#", 1)[0])
            if odd is not None:
                self.problem(
                    error(
                        "E312",
                        f"{what} on line {line} has {_character(odd.group())}: pose-graph text "
                        "files are ASCII, numbers written with 0-9 and separated by spaces or tabs",
                        Span(self.display, line, odd.start() + 1, line, odd.start() + 2),
                        "not ASCII" if not odd.group().isascii() else "not a separator",
                    )
                )
                continue
            tokens = _tokens(text)
            if not tokens:
                keep[row] = False
                continue
            if len(tokens) != columns + skip:
                self.problem(self._count_problem(line, tokens, columns + skip, what))
                continue
            for column, token in enumerate(tokens[skip:]):
                number = _number(token)
                if number is None:
                    self.problem(
                        error(
                            "E312",
                            f"{what} on line {line} has `{token}` where a number belongs",
                            self.span(line, column + skip),
                            "not a number",
                        )
                    )
                    break
                values[row, column] = number
        self.stop()
        return values, keep

    def _count_problem(
        self, line: int, tokens: Sequence[str], expected: int, what: str
    ) -> Diagnostic:
        found = len(tokens)
        span = self.span(line, expected) if found > expected else self.span(line)
        label = "unexpected value" if found > expected else f"{expected - found} missing"
        return error(
            "E311",
            f"{what} on line {line} has {found} values, expected {expected}",
            span,
            label,
        )


# The formats are ASCII: only printable ASCII, spaces and tabs before a comment. Python's own
# split() and float() would also take NBSP and VT as separators, `1_0` as 10 and Arabic-Indic
# or full-width digits as numbers.
_NOT_ASCII_TEXT = re.compile(r"[^\x20-\x7e\t]")
_PLAIN_BYTES = re.compile(rb"[\x20-\x7e\t\r\n]*")
_SEPARATORS = re.compile(r"[ \t]+")
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|[+-]?(?:inf|infinity|nan)", re.I)


def _character(char: str) -> str:
    name = unicodedata.name(char, "").lower()
    return f"the character U+{ord(char):04X}" + (f" ({name})" if name else "")


def _tokens(text: str) -> list[str]:
    return [token for token in _SEPARATORS.split(text.split("#", 1)[0]) if token]


def _token_columns(text: str) -> list[tuple[int, int]]:
    body = text.split("#", 1)[0]
    return [(m.start(), m.end()) for m in re.finditer(r"[^ \t]+", body)]


def _number(token: str) -> float | None:
    return float(token) if _NUMBER.fullmatch(token) else None


def whole_ids(table: TextTable, rows: Rows, columns: Sequence[int], what: str) -> Ints:
    """Columns of `rows` that hold ids, as int64; ids that are not whole numbers are errors."""
    raw = rows.values[:, list(columns)]
    fraction = raw != np.round(raw)
    # The values went through float64, where 2^53 + 1 reads as 2^53: an id that reads as
    # 2^53 may have been written larger.
    bad = fraction | (np.abs(raw) >= 2.0**53)
    for row, column in np.argwhere(bad)[:MAX_PROBLEMS]:
        line = int(rows.lines[row])
        whole = not fraction[row, column] and bool(np.isfinite(raw[row, column]))
        table.problem(
            error(
                "E312",
                f"{what} on line {line} has an id beyond ±2^53, the largest navlang reads exactly"
                if whole
                else f"{what} on line {line} has an id that is not a whole number",
                table.span(line, int(columns[column]) + 1),
                "too large for an id" if whole else "ids are whole numbers",
            )
        )
    # Bad ids are reported above; zeroing them keeps NaN and inf out of the cast (and numpy's
    # warning about them out of the diagnostics on stderr).
    return np.where(bad, 0.0, raw).astype(np.int64)
