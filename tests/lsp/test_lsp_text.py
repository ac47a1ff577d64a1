"""The client's text and navlang's: a document as an editor sends it may start with a byte
order mark, may hold characters Python's `str.splitlines` breaks at but LSP does not (U+2028,
form feed, ...) and bare CRs that LSP counts as line ends but navlang does not, and the client
may count columns in UTF-8. Every position the server takes or gives must be the client's."""

from __future__ import annotations

from pathlib import Path

import pytest
import pytest_lsp
from lsp_client import CONFIG, ROOT, diagnostics_for, open_document, quick_fixes, rename, uri
from lsprotocol import types
from pytest_lsp import LanguageClient

from navlang.lsp.positions import from_position, lsp_lines, position
from navlang.source import SourceFile
from tests.workspace.workspace_worlds import write_world

BOM = "\ufeff"


def change(client: LanguageClient, path: Path, version: int, where: types.Range, text: str) -> None:
    """An incremental change, as editors send them."""
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri(path), version=version),
            content_changes=[types.TextDocumentContentChangePartial(range=where, text=text)],
        )
    )


def at(line: int, character: int) -> types.Position:
    return types.Position(line, character)


def document(path: Path) -> types.TextDocumentIdentifier:
    return types.TextDocumentIdentifier(uri(path))


@pytest.mark.asyncio
@pytest.mark.parametrize("odd", ["\u2028", "\u2029", "\x0c", "\x0b", "\x85", "\x1c"])
async def test_an_edit_below_a_character_python_breaks_lines_at(
    client: LanguageClient, tmp_path: Path, odd: str
) -> None:
    """pygls keeps a document as `str.splitlines` lines, which also end at these characters:
    an incremental change below one was applied a line too high."""
    program = tmp_path / "a.nav"
    open_document(client, program, f"start at door  # a{odd}comment\ngo to a\ngo to b\n")
    assert await diagnostics_for(client, program, 1) == []
    change(client, program, 2, types.Range(at(2, 6), at(2, 7)), "c d")  # `go to c d`
    [found] = await diagnostics_for(client, program, 2)
    assert found.code == "E001" and found.range == types.Range(at(2, 8), at(2, 9))


@pytest.mark.asyncio
async def test_a_bare_cr_is_a_line_end_for_the_client(
    client: LanguageClient, tmp_path: Path
) -> None:
    """navlang reads on after a bare CR (a comment ends there, and code may follow on the same
    line); the client shows a new line."""
    program = tmp_path / "a.nav"
    open_document(client, program, "start at a  # c\rgo to b\n")
    [found] = await diagnostics_for(client, program, 1)
    assert found.code == "E001" and found.range == types.Range(at(1, 0), at(1, 2))


@pytest.mark.asyncio
async def test_a_document_that_starts_with_a_byte_order_mark(
    client: LanguageClient, tmp_path: Path
) -> None:
    """The front end reads the text without its BOM; a client that sends it counts it as the
    first character of line 0."""
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    on_disk = tmp_path / "b.nav"
    on_disk.write_text(BOM + "start at dock\ngo to gate\n", encoding="utf-8")
    open_document(client, program, BOM + "start at dock; go to gat\ngo to  gate\n")
    [unknown] = await diagnostics_for(client, program, 1)
    assert unknown.code == "E201"
    assert unknown.range == types.Range(at(0, 1 + 21), at(0, 1 + 24))
    # The quick fix is found for the client's range, and edits the client's text.
    [fix] = [a for a in await quick_fixes(client, program, unknown) if "gate" in a.title]
    assert fix.edit is not None and fix.edit.changes is not None
    [edit] = fix.edit.changes[uri(program)]
    assert edit.range == unknown.range

    dock = at(0, 1 + len("start at d"))
    shown = await client.text_document_hover_async(types.HoverParams(document(program), dock))
    assert shown is not None and shown.range == types.Range(at(0, 10), at(0, 14))
    target = await client.text_document_definition_async(
        types.DefinitionParams(document(program), dock)
    )
    assert isinstance(target, types.Location) and target.uri.endswith("landmarks.yaml")
    prepared = await client.text_document_prepare_rename_async(
        types.PrepareRenameParams(document(program), dock)
    )
    assert isinstance(prepared, types.PrepareRenamePlaceholder)
    assert prepared.range == types.Range(at(0, 10), at(0, 14))

    # Every use is renamed, the one on the first line too, in the open document and on disk
    # (which an editor opens without its BOM, as navlang reads it).
    changed = await rename(client, program, dock, "quay")
    assert changed is not None and changed.document_changes is not None
    edits = {
        c.text_document.uri: sorted((e.range.start.line, e.range.start.character) for e in c.edits)
        for c in changed.document_changes
        if isinstance(c, types.TextDocumentEdit)
    }
    assert edits[uri(program)] == [(0, 10)]
    assert edits[uri(on_disk)] == [(0, 9)]

    outline = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(document(program))
    )
    assert outline is not None
    first = outline[0]
    assert isinstance(first, types.DocumentSymbol)
    assert first.range == types.Range(at(0, 1), at(0, 14))

    # Formatting keeps the BOM: its edit of the first line starts after it.
    edits_made = await client.text_document_formatting_async(
        types.DocumentFormattingParams(document(program), types.FormattingOptions(4, True))
    )
    assert edits_made is not None and list(edits_made) == [
        types.TextEdit(types.Range(at(0, 1), at(2, 0)), "start at dock\ngo to gat\ngo to gate\n")
    ]

    completed = await client.text_document_completion_async(
        types.CompletionParams(document(program), at(1, len("go to  ga")))
    )
    assert isinstance(completed, types.CompletionList)
    [gate] = [i for i in completed.items if i.label == "gate"]
    assert isinstance(gate.text_edit, types.TextEdit)
    assert gate.text_edit.range == types.Range(at(1, 7), at(1, 11))


