"""`navlang lsp` end to end on a world built in the test: names with emoji and CJK characters
(UTF-16 positions), rename, quick fixes, a world file edited on disk, and a burst of edits."""

from __future__ import annotations

import asyncio
import os
from pathlib import Path
from typing import Any

import pytest
from lsp_client import (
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

from tests.workspace.workspace_worlds import write_world

PROGRAM = 'start at dock\ngo to "🚀 pad"; go to "倉庫"; go to nowhere\nstop at gate\n'


def utf16(text: str) -> int:
    return len(text.encode("utf-16-le")) // 2


async def opened(client: LanguageClient, folder: Path, text: str) -> Path:
    """`a.nav` with `text` in a world written to `folder`, open and checked once."""
    write_world(folder)
    program = folder / "a.nav"
    open_document(client, program, text)
    await diagnostics_for(client, program, 1)
    return program


@pytest.mark.asyncio
async def test_positions_are_utf16_code_units(client: LanguageClient, tmp_path: Path) -> None:
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    open_document(client, program, PROGRAM)
    [found] = await diagnostics_for(client, program, 1)
    assert found.code == "E201"
    before = 'go to "🚀 pad"; go to "倉庫"; go to '
    start = utf16(before)
    assert start == len(before) + 1  # the rocket is two UTF-16 units, 倉 and 庫 one each
    assert found.range == types.Range(types.Position(1, start), types.Position(1, start + 7))
    shown = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri(program)),
            position=types.Position(1, utf16('go to "🚀 pad"; go to "倉')),
        )
    )
    assert shown is not None and isinstance(shown.contents, types.MarkupContent)
    assert shown.contents.value.startswith("**倉庫**") and "node 11" in shown.contents.value
    assert shown.range == types.Range(
        types.Position(1, utf16('go to "🚀 pad"; go to ')),
        types.Position(1, utf16('go to "🚀 pad"; go to "倉庫"')),
    )
    # Completion inside an opened quote after the rocket replaces the quote and what follows.
    text = PROGRAM.replace("go to nowhere", 'go to "🚀')
    replace_text(client, program, text, 2)
    await diagnostics_for(client, program, 2)
    column = utf16('go to "🚀 pad"; go to "倉庫"; go to "🚀')
    result = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri(program)),
            position=types.Position(1, column),
        )
    )
    assert isinstance(result, types.CompletionList)
    [rocket] = [i for i in result.items if i.label == "🚀 pad"]
    assert isinstance(rocket.text_edit, types.TextEdit)
    assert rocket.text_edit.new_text == '"🚀 pad"'
    assert rocket.text_edit.range == types.Range(
        types.Position(1, column - 3), types.Position(1, column)
    )


@pytest.mark.asyncio
async def test_completion_offers_the_worlds_actions(client: LanguageClient, tmp_path: Path) -> None:
    text = "start at dock\ndo \n"
    program = await opened(client, tmp_path, text)
    result = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri(program)),
            position=types.Position(1, len("do ")),
        )
    )
    assert isinstance(result, types.CompletionList)
    actions = {i.label: i for i in result.items if i.kind == types.CompletionItemKind.Function}
    assert sorted(actions) == ["open door", "photo"]
    assert actions["photo"].detail == "action, 3 s: take a photo"
    edit = actions["open door"].text_edit
    assert isinstance(edit, types.TextEdit) and edit.new_text == '"open door"'


