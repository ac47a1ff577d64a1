"""Quick fixes of a program's diagnostics, for every face: the language server's code actions
and the studio's buttons. Each fix is a title and one edit in the program's own positions
(1-based lines, code-point columns); a face only turns it into its protocol's shape."""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

from navlang.diagnostics import Diagnostic, did_you_mean
from navlang.lang.ast import Command, quote
from navlang.source import Span
from navlang.workspace.engine import Analysis
from navlang.workspace.lookup import name_at, statement_at

_QUOTED = re.compile(r'`("[^"`]*")`')
_WORD_BREAKS = frozenset(' \t\r\n\f\v;,<>#"')


@dataclass(frozen=True)
class Fix:
    """Replace `span` of the program (empty: insert there) with `text`."""

    title: str
    span: Span
    text: str


def fixes(analysis: Analysis, diagnostic: Diagnostic) -> list[Fix]:
    """The fixes known for a diagnostic of the analysed program (none for other files')."""
    make = _BY_CODE.get(diagnostic.code)
    if make is None or diagnostic.primary is None or analysis.source is None:
        return []
    if diagnostic.primary.span.file != analysis.source.name:
        return []
    return make(analysis, diagnostic.primary.span, diagnostic)


def _did_you_mean(analysis: Analysis, at: Span, diagnostic: Diagnostic) -> list[Fix]:
    """An unknown landmark: each close name of the world's."""
    program, state = analysis.program, analysis.world
    if program is None or state is None or state.table is None:
        return []
    name = name_at(program, at.line, at.column)
    if name is None:
        return []
    return [
        Fix(f"change to `{candidate}`", name.span, quote(candidate))
        for candidate in did_you_mean(name.text, state.table.spans)
    ]


def _go_first(analysis: Analysis, at: Span, diagnostic: Diagnostic) -> list[Fix]:
    """A turn away from its landmark: go there first, on a line of its own above the turn."""
    source, program = analysis.source, analysis.program
    if source is None or program is None:
        return []
    statement = statement_at(program, at.line, at.column)
    if not isinstance(statement, Command):
        return []
    name = quote(statement.landmark.text)
    line = statement.span.line
    text = source.line_text(line)
    indent = text[: len(text) - len(text.lstrip())]
    start = source.line_starts[line - 1]
    # The line end the file uses there (a CRLF file stays CRLF).
    end = source.line_starts[line] if line < source.line_count else len(source.text)
    newline = "\r\n" if source.text[start:end].endswith("\r\n") else "\n"
    return [
        Fix(
            f"add `go to {name}` before it",
            source.span(start, start),
            f"{indent}go to {name}{newline}",
        )
    ]


def _quote(analysis: Analysis, at: Span, diagnostic: Diagnostic) -> list[Fix]:
    """An unexpected character in a name: quote the whole word, as the help says."""
    source = analysis.source
    wanted = _QUOTED.search(diagnostic.help or "")
    if source is None or wanted is None:
        return []
    text = source.line_text(at.line)
    start = end = at.column - 1
    while start > 0 and text[start - 1] not in _WORD_BREAKS:
        start -= 1
    while end < len(text) and text[end] not in _WORD_BREAKS:
        end += 1
    if f'"{text[start:end]}"' != wanted.group(1):
        return []
    offset = source.line_starts[at.line - 1]
    return [
        Fix(
            f"quote the name: {wanted.group(1)}",
            source.span(offset + start, offset + end),
            wanted.group(1),
        )
    ]


_BY_CODE: dict[str, Callable[[Analysis, Span, Diagnostic], list[Fix]]] = {
    "E201": _did_you_mean,
    "E510": _did_you_mean,
    "E504": _go_first,
    "E004": _quote,
}
