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
from ruamel.yaml.error import YAMLError
from ruamel.yaml.tokens import CommentToken

from navlang.diagnostics import DiagnosticError, error, suggestion_help
from navlang.names import normal_name
from navlang.source import Span
from navlang.world.files import read_text
from navlang.world.settings import WorldConfig
from navlang.world.yaml_bounds import bounded_yaml, yaml_problem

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
    return load_world(config), read_text(path)


def _yaml() -> YAML:
    yaml = bounded_yaml()
    yaml.width = 4096
    return yaml


def _node(value: Value | CommentedSeq) -> object:
    if isinstance(value, CommentedSeq):  # already styled (`set_seen_from`)
        return value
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
    yaml, data = _load(text, display)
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
    # The indentation of the file's entries, taken before the new one is added.
    indent = _indent(table)
    spelled = _spelled(table, name)
    if spelled in table:
        name = spelled
        existing = table[name]
        if not replace:
            raise _taken(table, text, display, name, "pass `--replace` to replace it")
        if isinstance(existing, CommentedMap):
            _update(existing, entry)
        else:
            table[name] = _fresh(entry, table)
    else:
        table[name] = _fresh(entry, table)
    return prefix + _dump(yaml, data, indent)


def _update(existing: CommentedMap, entry: Mapping[str, Value | CommentedSeq]) -> None:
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


def _load(text: str, display: str) -> tuple[YAML, object]:
    yaml = _yaml()
    try:
        return yaml, yaml.load(text)
    except YAMLError as exc:
        found = yaml_problem(exc, text)
        raise _cannot(
            display,
            text,
            f"the landmark file is not valid YAML: {found.problem}",
            found.line + 1 if found.line is not None else None,
        ) from None


def _spelled(table: CommentedMap, name: str) -> str:
    """The entry's key as the file spells it: names are equal after NFC (`navlang.names`)."""
    exact = next((str(k) for k in table if str(k) == name), None)
    return exact or next((str(k) for k in table if normal_name(str(k)) == normal_name(name)), name)


def _taken(table: CommentedMap, text: str, display: str, name: str, help: str) -> DiagnosticError:
    line = int(table.lc.key(name)[0]) + 1
    return DiagnosticError(
        [
            error(
                "E613",
                f"landmark `{name}` already exists",
                _line_span(display, text, line),
                "defined here",
                help=help,
            )
        ]
    )


def _dump(yaml: YAML, data: object, indent: int) -> str:
    yaml.indent(mapping=indent, sequence=indent + 2, offset=indent)
    out = io.StringIO()
    yaml.dump(data, out)
    return out.getvalue()


def rename_landmark(text: str, display: str, old: str, new: str) -> str:
    """The landmark file text with entry `old` renamed `new` where it stands (its keys and the
    comments around it kept). E615 when `old` is not there, E613 when `new` already is."""
    yaml, data, table = _table(text, display)
    old = _require(table, display, old)
    taken = _spelled(table, new)
    if taken in table:
        raise _taken(table, text, display, taken, "pick another name, or delete that one first")
    position = list(table).index(old)
    # ruamel keeps the comments on a key's line in the table's slot for that key.
    comments = table.ca.items.pop(old, None)
    entry = table.pop(old)
    table.insert(position, new, entry)
    if comments is not None:
        table.ca.items[new] = comments
    return _dump(yaml, data, _indent(table))


def remove_landmark(text: str, display: str, name: str) -> str:
    """The landmark file text without entry `name` (the comments of other entries kept); its
    thumbnail file stays. E615 when `name` is not there."""
    yaml, data, table = _table(text, display)
    table.pop(_require(table, display, name))
    return _dump(yaml, data, _indent(table))


def _table(text: str, display: str) -> tuple[YAML, CommentedMap, CommentedMap]:
    yaml, data = _load(text, display)
    table = data.get("landmarks") if isinstance(data, CommentedMap) else None
    if not isinstance(data, CommentedMap) or not isinstance(table, CommentedMap):
        raise _cannot(display, text, "the landmark file must map `landmarks:` to entries", 1)
    return yaml, data, table


def _require(table: CommentedMap, display: str, name: str) -> str:
    """The key of entry `name`; E615 when there is none."""
    spelled = _spelled(table, name)
    if spelled not in table:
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
    return spelled


def _indent(table: CommentedMap) -> int:
    return max(1, int(table.lc.key(next(iter(table)))[1])) if len(table) else 2


def set_seen_from(text: str, display: str, found: Mapping[str, list[dict[str, Value]]]) -> str:
    """The landmark file text with the `seen_from` list of each entry in `found` replaced
    (a block list, one sighting per line as a flow mapping); everything else kept. E615 when
    a name is not there."""
    yaml, data, table = _table(text, display)
    for name, sightings in found.items():
        entry = table[_require(table, display, name)]
        if not isinstance(entry, CommentedMap):
            raise _cannot(display, text, f"landmark `{name}` is not a mapping of keys", 1)
        items = CommentedSeq()
        for sighting in sightings:
            item = CommentedMap((k, _node(v)) for k, v in sighting.items())
            item.fa.set_flow_style()
            items.append(item)
        if not items:
            items.fa.set_flow_style()  # `seen_from: []`: searched, seen nowhere else
        _update(entry, {"seen_from": items})
    return _dump(yaml, data, _indent(table))
