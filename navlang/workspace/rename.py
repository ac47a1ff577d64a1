"""Renaming a landmark across a world: every use in every program of the world and its key in
the landmark file, as text edits (the face applies them, so comments and layout stay as they
are). Refused, with the reason, when the new name is taken or cannot be a name."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

from navlang.diagnostics import DiagnosticError
from navlang.lang.ast import quote
from navlang.names import normal_name
from navlang.source import SourceFile, Span
from navlang.workspace.lookup import occurrences
from navlang.workspace.worlds import WorldState

# A key YAML reads as itself without quotes; anything else is written double-quoted.
_PLAIN_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*")


@dataclass(frozen=True)
class TextEdit:
    """Replace `span` of the file `path` with `text`."""

    path: Path
    span: Span
    text: str


@dataclass(frozen=True)
class Rename:
    """The edits, or (with no edits) why the rename is refused."""

    edits: tuple[TextEdit, ...] = ()
    refused: str | None = None


def rename_landmark(
    state: WorldState,
    programs: list[tuple[Path, str]],
    old: str,
    new: str,
    landmark_text: str | None = None,
) -> Rename:
    """Rename landmark `old` to `new` in `programs` (path, text) and the landmark file, whose
    text is `landmark_text` when an editor has it open (its unsaved changes count), else the
    file on disk."""
    table = state.table
    landmarks = state.landmark_file
    if table is None or landmarks is None:
        return Rename(refused="the world's landmark file cannot be read; fix it first")
    spans = table.spans
    if landmark_text is not None:
        from navlang.world.landmarks import parse_landmark_file

        try:
            spans = parse_landmark_file(landmarks, table.file, landmark_text).spans
        except DiagnosticError:
            return Rename(
                refused=f"`{table.file}` has unsaved changes that are not a valid landmark "
                "file; fix or save them first"
            )
    if normal_name(old) not in spans:
        return Rename(refused=f"`{old}` is not a landmark of this world")
    if not new.strip() or any(c in new for c in '"\r\n') or any(ord(c) < 32 for c in new):
        return Rename(refused=f"`{new}` cannot be a landmark name (empty, a quote or a line break)")
    if normal_name(new) == normal_name(old):
        return Rename()
    if normal_name(new) in spans:
        return Rename(refused=f"a landmark `{new}` already exists in `{table.file}`")
    try:
        text = landmarks.read_text(encoding="utf-8") if landmark_text is None else landmark_text
    except (OSError, UnicodeDecodeError) as exc:
        return Rename(refused=f"cannot read `{table.file}`: {exc}")
    key = _key_span(SourceFile(str(landmarks), text), spans[normal_name(old)])
    edits = [TextEdit(o.path, o.span, quote(new)) for o in occurrences(programs, old)]
    edits.append(TextEdit(landmarks, key, new if _PLAIN_KEY.fullmatch(new) else json.dumps(new)))
    return Rename(tuple(edits))


def _key_span(source: SourceFile, name: Span) -> Span:
    """The whole key as written at `name`'s start: the quoted scalar with its quotes, or the
    plain key up to its `:`."""
    line = source.line_text(name.line)
    start = name.column - 1
    opener = line[start : start + 1]
    if opener in ('"', "'"):
        end = start + 1
        while end < len(line):
            if line[end] == "\\" and opener == '"':
                end += 2
                continue
            if line[end] == opener:
                if opener == "'" and line[end + 1 : end + 2] == "'":
                    end += 2
                    continue
                break
            end += 1
        stop = min(end + 1, len(line))
    else:
        colon = line.find(":", start)
        stop = len(line[:colon].rstrip()) if colon != -1 else len(line)
    offset = source.line_starts[name.line - 1]
    return source.span(offset + start, offset + stop)
