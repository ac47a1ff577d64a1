"""`navlang lsp` end to end over stdio on the office sample: diagnostics as the text changes,
completion, hover, definition, references, rename, quick fixes, formatting, outline and inlay
hints."""

from __future__ import annotations

import re

import pytest
from lsp_client import (
    ROOT,
    diagnostics_for,
    open_document,
    quick_fixes,
    rename,
    replace_text,
    uri,
)
from lsprotocol import types
from pygls.exceptions import JsonRpcException
from pytest_lsp import LanguageClient

OFFICE = ROOT / "programs" / "office"
MCS2 = OFFICE / "mcs2.nav"
TEXT = MCS2.read_text(encoding="utf-8")
LANDMARK_LINES = {  # 0-based line of each name in programs/office/landmarks.yaml
    n: i
    for i, line in enumerate((OFFICE / "landmarks.yaml").read_text().splitlines())
    for n in ("door", "pillar", "sign", "exit", "corner")
    if line.strip() == f"{n}:"
}


def at(text: str, needle: str, offset: int = 0) -> types.Position:
    """The position of `needle` in `text` (plus `offset` characters; ASCII text)."""
    index = text.index(needle) + offset
    line = text.count("\n", 0, index)
    return types.Position(line, index - (text.rfind("\n", 0, index) + 1))


@pytest.mark.asyncio
async def test_diagnostics_follow_the_text(client: LanguageClient) -> None:
    open_document(client, MCS2, TEXT)
    assert await diagnostics_for(client, MCS2, 1) == []
    broken = TEXT.replace("go to exit", "go to exti")
    replace_text(client, MCS2, broken, 2)
    [found] = await diagnostics_for(client, MCS2, 2)
    assert found.code == "E201" and found.severity == types.DiagnosticSeverity.Error
    assert found.message.startswith("unknown landmark `exti`")
    assert "help: did you mean `exit`?" in found.message
    start = at(broken, "exti")
    assert found.range == types.Range(start, types.Position(start.line, start.character + 4))
    assert found.code_description is not None
    assert found.code_description.href.endswith("docs/errors.md#e201-unknown-landmark")
    assert found.related_information is not None
    [related] = found.related_information
    assert related.location.uri == uri(OFFICE / "landmarks.yaml")
    assert related.location.range.start.line == LANDMARK_LINES["exit"]
    actions = await quick_fixes(client, MCS2, found)
    assert [a.title for a in actions] == ["change to `exit`"]
    # A compile error (Algorithm 2) once the front end is clean: turning where no exit is.
    turned = TEXT.replace("go to exit", "go to exit\nright at exit")
    replace_text(client, MCS2, turned, 3)
    codes = {d.code for d in await diagnostics_for(client, MCS2, 3)}
    assert codes & {"E503", "E504", "E505"}
    # The misspelling is gone: its diagnostic, still in the client's hands, has no fix.
    assert await quick_fixes(client, MCS2, found) == []


@pytest.mark.asyncio
async def test_completion_hover_and_definition(client: LanguageClient) -> None:
    text = TEXT + "go to \n"
    open_document(client, MCS2, text)
    await diagnostics_for(client, MCS2, 1)
    where = types.Position(text.count("\n") - 1, len("go to "))
    result = await client.text_document_completion_async(
        types.CompletionParams(types.TextDocumentIdentifier(uri(MCS2)), where)
    )
    assert isinstance(result, types.CompletionList)
    names = {i.label: i for i in result.items if i.kind == types.CompletionItemKind.Value}
    assert sorted(names) == ["corner", "door", "exit", "pillar", "sign"]
    assert names["door"].detail == "node 37, keyframe 37, component 0"
    labels = {i.label for i in result.items}
    assert {"loop", "avoid", "within", "loop N < … >", "avoid NAME within R m < … >"} <= labels

    replace_text(client, MCS2, TEXT, 2)
    await diagnostics_for(client, MCS2, 2)
    shown = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri(MCS2)), at(TEXT, "start at door", 10))
    )
    assert shown is not None and isinstance(shown.contents, types.MarkupContent)
    value = shown.contents.value
    assert "**door** — office door" in value and "node 37" in value and "keyframe 37" in value
    assert "camera 1, box [188, 0, 229, 600]" in value and "roadmap component 0" in value
    assert "(data:image/jpeg;base64," in value
    statement = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri(MCS2)), at(TEXT, "go to pillar", 1))
    )
    assert statement is not None and isinstance(statement.contents, types.MarkupContent)
    assert statement.contents.value.startswith("`go to pillar` compiled to:")
    assert "node 37 → node 5" in statement.contents.value

    target = await client.text_document_definition_async(
        types.DefinitionParams(types.TextDocumentIdentifier(uri(MCS2)), at(TEXT, "go to pillar", 8))
    )
    assert isinstance(target, types.Location)
    assert target.uri == uri(OFFICE / "landmarks.yaml")
    assert target.range.start == types.Position(LANDMARK_LINES["pillar"], 2)


@pytest.mark.asyncio
async def test_references_span_every_program_of_the_world(client: LanguageClient) -> None:
    open_document(client, MCS2, TEXT)
    await diagnostics_for(client, MCS2, 1)
    found = await client.text_document_references_async(
        types.ReferenceParams(
            text_document=types.TextDocumentIdentifier(uri(MCS2)),
            position=at(TEXT, "stop at corner", 8),
            context=types.ReferenceContext(include_declaration=True),
        )
    )
    assert found is not None
    files = sorted({f.uri.rsplit("/", 1)[1] for f in found})
    expected = sorted(
        p.name for p in OFFICE.glob("*.nav") if "corner" in p.read_text(encoding="utf-8")
    )
    assert files == sorted([*expected, "landmarks.yaml"])


