"""Editing the landmark file in place: add or replace one entry, keeping comments, key order,
quoting and indentation of everything else (ruamel.yaml round trip). Returns the new text;
the command line writes it atomically."""

from __future__ import annotations

import io
from collections.abc import Mapping
from dataclasses import replace
from typing import TYPE_CHECKING

from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError
from ruamel.yaml.tokens import CommentToken

from navlang.diagnostics import DiagnosticError, error, suggestion_help
from navlang.names import normal_name
from navlang.source import Span
from navlang.world.settings import WorldConfig
from navlang.world.yaml_bounds import bounded_yaml

if TYPE_CHECKING:
    from navlang.world.model import World

Value = int | float | str | list[int] | list[float] | None


def world_for_edit(config: WorldConfig) -> tuple[World, str]:
    """The world checked as `navlang check` would (an edit never builds on a broken file) and
    the landmark file's text; a landmark file that does not exist yet is empty text."""
    from navlang.world.load import load_world

    path = config.landmarks
    if path is None or not path.exists():
        return load_world(replace(config, landmarks=None)), ""
    return load_world(config), path.read_text(encoding="utf-8").removeprefix("\ufeff")


def _yaml() -> YAML:
    yaml = bounded_yaml()
    yaml.width = 4096
    return yaml


def _node(value: Value) -> object:
    if isinstance(value, list):
        seq = CommentedSeq(value)
        seq.fa.set_flow_style()
        return seq
    return value


def _line_span(display: str, text: str, line: int) -> Span:
    lines = text.splitlines()
    length = len(lines[line - 1]) if 0 < line <= len(lines) else 0
    return Span.whole_line(display, line, length)


def _cannot(display: str, text: str, message: str, line: int | None) -> DiagnosticError:
    span = _line_span(display, text, line) if line else None
    return DiagnosticError([error("E614", message, span, file=None if span else display)])


