"""Where a text passes the limits of Python's own parsers, for a diagnostic with a position.

`tomllib` and `json` nest a Python call per `[` or `{` (so ~1000 levels end in RecursionError)
and `int()` refuses more than 4300 digits (ValueError). Readers catch those and ask here where
the text went too deep or where the long number is. Stdlib only: the front end uses it too.
"""

from __future__ import annotations

import re
import sys

from navlang.diagnostics import DiagnosticError, error
from navlang.source import SourceFile

# Python's `sys.int_info.str_digits_check_threshold` default; int() refuses longer literals.
MAX_DIGITS = sys.get_int_max_str_digits() or 4300
# Far deeper than any real file; well inside the interpreter's recursion limit.
MAX_DEPTH = 200

# The longest value a message quotes; the rest is cut with `…`.
QUOTE_LIMIT = 60

_LONG_NUMBER = re.compile(rf"\d[\d_]{{{MAX_DIGITS},}}")


def long_number(text: str) -> int | None:
    """Offset of the first run of more than MAX_DIGITS digits, or None."""
    found = _LONG_NUMBER.search(text)
    return None if found is None else found.start()


def too_deep(text: str, limit: int = MAX_DEPTH) -> int | None:
    """Offset of the first `[` or `{` nested more than `limit` deep, or None. Quoted strings
    are skipped (with backslash escapes), which is enough for JSON and TOML brackets."""
    depth = 0
    quote = ""
    escaped = False
    for index, char in enumerate(text):
        if quote:
            if escaped:
                escaped = False
            elif char == "\\" and quote == '"':
                escaped = True
            elif char == quote or (char == "\n" and quote == "'"):
                quote = ""
        elif char in "\"'":
            quote = char
        elif char in "[{":
            depth += 1
            if depth > limit:
                return index
        elif char in "]}":
            depth = max(0, depth - 1)
    return None


def quoted(value: object) -> str:
    """`value` as a message shows it, cut to `QUOTE_LIMIT` characters (a value from a file
    may be megabytes long)."""
    text = str(value)
    return text if len(text) <= QUOTE_LIMIT else text[: QUOTE_LIMIT - 1] + "…"


def limit_error(
    code: str, what: str, source: SourceFile, exc: BaseException, help: str | None = None
) -> DiagnosticError:
    """The diagnostic for an exception a parser raised on `source` when it is one of Python's
    limits (too deep, too many digits): "`what` is nested too deeply" at the place. Any other
    exception is raised again."""
    if isinstance(exc, RecursionError):
        offset, problem, label = (
            too_deep(source.text),
            "is nested too deeply",
            f"more than {MAX_DEPTH} levels",
        )
    elif isinstance(exc, ValueError) and "digits" in str(exc):
        offset, problem = long_number(source.text), "has a number too long to read"
        label = f"more than {MAX_DIGITS} digits"
    else:
        raise exc
    message = f"{what} {problem}"
    if offset is None:
        return DiagnosticError([error(code, message, file=source.name, help=help)])
    return DiagnosticError(
        [error(code, message, source.span(offset, offset + 1), label, help=help)]
    )
