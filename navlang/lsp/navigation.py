"""Go to definition (a landmark's entry in the landmark file), find references (every program of
the world, open or on disk) and rename (those and the landmark file, as one workspace edit)."""

from __future__ import annotations

from pathlib import Path

from lsprotocol import types
from pygls.exceptions import JsonRpcException

from navlang.lang.ast import Name
from navlang.lsp.context import Context
from navlang.lsp.positions import from_position, span_range
from navlang.names import normal_name
from navlang.source import SourceFile, Span
from navlang.workspace.lookup import name_at, occurrences
from navlang.workspace.rename import rename_landmark
from navlang.workspace.worlds import WorldState

# LSP's RequestFailed: the request was valid but cannot be carried out (a refused rename).
REQUEST_FAILED = -32803


def _name(context: Context, uri: str, where: types.Position) -> tuple[Name, WorldState] | None:
    analysis = context.analysis(uri)
    source = context.source(uri)
    if analysis is None or analysis.program is None or analysis.source is None or source is None:
        return None
    line, column = from_position(source, where, context.encoding)
    name = name_at(analysis.program, line, column)
    if name is None or analysis.world is None:
        return None
    return name, analysis.world


def _location(context: Context, path: Path | str, span: Span) -> types.Location | None:
    source = context.texts()(str(path))
    if source is None:
        return None
    return types.Location(context.uri(path), span_range(source, span, context.encoding))


def definition(
    context: Context, params: types.DefinitionParams | types.ReferenceParams
) -> types.Location | None:
    found = _name(context, params.text_document.uri, params.position)
    if found is None:
        return None
    name, state = found
    span = state.table.spans.get(normal_name(name.text)) if state.table else None
    if span is None or state.landmark_file is None:
        return None
    return _location(context, state.landmark_file, span)


def references(context: Context, params: types.ReferenceParams) -> list[types.Location]:
    found = _name(context, params.text_document.uri, params.position)
    if found is None:
        return []
    name, state = found
    programs = context.engine.programs_of_world(state.path)
    out = [_location(context, o.path, o.span) for o in occurrences(programs, name.text)]
    if params.context.include_declaration:
        out.append(definition(context, params))
    return [o for o in out if o is not None]


def prepare_rename(
    context: Context, params: types.PrepareRenameParams
) -> types.PrepareRenamePlaceholder | None:
    found = _name(context, params.text_document.uri, params.position)
    source = context.source(params.text_document.uri)
    if found is None or source is None:
        return None
    name, _ = found
    return types.PrepareRenamePlaceholder(
        range=span_range(source, name.span, context.encoding), placeholder=name.text
    )


def rename(context: Context, params: types.RenameParams) -> types.WorkspaceEdit | None:
    found = _name(context, params.text_document.uri, params.position)
    if found is None:
        return None
    name, state = found
    programs = context.engine.programs_of_world(state.path)
    # A landmark file open in the editor is renamed in its unsaved text, and the edit carries
    # that text's version, so a client whose text moved on since refuses it.
    landmarks = state.landmark_file
    open_file = context.editor_text(landmarks) if landmarks is not None else None
    landmark_text = open_file[0] if open_file else None
    result = rename_landmark(state, programs, name.text, params.new_name, landmark_text)
    if result.refused is not None:
        raise JsonRpcException(f"cannot rename `{name.text}`: {result.refused}", REQUEST_FAILED)
    texts = context.texts()
    by_file: dict[Path, list[types.TextEdit]] = {}
    for edit in result.edits:
        if open_file is not None and edit.path == landmarks:
            source: SourceFile | None = SourceFile(str(edit.path), open_file[0])
        else:
            source = texts(str(edit.path))
        if source is None:
            continue
        by_file.setdefault(edit.path, []).append(
            types.TextEdit(span_range(source, edit.span, context.encoding), edit.text)
        )
    changes: list[types.TextDocumentEdit] = []
    for path, edits in sorted(by_file.items()):
        document = context.engine.document(path)
        version = document.version if document else None
        if open_file is not None and path == landmarks:
            version = open_file[1]
        changes.append(
            types.TextDocumentEdit(
                text_document=types.OptionalVersionedTextDocumentIdentifier(
                    uri=context.uri(path), version=version
                ),
                edits=list(edits),
            )
        )
    return types.WorkspaceEdit(document_changes=list(changes))