@pytest_lsp.fixture(config=CONFIG)
async def utf8_client(lsp_client: LanguageClient):  # type: ignore[no-untyped-def]
    """A client that counts columns in UTF-8 bytes, as Neovim and Helix offer first."""
    result = await lsp_client.initialize_session(
        types.InitializeParams(
            capabilities=types.ClientCapabilities(
                general=types.GeneralClientCapabilities(
                    position_encodings=[types.PositionEncodingKind.Utf8]
                )
            ),
            root_uri=uri(ROOT),
        )
    )
    assert result.capabilities.position_encoding == types.PositionEncodingKind.Utf8
    yield
    await lsp_client.shutdown_session()


@pytest.mark.asyncio
async def test_formatting_a_last_line_without_newline_in_utf8(
    utf8_client: LanguageClient, tmp_path: Path
) -> None:
    program = tmp_path / "a.nav"
    last = 'go  to "🙂 é"'
    open_document(utf8_client, program, f"start at a\n{last}")
    await diagnostics_for(utf8_client, program, 1)
    edits = await utf8_client.text_document_formatting_async(
        types.DocumentFormattingParams(document(program), types.FormattingOptions(4, True))
    )
    assert edits is not None and list(edits) == [
        types.TextEdit(types.Range(at(1, 0), at(1, len(last.encode("utf-8")))), 'go to "🙂 é"\n')
    ]


@pytest.mark.asyncio
async def test_completing_the_second_name_of_a_visit(
    client: LanguageClient, tmp_path: Path
) -> None:
    """The word being completed ends at the `,`: the first name stays."""
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    open_document(client, program, "start at dock\nvisit dock,ga\n")
    await diagnostics_for(client, program, 1)
    completed = await client.text_document_completion_async(
        types.CompletionParams(document(program), at(1, len("visit dock,ga")))
    )
    assert isinstance(completed, types.CompletionList)
    [gate] = [i for i in completed.items if i.label == "gate"]
    assert isinstance(gate.text_edit, types.TextEdit)
    assert gate.text_edit.range == types.Range(at(1, 11), at(1, 13))


@pytest.mark.parametrize("encoding", ["utf-8", "utf-16", "utf-32"])
def test_positions_round_trip_through_the_clients_text(encoding: str) -> None:
    """Every navlang position of a text with a BOM, bare CRs, CRLFs, astral and wide
    characters maps to the client's position of the same character, and back."""
    text = BOM + 'start at "🙂"  # a\rb\r\ngo to "東京"\r\r\n\u2028x\n'
    client = SourceFile("a.nav", text)
    navlang = SourceFile("a.nav", text.removeprefix(BOM))
    lines = lsp_lines(text)
    assert len(lines) == 5
    for offset in range(len(navlang.text) + 1):
        line, column = navlang.position(offset)
        where = position(client, line, column, encoding)
        # The client's character at `where` is navlang's at `offset` (one after it: the BOM).
        before = lines[where.line] if where.line < len(lines) else ""
        index = units = 0
        while units < where.character:
            units += _units(before[index], encoding)
            index += 1
        assert units == where.character
        if navlang.text[offset : offset + 1] in ("\r", "\n"):
            continue  # a line end: the client has it at the end of the line, or the next one
        assert sum(len(x) for x in lines[: where.line]) + index == offset + 1, (offset, where)
        assert from_position(client, where, encoding) == (line, column)


