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
from navlang.source import Span
from navlang.workspace.lookup import occurrences
from navlang.workspace.worlds import WorldState

# Characters a key may have unquoted (no YAML syntax such as `:`, `#` or a leading `-`).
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
    file on disk as it is now."""
    from navlang.world.landmarks import parse_landmark_file

    table = state.table
    landmarks = state.landmark_file
    if table is None or landmarks is None:
        return Rename(refused="the world's landmark file cannot be read; fix it first")
    try:
        text = landmarks.read_text(encoding="utf-8") if landmark_text is None else landmark_text
    except (OSError, UnicodeDecodeError) as exc:
        return Rename(refused=f"cannot read `{table.file}`: {exc}")
    try:
        spans = parse_landmark_file(landmarks, table.file, text).spans
    except DiagnosticError:
        if landmark_text is not None:
            return Rename(
                refused=f"`{table.file}` has unsaved changes that are not a valid landmark "
                "file; fix or save them first"
            )
        return Rename(refused=f"`{table.file}` is not a valid landmark file; fix it first")
    if normal_name(old) not in spans:
        return Rename(refused=f"`{old}` is not a landmark of this world")
    if not new.strip() or any(c in new for c in '"\r\n') or any(ord(c) < 32 for c in new):
        return Rename(refused=f"`{new}` cannot be a landmark name (empty, a quote or a line break)")
    if normal_name(new) == normal_name(old):
        return Rename()
    if normal_name(new) in spans:
        return Rename(refused=f"a landmark `{new}` already exists in `{table.file}`")
    edits = [TextEdit(o.path, o.span, quote(new)) for o in occurrences(programs, old)]
    # The key's span covers it as written, quotes included.
    edits.append(TextEdit(landmarks, spans[normal_name(old)], _yaml_key(new)))
    return Rename(tuple(edits))


def _yaml_key(name: str) -> str:
    """`name` as a key YAML reads back as that text: plain when it may be, else double-quoted.
    `true`, `~`, `12` or `2024-01-01` unquoted would be a boolean, null, number or date; `yes`
    and `on` are booleans to YAML 1.1 readers (PyYAML, a file that says `%YAML 1.1`)."""
    from ruamel.yaml.nodes import ScalarNode
    from ruamel.yaml.resolver import VersionedResolver

    string = "tag:yaml.org,2002:str"
    if _PLAIN_KEY.fullmatch(name) and all(
        str(VersionedResolver(version).resolve(ScalarNode, name, (True, False))) == string
        for version in ((1, 1), (1, 2))
    ):
        return name
    return json.dumps(name)