@pytest.mark.asyncio
async def test_rename_across_the_world_and_the_landmark_file(
    client: LanguageClient, tmp_path: Path
) -> None:
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    other = tmp_path / "sub" / "b.nav"
    other.parent.mkdir()
    other.write_text('start at "倉庫"  # from the store\n', encoding="utf-8")
    text = 'start at dock\ngo to "倉庫"\n'
    open_document(client, program, text)
    assert await diagnostics_for(client, program, 1) == []
    where = types.Position(1, utf16('go to "倉'))
    refused = rename(client, program, where, "dock")
    with pytest.raises(JsonRpcException, match="a landmark `dock` already exists"):
        await refused
    edit = await rename(client, program, where, "store room")
    assert edit is not None and edit.document_changes is not None
    changes = {
        c.text_document.uri: c
        for c in edit.document_changes
        if isinstance(c, types.TextDocumentEdit)
    }
    assert sorted(changes) == sorted(uri(p) for p in (program, other, tmp_path / "landmarks.yaml"))
    assert changes[uri(program)].text_document.version == 1
    assert changes[uri(other)].text_document.version is None
    [mine] = changes[uri(program)].edits
    assert isinstance(mine, types.TextEdit) and mine.new_text == '"store room"'
    assert mine.range == types.Range(types.Position(1, 6), types.Position(1, 10))
    [key] = changes[uri(tmp_path / "landmarks.yaml")].edits
    assert isinstance(key, types.TextEdit) and key.new_text == '"store room"'
    lines = (tmp_path / "landmarks.yaml").read_text(encoding="utf-8").splitlines()
    row = lines.index("  倉庫:  # 倉庫")
    assert key.range == types.Range(types.Position(row, 2), types.Position(row, 4))


@pytest.mark.asyncio
async def test_quick_fixes(client: LanguageClient, tmp_path: Path) -> None:
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    titles = []
    for version, text in enumerate(
        ["start at dock\ngo to cafe\n", "start at dock\ngo to café\n"], 1
    ):
        if version == 1:
            open_document(client, program, text)
        else:
            replace_text(client, program, text, version)
        [diagnostic] = await diagnostics_for(client, program, version)
        actions = await quick_fixes(client, program, diagnostic)
        for action in actions:
            assert action.edit is not None
            assert action.edit.changes is not None
            [edit] = action.edit.changes[uri(program)]
            titles.append((diagnostic.code, action.title, edit.new_text, edit.range.start.line))
    assert titles == [
        ("E201", "change to `café`", '"café"', 1),
        ("E004", 'quote the name: "café"', '"café"', 1),
    ]
    fixed = 'start at dock\ngo to "café"\n    left at gate\nstop at dock\n'
    replace_text(client, program, fixed, 3)
    [turn] = await diagnostics_for(client, program, 3)
    assert turn.code == "E504"
    actions = await quick_fixes(client, program, turn)
    [action] = actions
    assert action.edit and action.edit.changes
    [insert] = action.edit.changes[uri(program)]
    assert action.title == "add `go to gate` before it"
    assert insert.new_text == "    go to gate\n"
    assert insert.range == types.Range(types.Position(2, 0), types.Position(2, 0))