def _units(character: str, encoding: str) -> int:
    if encoding == "utf-8":
        return len(character.encode("utf-8"))
    if encoding == "utf-16":
        return len(character.encode("utf-16-le")) // 2
    return 1


@pytest.mark.parametrize("encoding", ["utf-8", "utf-16", "utf-32"])
@pytest.mark.parametrize(
    "text",
    [
        BOM + "\n\r\ngo to b;# c\r\n; go to b \r\n\r\n# x\r \n",  # blank first lines: inserts
        BOM + "start at a; go to b",  # one line, no line end
        BOM + "start at a\r\nloop 2 <  go to b;go to c>\r\n",
        'start at a  # c\r\r\ngo  to "🙂 é"',  # a bare CR before the CR LF
        "\n\n\nstart at a\n\n\n\ngo to b\n\n\n",
        "",
    ],
)
def test_formatting_edits_make_the_formatted_text(text: str, encoding: str) -> None:
    """The edits, applied as a client applies them to its text, give the formatted program
    (after the BOM, which stays)."""
    from navlang.lang.formatter import format_program
    from navlang.lang.parser import parse
    from navlang.lsp.edits import _edit, _line_edits

    navlang = SourceFile("a.nav", text.removeprefix(BOM))
    program = parse(navlang).program
    assert program is not None
    formatted = format_program(program, navlang)
    client = SourceFile("a.nav", text)
    edits = [_edit(client, *e, encoding) for e in _line_edits(client, formatted)]
    lines = lsp_lines(text)

    def offset(where: types.Position) -> int:
        if where.line >= len(lines):
            return len(text)
        start = sum(len(x) for x in lines[: where.line])
        shown, index, count = lines[where.line].rstrip("\r\n"), 0, 0
        while count < where.character and index < len(shown):
            count += _units(shown[index], encoding)
            index += 1
        return start + index

    result = text
    for edit in sorted(edits, key=lambda e: (e.range.start.line, e.range.start.character))[::-1]:
        start, end = offset(edit.range.start), offset(edit.range.end)
        assert start <= end
        result = result[:start] + edit.new_text + result[end:]
    assert result == (BOM if text.startswith(BOM) else "") + formatted


def utf16(text: str) -> int:
    return len(text.encode("utf-16-le")) // 2


@pytest.mark.asyncio
async def test_completing_inside_a_quoted_name_replaces_all_of_it(
    client: LanguageClient, tmp_path: Path
) -> None:
    """A space inside quotes is part of the name: the edit starts at the opening quote, and
    ends after the closing one (when there is one)."""
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    lines = [
        "start at dock",
        'go to "🚀 p',
        'go to "🚀 pad"; stop at gate',
        'go to "x y"; go to "🚀 p',
    ]
    open_document(client, program, "\n".join(lines) + "\n")
    await diagnostics_for(client, program, 1)
    replaced = []
    for line, before in [(1, 'go to "🚀 p'), (2, 'go to "🚀 p'), (3, 'go to "x y"; go to "🚀 p')]:
        completed = await client.text_document_completion_async(
            types.CompletionParams(document(program), at(line, utf16(before)))
        )
        assert isinstance(completed, types.CompletionList)
        [rocket] = [i for i in completed.items if i.label == "🚀 pad"]
        assert isinstance(rocket.text_edit, types.TextEdit)
        assert rocket.text_edit.new_text == '"🚀 pad"'
        edit = rocket.text_edit.range
        replaced.append((edit.start.line, edit.start.character, edit.end.character))
    assert replaced == [
        (1, 6, utf16('go to "🚀 p')),
        (2, 6, utf16('go to "🚀 pad"')),
        (3, utf16('go to "x y"; go to '), utf16('go to "x y"; go to "🚀 p')),
    ]
