"""The outline (blocks and loops with the statements inside) and inlay hints (how far each
statement drives and how long it takes: the rows of `navlang explain`, summed over a loop's
runs)."""

from __future__ import annotations

from lsprotocol import types

from navlang.compile.explain import Row, rows
from navlang.lang.ast import AvoidBlock, Command, Loop, Statement, head_text, walk
from navlang.lsp.context import Context
from navlang.lsp.positions import position, same_lines, span_range


def _kind(statement: Statement) -> types.SymbolKind:
    if isinstance(statement, Loop):
        return types.SymbolKind.Namespace
    if isinstance(statement, AvoidBlock):
        return types.SymbolKind.Struct
    if isinstance(statement, Command):
        return types.SymbolKind.Event
    return types.SymbolKind.Property


def symbols(context: Context, params: types.DocumentSymbolParams) -> list[types.DocumentSymbol]:
    analysis = context.analysis(params.text_document.uri)
    source, encoding = context.source(params.text_document.uri), context.encoding
    if analysis is None or analysis.program is None or source is None:
        return []
    top: list[types.DocumentSymbol] = []
    # `walk` gives each statement with its depth in source order: the last symbol opened at
    # depth d - 1 is the parent of one at depth d.
    open_at: list[list[types.DocumentSymbol]] = []  # the children list of each open block
    for statement, depth in walk(analysis.program.statements):
        head = statement.head if isinstance(statement, AvoidBlock | Loop) else statement.span
        children: list[types.DocumentSymbol] = []
        symbol = types.DocumentSymbol(
            name=head_text(statement),
            kind=_kind(statement),
            range=span_range(source, statement.span, encoding),
            selection_range=span_range(source, head, encoding),
            children=children,
        )
        del open_at[depth:]
        (open_at[-1] if open_at else top).append(symbol)
        open_at.append(children)
    return top


def _label(found: list[Row]) -> str:
    text = f"{sum(r.metres for r in found):.1f} m, {sum(r.seconds for r in found):.1f} s"
    # A `visit` has one row per leg: its runs are its executions, not its legs.
    runs = len({r.iterations for r in found})
    if runs > 1:
        text += f" ({runs} runs)"
    return text


def inlay_hints(context: Context, params: types.InlayHintParams) -> list[types.InlayHint]:
    analysis = context.analysis(params.text_document.uri)
    source = context.source(params.text_document.uri)
    if analysis is None or analysis.compiled is None or source is None:
        return []
    by_start: dict[tuple[int, int], list[Row]] = {}
    for row in rows(analysis.compiled):
        by_start.setdefault((row.line, row.column), []).append(row)
    hints = []
    first, last = params.range.start.line, params.range.end.line
    # The client's line of a statement's end is navlang's, unless a bare CR comes before it.
    shifted = not same_lines(source)
    for statement, _ in walk(analysis.program.statements if analysis.program else ()):
        found = by_start.get((statement.span.line, statement.span.column))
        end = statement.span
        if not found or (not shifted and not first <= end.end_line - 1 <= last):
            continue
        where = position(source, end.end_line, end.end_column, context.encoding)
        if not first <= where.line <= last:
            continue
        hints.append(
            types.InlayHint(
                position=where,
                label=_label(found),
                kind=types.InlayHintKind.Type,
                padding_left=True,
            )
        )
    return hints