def set_landmark(
    text: str, display: str, name: str, entry: Mapping[str, Value], *, replace: bool
) -> str:
    """The landmark file text with entry `name` added at the end, or (with `replace`) updated
    where it stands. Keys of `entry` whose value is None are removed; keys the entry already
    has and `entry` does not mention are kept, except `node` when the keyframe changes (it
    would point at the old keyframe's node). Raises DiagnosticError: E613 when the name
    exists and `replace` is false, E614 when the file is not an editable landmark file."""
    yaml = _yaml()
    try:
        data = yaml.load(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        reason = exc.problem or exc.context or "invalid YAML"
        raise _cannot(
            display,
            text,
            f"the landmark file is not valid YAML: {reason}",
            mark.line + 1 if mark else None,
        ) from None
    prefix = ""
    if data is None:
        # Empty or only comments: ruamel would drop those comments, so keep the text as is.
        prefix = text if not text or text.endswith("\n") else text + "\n"
        data = CommentedMap()
    if not isinstance(data, CommentedMap):
        raise _cannot(display, text, "the landmark file must be a mapping with `landmarks:`", 1)
    table = data.get("landmarks")
    if table is None:
        table = CommentedMap()
        data["landmarks"] = table
    if not isinstance(table, CommentedMap):
        raise _cannot(
            display,
            text,
            "`landmarks` must map names to entries",
            int(data.lc.key("landmarks")[0]) + 1,
        )
    indent = 2
    if len(table):
        indent = max(1, int(table.lc.key(next(iter(table)))[1]))
    # The entry as the file spells it: names are equal after NFC (`navlang.names`).
    spelled = next((k for k in table if str(k) == name), None) or next(
        (k for k in table if normal_name(str(k)) == normal_name(name)), name
    )
    if spelled in table:
        name = spelled
        existing = table[name]
        if not replace:
            line = int(table.lc.key(name)[0]) + 1
            raise DiagnosticError(
                [
                    error(
                        "E613",
                        f"landmark `{name}` already exists",
                        _line_span(display, text, line),
                        "defined here",
                        help="pass `--replace` to replace it",
                    )
                ]
            )
        if isinstance(existing, CommentedMap):
            _update(existing, entry)
        else:
            table[name] = _fresh(entry, table)
    else:
        table[name] = _fresh(entry, table)
    yaml.indent(mapping=indent, sequence=indent + 2, offset=indent)
    out = io.StringIO()
    yaml.dump(data, out)
    return prefix + out.getvalue()


def _update(existing: CommentedMap, entry: Mapping[str, Value]) -> None:
    """Edit an entry where it stands. ruamel keeps the comment lines that follow an entry
    (e.g. the one above the next landmark) on its last key; they move to the new last key so
    they stay after the entry instead of vanishing with a removed key or landing mid-entry."""
    last = next(reversed(existing)) if len(existing) else None
    slot = existing.ca.items.get(last) if last is not None else None
    token = slot[2] if slot and len(slot) > 2 else None
    following = ""
    if token is not None:
        own, _, following = token.value.partition("\n")
        token.value = own + "\n"
    if "keyframe" in entry and existing.get("keyframe") != entry["keyframe"]:
        existing.pop("node", None)
    for key, value in entry.items():
        if value is None:
            existing.pop(key, None)
        else:
            existing[key] = _node(value)
    if not following or not len(existing):
        return
    new_last = next(reversed(existing))
    slot = existing.ca.items.setdefault(new_last, [None, None, None, None])
    if slot[2] is None:
        slot[2] = CommentToken("\n" + following, token.start_mark if token else None)
    else:
        slot[2].value = slot[2].value.rstrip("\n") + "\n" + following


def _fresh(entry: Mapping[str, Value], table: CommentedMap) -> CommentedMap:
    node = CommentedMap((k, _node(v)) for k, v in entry.items() if v is not None)
    # Follow the file's style: when its last entry is written on one line, so is this one.
    last = table[next(reversed(table))] if len(table) else None
    if isinstance(last, CommentedMap) and last.fa.flow_style():
        node.fa.set_flow_style()
    return node


def rename_landmark(text: str, display: str, old: str, new: str) -> str:
    """The landmark file text with entry `old` renamed `new` where it stands (its keys and the
    comments around it kept). E615 when `old` is not there, E613 when `new` already is."""
    yaml, data, table = _table(text, display)
    _require(table, text, display, old)
    if new in table:
        line = int(table.lc.key(new)[0]) + 1
        raise DiagnosticError(
            [
                error(
                    "E613",
                    f"landmark `{new}` already exists",
                    _line_span(display, text, line),
                    "defined here",
                    help="pick another name, or delete that landmark first",
                )
            ]
        )
    position = list(table).index(old)
    entry = table.pop(old)
    table.insert(position, new, entry)
    return _dump(yaml, data, table)


def remove_landmark(text: str, display: str, name: str) -> str:
    """The landmark file text without entry `name` (the comments of other entries kept); its
    thumbnail file stays. E615 when `name` is not there."""
    yaml, data, table = _table(text, display)
    _require(table, text, display, name)
    table.pop(name)
    return _dump(yaml, data, table)


def _table(text: str, display: str) -> tuple[YAML, CommentedMap, CommentedMap]:
    yaml = _yaml()
    try:
        data = yaml.load(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        raise _cannot(
            display,
            text,
            f"the landmark file is not valid YAML: {exc.problem or exc.context or 'invalid'}",
            mark.line + 1 if mark else None,
        ) from None
    table = data.get("landmarks") if isinstance(data, CommentedMap) else None
    if not isinstance(table, CommentedMap):
        raise _cannot(display, text, "the landmark file must map `landmarks:` to entries", 1)
    return yaml, data, table


def _require(table: CommentedMap, text: str, display: str, name: str) -> None:
    if name not in table:
        raise DiagnosticError(
            [
                error(
                    "E615",
                    f"no landmark `{name}` in the landmark file",
                    file=display,
                    help=suggestion_help(name, [str(k) for k in table]),
                )
            ]
        )


def _dump(yaml: YAML, data: CommentedMap, table: CommentedMap) -> str:
    indent = max(1, int(table.lc.key(next(iter(table)))[1])) if len(table) else 2
    yaml.indent(mapping=indent, sequence=indent + 2, offset=indent)
    out = io.StringIO()
    yaml.dump(data, out)
    return out.getvalue()