@pytest.mark.asyncio
async def test_a_world_file_edited_on_disk_rechecks_its_programs(
    client: LanguageClient, tmp_path: Path
) -> None:
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    open_document(client, program, "start at dock\nstop at gate\n")
    assert await diagnostics_for(client, program, 1) == []
    landmarks = tmp_path / "landmarks.yaml"
    landmarks.write_text(
        landmarks.read_text(encoding="utf-8").replace("gate:", "exit:"), encoding="utf-8"
    )
    stat = landmarks.stat()
    os.utime(landmarks, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    published = len(client.published)  # type: ignore[attr-defined]
    client.workspace_did_change_watched_files(
        types.DidChangeWatchedFilesParams(
            changes=[types.FileEvent(uri=uri(landmarks), type=types.FileChangeType.Changed)]
        )
    )
    [found] = await diagnostics_for(client, program, 1, after=published)
    assert found.code == "E201" and found.message.startswith("unknown landmark `gate`")


@pytest.mark.asyncio
async def test_a_burst_of_edits_ends_with_the_last_version_only(
    client: LanguageClient, tmp_path: Path
) -> None:
    write_world(tmp_path)
    program = tmp_path / "a.nav"

    # Each version compiles a long loop, so a check is still running when the next edit comes;
    # only the last one also drives to where the robot already is (W501, a compile warning).
    def text(version: int) -> str:
        again = "go to dock\n" if version == 50 else ""
        return f"start at dock\n{again}loop {2000 + version} <\n  go to gate\n  go to dock\n>\n"

    open_document(client, program, text(1))
    for version in range(2, 51):
        replace_text(client, program, text(version), version)
    [found] = await diagnostics_for(client, program, 50)
    assert found.code == "W501" and found.range.start.line == 1
    versions = [p.version for p in client.published if p.uri == uri(program)]  # type: ignore[attr-defined]
    assert versions[-1] == 50
    assert len(versions) < 50  # stale versions were dropped, not all published
    assert versions == sorted(versions)


@pytest.mark.asyncio
async def test_navigation_outline_formatting_and_hints_on_a_built_world(
    client: LanguageClient, tmp_path: Path
) -> None:
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    (tmp_path / "b.nav").write_text('go to "🚀 pad"\n', encoding="utf-8")
    text = 'start at dock\navoid "café" within 0.5 m <\ngo to   "🚀 pad"\n>\nstop at "倉庫"\n'
    open_document(client, program, text)
    assert await diagnostics_for(client, program, 1) == []
    rocket = types.Position(2, utf16('go to   "🚀'))
    target = await client.text_document_definition_async(
        types.DefinitionParams(
            text_document=types.TextDocumentIdentifier(uri(program)), position=rocket
        )
    )
    assert isinstance(target, types.Location) and target.uri == uri(tmp_path / "landmarks.yaml")
    row = (
        (tmp_path / "landmarks.yaml").read_text("utf-8").splitlines().index('  "🚀 pad":  # 🚀 pad')
    )
    # The whole key, quotes included.
    assert target.range == types.Range(
        types.Position(row, 2), types.Position(row, 2 + utf16('"🚀 pad"'))
    )
    found = await client.text_document_references_async(
        types.ReferenceParams(
            context=types.ReferenceContext(include_declaration=False),
            text_document=types.TextDocumentIdentifier(uri(program)),
            position=rocket,
        )
    )
    assert found is not None
    assert sorted((f.uri.rsplit("/", 1)[1], f.range.start.line) for f in found) == [
        ("a.nav", 2),
        ("b.nav", 0),
    ]
    outline = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=types.TextDocumentIdentifier(uri(program)))
    )
    assert outline is not None
    top = [s for s in outline if isinstance(s, types.DocumentSymbol)]
    assert [s.name for s in top] == ["start at dock", 'avoid "café" within 0.5 m', 'stop at "倉庫"']
    assert [c.name for c in top[1].children or []] == ['go to "🚀 pad"']
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri(program)),
            options=types.FormattingOptions(tab_size=4, insert_spaces=True),
        )
    )
    assert edits is not None and [e.new_text for e in edits] == ['    go to "🚀 pad"\n']
    hints = await client.text_document_inlay_hint_async(
        types.InlayHintParams(
            text_document=types.TextDocumentIdentifier(uri(program)),
            range=types.Range(types.Position(0, 0), types.Position(5, 0)),
        )
    )
    assert hints is not None
    ends = [(h.position.line, h.position.character) for h in hints]
    assert ends == [(0, 13), (2, utf16('go to   "🚀 pad"')), (4, utf16('stop at "倉庫"'))]


def formatting_range(
    path: Path, first: int, end: types.Position
) -> types.DocumentRangeFormattingParams:
    return types.DocumentRangeFormattingParams(
        text_document=types.TextDocumentIdentifier(uri(path)),
        range=types.Range(types.Position(first, 0), end),
        options=types.FormattingOptions(tab_size=4, insert_spaces=True),
    )


