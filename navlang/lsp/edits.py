"""Formatting (`navlang fmt`'s formatter, as line edits so the cursor and the untouched lines
stay put; a range request gets the edits inside its lines) and quick fixes."""

from __future__ import annotations

import difflib

from lsprotocol import types

from navlang.lang.formatter import format_program
from navlang.lsp.context import Context
from navlang.lsp.positions import from_position, line_start, lsp_lines, span_range, units
from navlang.source import SourceFile
from navlang.workspace.fixes import fixes


def _line_edits(document: SourceFile, formatted: str) -> list[tuple[int, int, str]]:
    """(first line, end line exclusive, 0-based, new text) for each changed line of the
    client's `document`, or for each changed run of lines whose count the formatter changes (a
    line split in two). A byte order mark is no part of the first line's text."""
    old, new = lsp_lines(document.text), lsp_lines(formatted)
    if old:
        old[0] = old[0].removeprefix("\ufeff")
    matcher = difflib.SequenceMatcher(None, old, new, autojunk=False)
    edits: list[tuple[int, int, str]] = []
    for tag, i1, i2, j1, j2 in matcher.get_opcodes():
        if tag == "equal":
            continue
        # difflib joins neighbouring changed lines into one block; line by line, a range
        # request can take the lines it asked for and leave their neighbours alone.
        if i2 - i1 == j2 - j1:
            edits += [
                (i, i + 1, new[j])
                for i, j in zip(range(i1, i2), range(j1, j2), strict=True)
                if old[i] != new[j]
            ]
        else:
            edits.append((i1, i2, "".join(new[j1:j2])))
    return edits


def _edit(document: SourceFile, first: int, end: int, text: str, encoding: str) -> types.TextEdit:
    lines = lsp_lines(document.text)
    if end < len(lines) or not lines or lines[-1].endswith(("\n", "\r")):
        stop = line_start(document, end, encoding)  # an insertion at line 0 goes after a BOM
    else:  # the last line has no line end: end at its end
        stop = types.Position(len(lines) - 1, units(lines[-1], encoding))
    return types.TextEdit(types.Range(line_start(document, first, encoding), stop), text)


def format_document(
    context: Context,
    params: types.DocumentFormattingParams | types.DocumentRangeFormattingParams,
) -> list[types.TextEdit] | None:
    """The whole document, or (a range request) the edits inside the range's lines: a changed
    run that reaches outside them is left out, not applied in part."""
    only = params.range if isinstance(params, types.DocumentRangeFormattingParams) else None
    analysis = context.analysis(params.text_document.uri)
    document = context.source(params.text_document.uri)
    if analysis is None or analysis.program is None or analysis.source is None or not document:
        return None
    edits = _line_edits(document, format_program(analysis.program, analysis.source))
    if only is not None:
        first, last = only.start.line, only.end.line
        if only.end.character == 0 and last > first:
            last -= 1  # a selection of whole lines ends at the start of the next one
        edits = [e for e in edits if first <= e[0] and max(e[1], e[0] + 1) - 1 <= last]
    return [_edit(document, *e, context.encoding) for e in edits]


def code_actions(context: Context, params: types.CodeActionParams) -> list[types.CodeAction]:
    """The engine's fixes (navlang.workspace.fixes) of the client's navlang diagnostics, each
    matched to the analysis's own by code and start."""
    uri = params.text_document.uri
    analysis = context.analysis(uri)
    source = context.source(uri)
    if analysis is None or analysis.source is None or source is None:
        return []
    actions: list[types.CodeAction] = []
    for diagnostic in params.context.diagnostics:
        if diagnostic.source != "navlang":
            continue
        start = from_position(source, diagnostic.range.start, context.encoding)
        for ours in analysis.diagnostics:
            if ours.code != str(diagnostic.code) or ours.primary is None:
                continue
            if (ours.primary.span.line, ours.primary.span.column) != start:
                continue
            for fix in fixes(analysis, ours):
                edit = types.TextEdit(span_range(source, fix.span, context.encoding), fix.text)
                actions.append(
                    types.CodeAction(
                        title=fix.title,
                        kind=types.CodeActionKind.QuickFix,
                        diagnostics=[diagnostic],
                        edit=types.WorkspaceEdit(changes={uri: [edit]}),
                        is_preferred=True,
                    )
                )
            break
    return actions
