"""Formatting (`navlang fmt`'s formatter, as line edits so the cursor and the untouched lines
stay put; a range request gets the edits that touch its lines) and quick fixes."""

from __future__ import annotations

import difflib
import re

from lsprotocol import types

from navlang.diagnostics import did_you_mean
from navlang.lang.ast import Command, quote
from navlang.lang.formatter import format_program
from navlang.lsp.context import Context
from navlang.lsp.positions import from_position, span_range
from navlang.source import SourceFile, Span
from navlang.workspace.engine import Analysis
from navlang.workspace.lookup import name_at, statement_at

_QUOTED = re.compile(r'`("[^"`]*")`')
_WORD_BREAKS = frozenset(' \t\r\n\f\v;,<>#"')


def _line_edits(source: SourceFile, formatted: str) -> list[tuple[int, int, str]]:
    """(first line, end line exclusive, 0-based, new text) for each changed run of lines."""
    old = source.text.splitlines(keepends=True)
    new = formatted.splitlines(keepends=True)
    matcher = difflib.SequenceMatcher(None, old, new, autojunk=False)
    return [
        (i1, i2, "".join(new[j1:j2]))
        for tag, i1, i2, j1, j2 in matcher.get_opcodes()
        if tag != "equal"
    ]


def _edit(source: SourceFile, first: int, end: int, text: str) -> types.TextEdit:
    lines = source.text.splitlines(keepends=True)
    if end < len(lines) or (lines and lines[-1].endswith("\n")):
        stop = types.Position(end, 0)
    else:  # the last line has no newline: end at its end
        stop = types.Position(len(lines) - 1, len(lines[-1].encode("utf-16-le")) // 2)
    return types.TextEdit(types.Range(types.Position(first, 0), stop), text)


def format_document(
    context: Context,
    params: types.DocumentFormattingParams | types.DocumentRangeFormattingParams,
) -> list[types.TextEdit] | None:
    """The whole document, or (a range request) the edits that touch the range's lines."""
    only = params.range if isinstance(params, types.DocumentRangeFormattingParams) else None
    analysis = context.analysis(params.text_document.uri)
    if analysis is None or analysis.program is None or analysis.source is None:
        return None
    source = analysis.source
    edits = _line_edits(source, format_program(analysis.program, source))
    if only is not None:
        lo, hi = only.start.line, only.end.line
        edits = [e for e in edits if e[0] <= hi and max(e[1] - 1, e[0]) >= lo]
    return [_edit(source, *e) for e in edits]


def _replace(
    context: Context, uri: str, source: SourceFile, span: Span, text: str
) -> types.WorkspaceEdit:
    edit = types.TextEdit(span_range(source, span, context.encoding), text)
    return types.WorkspaceEdit(changes={uri: [edit]})


def _fix(title: str, diagnostic: types.Diagnostic, edit: types.WorkspaceEdit) -> types.CodeAction:
    return types.CodeAction(
        title=title,
        kind=types.CodeActionKind.QuickFix,
        diagnostics=[diagnostic],
        edit=edit,
        is_preferred=True,
    )


def _did_you_mean(
    context: Context, uri: str, analysis: Analysis, diagnostic: types.Diagnostic
) -> list[types.CodeAction]:
    source, program, state = analysis.source, analysis.program, analysis.world
    if source is None or program is None or state is None or state.table is None:
        return []
    line, column = from_position(source, diagnostic.range.start, context.encoding)
    name = name_at(program, line, column)
    if name is None:
        return []
    return [
        _fix(
            f"change to `{candidate}`",
            diagnostic,
            _replace(context, uri, source, name.span, quote(candidate)),
        )
        for candidate in did_you_mean(name.text, state.table.spans)
    ]


def _go_first(
    context: Context, uri: str, analysis: Analysis, diagnostic: types.Diagnostic
) -> list[types.CodeAction]:
    source, program = analysis.source, analysis.program
    if source is None or program is None:
        return []
    line, column = from_position(source, diagnostic.range.start, context.encoding)
    statement = statement_at(program, line, column)
    if not isinstance(statement, Command):
        return []
    name = statement.landmark
    text = source.line_text(statement.span.line)
    indent = text[: len(text) - len(text.lstrip())]
    at = types.Position(statement.span.line - 1, 0)
    insert = f"{indent}go to {quote(name.text)}\n"
    edit = types.WorkspaceEdit(changes={uri: [types.TextEdit(types.Range(at, at), insert)]})
    return [_fix(f"add `go to {quote(name.text)}` before it", diagnostic, edit)]


def _quote(
    context: Context, uri: str, analysis: Analysis, diagnostic: types.Diagnostic
) -> list[types.CodeAction]:
    """`unexpected character` in a name: quote the whole word, as the help says."""
    source = context.source(uri)
    wanted = _QUOTED.search(diagnostic.message)
    if source is None or wanted is None:
        return []
    line, column = from_position(source, diagnostic.range.start, context.encoding)
    text = source.line_text(line)
    start = end = column - 1
    while start > 0 and text[start - 1] not in _WORD_BREAKS:
        start -= 1
    while end < len(text) and text[end] not in _WORD_BREAKS:
        end += 1
    if f'"{text[start:end]}"' != wanted.group(1):
        return []
    offset = source.line_starts[line - 1]
    span = source.span(offset + start, offset + end)
    return [
        _fix(
            f"quote the name: {wanted.group(1)}",
            diagnostic,
            _replace(context, uri, source, span, wanted.group(1)),
        )
    ]


FIXES = {"E201": _did_you_mean, "E510": _did_you_mean, "E504": _go_first, "E004": _quote}


def code_actions(context: Context, params: types.CodeActionParams) -> list[types.CodeAction]:
    uri = params.text_document.uri
    analysis = context.analysis(uri)
    if analysis is None:
        return []
    actions: list[types.CodeAction] = []
    for diagnostic in params.context.diagnostics:
        fix = FIXES.get(str(diagnostic.code))
        if fix is not None and diagnostic.source == "navlang":
            actions += fix(context, uri, analysis, diagnostic)
    return actions
