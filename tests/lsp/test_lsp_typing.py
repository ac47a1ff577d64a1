"""An editing session of random keystrokes against the real server: after every edit (sent as
an editor sends it, an incremental change in UTF-16 positions) a random request at a random
position, in or beyond the text. No request may end in an internal error, and the server's last
diagnostics must be for the last version (it kept up and is still answering) and the same as the
workspace engine gives for the text the edits make here (the server applied every edit at the
right place)."""

from __future__ import annotations

import random

import pytest
from lsp_client import ROOT, diagnostics_for, open_document, uri
from lsprotocol import types
from pytest_lsp import LanguageClient

from navlang.lang.parser import parse
from navlang.source import SourceFile
from navlang.workspace.engine import Workspace

PROGRAM = ROOT / "programs" / "office" / "mcs1.nav"
# Often the editor's text becomes a whole valid program again (an undo, a paste), so that the
# keystrokes after it reach the checks and the compiler, not only the parser.
STARTS = [path.read_text(encoding="utf-8") for path in sorted(PROGRAM.parent.glob("*.nav"))]
PIECES = [
    "go to ",
    "door",
    "pillar",
    '"',
    "<",
    ">",
    ";",
    "\n",
    "loop 2 ",
    "avoid ",
    "right at ",
    "stop at ",
    "start at ",
    "wait 5 s",
    "#",
    " ",
    "🙂",
    "é",
    "\t",
    "x",
    "9" * 12,
]
STEPS = 120


def _position(text: str, offset: int) -> types.Position:
    """The LSP position (UTF-16 code units) of a code-point offset."""
    line = text.count("\n", 0, offset)
    start = text.rfind("\n", 0, offset) + 1
    return types.Position(line, len(text[start:offset].encode("utf-16-le")) // 2)


def _edit(rng: random.Random, text: str) -> tuple[str, types.Range, str]:
    start = rng.randrange(len(text) + 1)
    end = min(len(text), start + rng.choice([0, 0, 1, 2, 5]))
    new = rng.choice(PIECES) if rng.random() < 0.75 else ""
    where = types.Range(_position(text, start), _position(text, end))
    return text[:start] + new + text[end:], where, new


async def _request(client: LanguageClient, rng: random.Random, document: str, text: str) -> None:
    ident = types.TextDocumentIdentifier(document)
    lines = text.split("\n")
    line = rng.randrange(len(lines) + 2)
    character = rng.randrange(len(lines[line]) + 3 if line < len(lines) else 3)
    at = types.Position(line, character)
    kind = rng.randrange(9)
    if kind == 0:
        await client.text_document_hover_async(types.HoverParams(ident, at))
    elif kind == 1:
        await client.text_document_completion_async(types.CompletionParams(ident, at))
    elif kind == 2:
        await client.text_document_definition_async(types.DefinitionParams(ident, at))
    elif kind == 3:
        context = types.ReferenceContext(include_declaration=True)
        await client.text_document_references_async(types.ReferenceParams(context, ident, at))
    elif kind == 4:
        await client.text_document_document_symbol_async(types.DocumentSymbolParams(ident))
    elif kind == 5:
        whole = types.Range(types.Position(0, 0), types.Position(len(lines), 0))
        await client.text_document_inlay_hint_async(types.InlayHintParams(ident, whole))
    elif kind == 6:
        options = types.FormattingOptions(tab_size=4, insert_spaces=True)
        await client.text_document_formatting_async(types.DocumentFormattingParams(ident, options))
    elif kind == 7:
        await client.text_document_prepare_rename_async(types.PrepareRenameParams(ident, at))
    else:
        # The last diagnostics published, which may be for an older version: a client's
        # quick-fix request often is.
        diagnostics = list(client.diagnostics.get(document, []))
        span = diagnostics[0].range if diagnostics else types.Range(at, at)
        await client.text_document_code_action_async(
            types.CodeActionParams(ident, span, types.CodeActionContext(diagnostics=diagnostics))
        )


@pytest.mark.asyncio
@pytest.mark.parametrize("seed", [1, 2])
async def test_random_typing_never_ends_in_an_internal_error(
    client: LanguageClient, seed: int
) -> None:
    rng = random.Random(seed)
    text = PROGRAM.read_text(encoding="utf-8")
    document = uri(PROGRAM)
    open_document(client, PROGRAM, text)
    version = 1
    parsed = 0
    for _ in range(STEPS):
        version += 1
        change: types.TextDocumentContentChangeEvent
        if rng.random() < 0.3:
            text = rng.choice(STARTS)
            change = types.TextDocumentContentChangeWholeDocument(text=text)
        else:
            text, where, new = _edit(rng, text)
            change = types.TextDocumentContentChangePartial(range=where, text=new)
        client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=document, version=version),
                content_changes=[change],
            )
        )
        await _request(client, rng, document, text)
        parsed += parse(SourceFile(str(PROGRAM), text)).program is not None
    published = await diagnostics_for(client, PROGRAM, version)
    engine = Workspace()
    engine.open(PROGRAM, text, version)
    analysis = engine.analyse(PROGRAM)
    assert analysis is not None
    expected = [d.code for d in analysis.diagnostics]
    assert sorted(str(d.code) for d in published) == sorted(expected)
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(types.TextDocumentIdentifier(document))
    )
    assert symbols is not None  # still answering
    errors = [m.message for m in client.log_messages if m.type <= types.MessageType.Warning]
    assert errors == []
    # The requests reached the stages after the parser often enough to mean something.
    assert parsed >= STEPS // 4
