"""Completion: the landmarks of the document's world (with node, keyframe and component), the
actions its `world.toml` declares for `do` (with duration), the language's keywords and snippets
for its blocks. A name that needs quotes is inserted quoted,
replacing the word (and any opening quote) under the cursor."""

from __future__ import annotations

from lsprotocol import types

from navlang.lang.ast import KEYWORDS, quote
from navlang.lsp.context import Context
from navlang.lsp.positions import from_position, position
from navlang.names import normal_name
from navlang.workspace.facts import LandmarkFacts, landmark_facts

# Characters that end a word being typed (white space, separators, `,` between the names of a
# `visit`); a `"` may open the name.
_BREAKS = frozenset(" \t\r\f\v;,<>#")
SNIPPETS = (
    ("loop N < … >", "loop ${1:2} <\n\t$0\n>"),
    ("avoid NAME within R m < … >", "avoid ${1:landmark} within ${2:1} m <\n\t$0\n>"),
)


def _open_quote(line: str, column: int) -> int | None:
    """1-based column of the `"` that opens the quoted name `column` is in, or None. A quoted
    name ends on its line, so the line alone says (the cursor is in no comment)."""
    opened = None
    for index, character in enumerate(line[: column - 1]):
        if character == '"':
            opened = index + 1 if opened is None else None
    return opened


def _replaced(line: str, column: int) -> tuple[int, int]:
    """1-based columns [start, end) of the name being typed at `column`: inside a quoted name,
    from its opening quote to its closing one (included) or, unclosed, to the end of the word
    under the cursor (spaces are part of a quoted name); else the word under the cursor."""
    opened = _open_quote(line, column)
    if opened is not None:
        closing = line.find('"', column - 1)
        if closing != -1:
            return opened, closing + 2
        end = column
        while end <= len(line) and line[end - 1] not in _BREAKS:
            end += 1
        return opened, end
    start = end = column
    while start > 1 and line[start - 2] not in _BREAKS and line[start - 2] != '"':
        start -= 1
    while end <= len(line) and line[end - 1] not in _BREAKS and line[end - 1] != '"':
        end += 1
    return start, end


def _detail(facts: LandmarkFacts | None) -> str | None:
    if facts is None:
        return None
    parts = [f"node {facts.node}"]
    if facts.keyframe is not None:
        parts.append(f"keyframe {facts.keyframe}")
    if facts.component is not None:
        parts.append(f"component {facts.component}")
    return ", ".join(parts)


def _snippets(context: Context) -> bool:
    """Whether the client takes snippet completions (`$1` placeholders)."""
    from pygls.capabilities import get_capability

    return bool(
        get_capability(
            context.server.client_capabilities,
            "text_document.completion.completion_item.snippet_support",
            False,
        )
    )


def complete(context: Context, params: types.CompletionParams) -> types.CompletionList:
    uri = params.text_document.uri
    source = context.source(uri)
    path = context.path(uri)
    if source is None or path is None:
        return types.CompletionList(is_incomplete=False, items=[])
    encoding = context.encoding
    line, column = from_position(source, params.position, encoding)
    # The line as the front end reads it, in which `column` counts (no byte order mark).
    text = source.line_text(line)
    text = text.removeprefix("\ufeff") if line == 1 else text
    # `" "` triggers completion, so every word typed in a comment would ask for names.
    if context.engine.comment_at(path, line, column) is not None:
        return types.CompletionList(is_incomplete=False, items=[])
    start, end = _replaced(text, column)
    replace = types.Range(
        position(source, line, start, encoding), position(source, line, end, encoding)
    )
    items: list[types.CompletionItem] = []
    state = context.engine.loaded_world(path)
    if state is not None and state.table is not None:
        facts = landmark_facts(state)
        for key in state.table.spans:
            known = facts.get(normal_name(key))
            name = known.name if known else key
            items.append(
                types.CompletionItem(
                    label=name,
                    kind=types.CompletionItemKind.Value,
                    detail=_detail(known),
                    label_details=types.CompletionItemLabelDetails(description=_detail(known)),
                    filter_text=quote(name),
                    sort_text=f"0{name}",
                    text_edit=types.TextEdit(replace, quote(name)),
                )
            )
    if state is not None and state.config is not None:
        for action in state.config.actions:
            detail = f"action, {action.duration:g} s"
            if action.description:
                detail += f": {action.description}"
            items.append(
                types.CompletionItem(
                    label=action.written,
                    kind=types.CompletionItemKind.Function,
                    detail=detail,
                    filter_text=quote(action.written),
                    sort_text=f"0{action.written}",
                    text_edit=types.TextEdit(replace, quote(action.written)),
                )
            )
    for word in dict.fromkeys(KEYWORDS):
        items.append(
            types.CompletionItem(
                label=word, kind=types.CompletionItemKind.Keyword, sort_text=f"1{word}"
            )
        )
    for label, body in SNIPPETS if _snippets(context) else ():
        items.append(
            types.CompletionItem(
                label=label,
                kind=types.CompletionItemKind.Snippet,
                insert_text=body,
                insert_text_format=types.InsertTextFormat.Snippet,
                filter_text=label.split()[0],
                sort_text=f"2{label}",
            )
        )
    return types.CompletionList(is_incomplete=False, items=items)