@pytest.mark.asyncio
async def test_range_formatting_edits_only_the_lines_asked_for(
    client: LanguageClient, tmp_path: Path
) -> None:
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    # Five neighbouring lines to format: difflib makes them one changed block.
    text = "start at  dock\ngo to   gate\ngo  to dock\ngo to  gate\nstop at  dock\n"
    open_document(client, program, text)
    await diagnostics_for(client, program, 1)
    line_two = types.TextEdit(
        types.Range(types.Position(2, 0), types.Position(3, 0)), "go to dock\n"
    )
    for end in (types.Position(2, 4), types.Position(3, 0)):  # a whole-line selection ends at 3:0
        edits = await client.text_document_range_formatting_async(formatting_range(program, 2, end))
        assert edits is not None and list(edits) == [line_two]
    everything = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            types.TextDocumentIdentifier(uri(program)), types.FormattingOptions(4, True)
        )
    )
    assert everything is not None and len(everything) == 5
    # A line split in two changes the line count: its block is taken whole or not at all.
    split = "start at dock\ngo to gate; go to dock\nstop at  gate\n"
    replace_text(client, program, split, 2)
    await diagnostics_for(client, program, 2)
    outside = await client.text_document_range_formatting_async(
        formatting_range(program, 2, types.Position(3, 0))
    )
    assert outside is not None and list(outside) == []
    whole = await client.text_document_range_formatting_async(
        formatting_range(program, 1, types.Position(3, 0))
    )
    assert whole is not None and list(whole) == [
        types.TextEdit(
            types.Range(types.Position(1, 0), types.Position(3, 0)),
            "go to gate\ngo to dock\nstop at gate\n",
        )
    ]


async def completion_labels(
    client: LanguageClient, program: Path, line: int, character: int
) -> list[str]:
    """The labels of the completion offered at a position, as typing a space asks for it."""
    result = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri(program)),
            position=types.Position(line, character),
            context=types.CompletionContext(
                trigger_kind=types.CompletionTriggerKind.TriggerCharacter,
                trigger_character=" ",
            ),
        )
    )
    assert isinstance(result, types.CompletionList)
    return [i.label for i in result.items]


@pytest.mark.asyncio
async def test_no_completion_inside_a_comment(client: LanguageClient, tmp_path: Path) -> None:
    text = 'start at dock\ngo to gate  # note \ngo to "a # b\n'
    program = await opened(client, tmp_path, text)

    async def labels(line: int, character: int) -> list[str]:
        return await completion_labels(client, program, line, character)

    assert await labels(1, len("go to gate  # note ")) == []
    assert await labels(1, len("go to gate  #")) == []
    assert "dock" in await labels(1, len("go to gate  "))  # right before the `#`
    assert "dock" in await labels(1, len("go to "))
    # A `#` inside a quoted name, closed or not, starts no comment.
    assert "dock" in await labels(2, len('go to "a # '))


@pytest.mark.asyncio
async def test_no_completion_inside_a_comment_of_a_broken_program(
    client: LanguageClient, tmp_path: Path
) -> None:
    """A program with syntax errors, CRLF line ends and a U+2028 in a comment: asked once the
    check of a version is published (its parse's comments) and at once after an edit."""
    text = 'start at dock\r\ngo to  # why\r\ngo to "x#y" # z\u2028 \r\nloop 2 <\r\n'
    program = await opened(client, tmp_path, text)

    async def answers() -> list[bool]:
        where = [
            (1, "go to  #"),
            (1, "go to  # why"),  # the line's end: the CR LF is no part of the line
            (2, 'go to "x#y" # z\u2028 '),  # U+2028 is no line break
            (1, "go to  "),  # right before the `#`
            (2, 'go to "x#'),  # inside a quoted name
        ]
        return [
            "dock" in await completion_labels(client, program, line, len(before))
            for line, before in where
        ]

    expected = [False, False, False, True, True]
    assert await answers() == expected
    replace_text(client, program, text.replace("why", "why not"), 2)
    assert await answers() == expected