@pytest.mark.asyncio
async def test_formatting_outline_and_inlay_hints(client: LanguageClient) -> None:
    patrol = OFFICE / "patrol.nav"
    text = patrol.read_text(encoding="utf-8")
    messy = text.replace("    go to corner", "go to   corner")
    open_document(client, patrol, messy)
    assert await diagnostics_for(client, patrol, 1) == []
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            types.TextDocumentIdentifier(uri(patrol)), types.FormattingOptions(4, True)
        )
    )
    assert edits is not None and len(edits) == 1
    assert edits[0].new_text == "    go to corner\n"
    line = messy.splitlines().index("go to   corner")
    ranged = await client.text_document_range_formatting_async(
        types.DocumentRangeFormattingParams(
            types.TextDocumentIdentifier(uri(patrol)),
            types.Range(types.Position(0, 0), types.Position(line - 1, 0)),
            types.FormattingOptions(4, True),
        )
    )
    assert ranged is not None and list(ranged) == []

    outline = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(types.TextDocumentIdentifier(uri(patrol)))
    )
    assert outline is not None
    top = [s for s in outline if isinstance(s, types.DocumentSymbol)]
    assert [s.name for s in top] == [
        "start at door",
        "go to pillar",
        "avoid sign",
        "go to exit",
        "loop 2",
        "stop at door",
    ]
    assert [c.name for c in top[4].children or []] == [
        "go to corner",
        "right at corner",
        "go to sign",
    ]

    hints = await client.text_document_inlay_hint_async(
        types.InlayHintParams(
            types.TextDocumentIdentifier(uri(patrol)),
            types.Range(types.Position(0, 0), types.Position(len(messy.splitlines()), 0)),
        )
    )
    assert hints is not None
    labels = [str(h.label) for h in hints]
    assert len(labels) == 6  # start, pillar, exit, corner and sign in the loop, door
    # The time shows once the language has timing (segments with a duration).
    assert all(re.fullmatch(r"\d+\.\d m(, \d+\.\d s)?( \(2 runs\))?", label) for label in labels)
    assert labels[0].startswith("0.0 m")  # `start at` drives nowhere
    assert sum("(2 runs)" in label for label in labels) == 2


@pytest.mark.asyncio
async def test_rename_on_the_office_edits_every_program_and_the_landmark_file(
    client: LanguageClient,
) -> None:
    open_document(client, MCS2, TEXT)
    await diagnostics_for(client, MCS2, 1)
    where = at(TEXT, "\navoid sign", 8)
    prepared = await client.text_document_prepare_rename_async(
        types.PrepareRenameParams(
            text_document=types.TextDocumentIdentifier(uri(MCS2)), position=where
        )
    )
    assert isinstance(prepared, types.PrepareRenamePlaceholder) and prepared.placeholder == "sign"
    with pytest.raises(JsonRpcException, match="a landmark `door` already exists"):
        await rename(client, MCS2, where, "door")
    edit = await rename(client, MCS2, where, "fire sign")
    assert edit is not None and edit.document_changes is not None
    files = {}
    for change in edit.document_changes:
        assert isinstance(change, types.TextDocumentEdit)
        files[change.text_document.uri.rsplit("/", 1)[1]] = change.edits
    users = [p.name for p in sorted(OFFICE.glob("*.nav")) if "sign" in p.read_text("utf-8")]
    assert sorted(files) == sorted([*users, "landmarks.yaml"])
    assert all(e.new_text == '"fire sign"' for edits in files.values() for e in edits)
    [key] = files["landmarks.yaml"]
    assert key.range.start == types.Position(LANDMARK_LINES["sign"], 2)
    # Nothing was written: the editor applies the edit.
    assert "  sign:" in (OFFICE / "landmarks.yaml").read_text(encoding="utf-8")


@pytest.mark.asyncio
async def test_rename_edits_the_landmark_file_as_the_editor_has_it(
    client: LanguageClient,
) -> None:
    """An open landmark file with unsaved changes is renamed in its editor text, and the edit
    carries that text's version: edits at the disk's positions would land on the wrong lines."""
    landmarks = OFFICE / "landmarks.yaml"
    unsaved = "# a note not saved yet\n# and another\n" + landmarks.read_text(encoding="utf-8")
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(types.TextDocumentItem(uri(landmarks), "yaml", 7, unsaved))
    )
    open_document(client, MCS2, TEXT)
    await diagnostics_for(client, MCS2, 1)
    edit = await rename(client, MCS2, at(TEXT, "\navoid sign", 8), "fire sign")
    assert edit is not None and edit.document_changes is not None
    [change] = [
        c
        for c in edit.document_changes
        if isinstance(c, types.TextDocumentEdit) and c.text_document.uri == uri(landmarks)
    ]
    assert change.text_document.version == 7
    [key] = change.edits
    assert key.range.start == types.Position(LANDMARK_LINES["sign"] + 2, 2)
    line = unsaved.splitlines()[key.range.start.line]
    assert line[key.range.start.character : key.range.end.character] == "sign"
    # Unsaved changes that are no landmark file: refused, not guessed at.
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri(landmarks), version=8),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text="landmarks: [\n")],
        )
    )
    with pytest.raises(JsonRpcException, match="unsaved changes"):
        await rename(client, MCS2, at(TEXT, "\navoid sign", 8), "fire sign")