@pytest.mark.asyncio
async def test_a_rename_is_prepared_first(client: LanguageClient, tmp_path: Path) -> None:
    """A client that prepares renames (VS Code's does) hears it may ask first, so a rename on a
    keyword is refused before the user types a new name."""
    capabilities = client.server_capabilities  # type: ignore[attr-defined]
    assert capabilities.rename_provider == types.RenameOptions(prepare_provider=True)
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    open_document(client, program, 'start at dock\ngo to "倉庫"\n')
    await diagnostics_for(client, program, 1)

    async def prepare(where: types.Position) -> object:
        return await client.text_document_prepare_rename_async(
            types.PrepareRenameParams(types.TextDocumentIdentifier(uri(program)), where)
        )

    assert await prepare(types.Position(1, 1)) is None  # on `go`
    prepared = await prepare(types.Position(1, utf16('go to "倉')))
    assert isinstance(prepared, types.PrepareRenamePlaceholder)
    assert prepared.placeholder == "倉庫"
    assert prepared.range == types.Range(types.Position(1, 6), types.Position(1, 10))


@pytest.mark.asyncio
async def test_the_server_asks_for_open_landmark_files(client: LanguageClient) -> None:
    """Synced on the server's request rather than by the client's document selector, which
    would register every feature for YAML too (tests/test_editors.py)."""

    async def asked() -> dict[str, Any]:
        while len(client.registrations) < 4:  # type: ignore[attr-defined]
            await asyncio.sleep(0.01)
        return {r.method: r.register_options for r in client.registrations}  # type: ignore[attr-defined]

    options = await asyncio.wait_for(asked(), 30)
    notifications = [
        types.TEXT_DOCUMENT_DID_OPEN,
        types.TEXT_DOCUMENT_DID_CHANGE,
        types.TEXT_DOCUMENT_DID_SAVE,
        types.TEXT_DOCUMENT_DID_CLOSE,
    ]
    assert sorted(options) == sorted(notifications)
    selector = [{"pattern": "**/landmarks.yaml", "scheme": "file"}]
    assert all(o["documentSelector"] == selector for o in options.values())
    assert (
        options[types.TEXT_DOCUMENT_DID_CHANGE]["syncKind"]
        == types.TextDocumentSyncKind.Incremental
    )


@pytest.mark.asyncio
async def test_formatting_counts_lines_as_lsp_does(client: LanguageClient, tmp_path: Path) -> None:
    # U+2028 in a comment is no line break for LSP (nor for navlang); Python's splitlines
    # would count one and put the edit a line too low.
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    open_document(client, program, "# a\u2028b\nstart at  dock\nstop at dock\n")
    await diagnostics_for(client, program, 1)
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            types.TextDocumentIdentifier(uri(program)), types.FormattingOptions(4, True)
        )
    )
    assert edits is not None and list(edits) == [
        types.TextEdit(types.Range(types.Position(1, 0), types.Position(2, 0)), "start at dock\n")
    ]


@pytest.mark.asyncio
async def test_a_document_opened_through_a_symlinked_folder(
    client: LanguageClient, tmp_path: Path
) -> None:
    """The client names the document by the path it opened (macOS's `/tmp` is a link to
    `/private/tmp`): diagnostics and edits must reach that URI, not the file's real path."""
    real = tmp_path / "real"
    write_world(real)
    link = tmp_path / "link"
    link.symlink_to(real, target_is_directory=True)
    program = link / "a.nav"
    open_document(client, program, "start at dock\ngo to gat\n")
    [unknown] = await diagnostics_for(client, program, 1)
    assert unknown.code == "E201"
    where = types.Position(0, len("start at d"))
    edit = await rename(client, program, where, "quay")
    assert edit is not None and edit.document_changes is not None
    [mine] = [
        c
        for c in edit.document_changes
        if isinstance(c, types.TextDocumentEdit) and c.text_document.uri == uri(program)
    ]
    assert mine.text_document.version == 1
    client.text_document_did_close(
        types.DidCloseTextDocumentParams(types.TextDocumentIdentifier(uri(program)))
    )

    async def cleared() -> None:
        while list(client.diagnostics.get(uri(program), [unknown])) != []:
            await asyncio.sleep(0.01)

    await asyncio.wait_for(cleared(), 30)
