"""The landmark file: a top-level `landmarks:` mapping from name to entry.

Read with ruamel.yaml's round-trip loader so tools can edit the file in place with its comments
and key order, and so every key has a line. Duplicate keys are found on the composed node tree
first, where both occurrences are still visible. No numpy here: `navlang check` reads this.
Validation against the pose graph and the rig happens in `navlang.world.load`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.error import YAMLError
from ruamel.yaml.nodes import MappingNode, Node, SequenceNode

from navlang.diagnostics import DiagnosticError, Label, Sink, error, suggestion_help
from navlang.names import normal_name
from navlang.source import SourceFile, Span
from navlang.textlimits import quoted
from navlang.world.files import display_name, read_text
from navlang.world.seen_from import SeenFrom, bad_item, check_seen_from
from navlang.world.yaml_bounds import YamlProblem, bounded_yaml, yaml_problem

ENTRY_KEYS = ("keyframe", "node", "label", "camera", "bbox", "thumbnail", "seen_from")
TOP_KEYS = ("landmarks",)


@dataclass(frozen=True)
class LandmarkEntry:
    """One entry as written, types checked. `span` is the name's key as written (a quoted key
    with its quotes); `fields` the span of each key's value, so later checks can point at the
    offending value."""

    name: str
    span: Span
    keyframe: int | None = None
    node: int | None = None
    label: str | None = None
    camera: int | None = None
    bbox: tuple[float, float, float, float] | None = None
    thumbnail: str | None = None
    seen_from: tuple[SeenFrom, ...] = ()
    fields: dict[str, Span] = field(default_factory=dict)

    @property
    def line(self) -> int:
        return self.span.line

    def where(self, key: str) -> Span:
        return self.fields.get(key, self.span)


@dataclass(frozen=True)
class LandmarkFile:
    """`entries` and `spans` are in file order, keyed by the names' normal form
    (`navlang.names.normal_name`; each entry's `name` is spelled as in the file); `document` is
    the ruamel round-trip data for in-place edits (None for an empty file)."""

    path: Path
    display: str
    entries: dict[str, LandmarkEntry]
    spans: dict[str, Span]
    document: Any = None

    @property
    def names(self) -> list[str]:
        return list(self.entries)


def round_trip_yaml() -> YAML:
    """The YAML reader/writer for landmark files: round trip, quotes kept as written."""
    return bounded_yaml()


def read_landmark_file(path: Path) -> LandmarkFile:
    """Parse and type-check the landmark file. Raises `DiagnosticError` with every problem."""
    display = display_name(path)
    return parse_landmark_file(path, display, read_text(path, display))


def parse_landmark_file(path: Path, display: str, text: str) -> LandmarkFile:
    """`read_landmark_file` for text already read (`display` names the file in diagnostics)."""
    source = SourceFile(display, text)
    yaml = round_trip_yaml()
    try:
        tree = yaml.compose(source.text)
        sink = Sink()
        if tree is not None:
            _duplicates(tree, source, (), sink)
        sink.raise_if_errors()
        # built from the same node tree: one parse, and the round-trip data of `yaml.load`
        document = yaml.constructor.construct_document(tree) if tree is not None else None
    except YAMLError as exc:
        raise DiagnosticError([_yaml_error(source, yaml_problem(exc, source.text))]) from None
    entries = _Reader(source, _keys(tree)).read(document)
    return LandmarkFile(
        path=path,
        display=display,
        entries=entries,
        spans={name: entry.span for name, entry in entries.items()},
        document=document,
    )


def _yaml_error(source: SourceFile, found: YamlProblem) -> Any:
    message = f"landmark file is not valid YAML: {found.problem}"
    if found.line is None:
        return error("E330", message, file=source.name)
    return error("E330", message, _mark_span(source, found.line, found.column, 1))


def _mark_span(source: SourceFile, line0: int, column0: int, length: int) -> Span:
    line0 = min(line0, source.line_count - 1)
    text = source.line_text(line0 + 1)
    start = source.line_starts[line0] + min(column0, len(text))
    return source.span(start, start + max(1, min(length, len(text) - column0)))


def _written(source: SourceFile, node: Node) -> Span:
    """The node as written: a quoted key with its quotes, an escape such as `\\u00e9` as all
    its characters."""

    def offset(mark: Any) -> int:
        line0 = min(mark.line, source.line_count - 1)
        return source.line_starts[line0] + min(mark.column, len(source.line_text(line0 + 1)))

    start = offset(node.start_mark)
    return source.span(start, max(offset(node.end_mark), start + 1))


def _keys(tree: Node | None) -> dict[tuple[int, int], tuple[Node, Node]]:
    """Every mapping key's node and its value's by the key's 0-based (line, column), the place
    the round-trip data's `lc.key` gives, which knows only where a key starts."""
    found: dict[tuple[int, int], tuple[Node, Node]] = {}
    todo = [tree] if tree is not None else []
    seen: set[int] = set()
    while todo:
        node = todo.pop()
        if id(node) in seen:
            continue  # an alias: walked where its anchor is
        seen.add(id(node))
        if isinstance(node, MappingNode):
            for key, value in node.value:
                found[(key.start_mark.line, key.start_mark.column)] = (key, value)
                todo += [key, value]
        elif isinstance(node, SequenceNode):
            todo += node.value
    return found


def _key_text(node: Node) -> str:
    return str(node.value) if not isinstance(node, MappingNode | SequenceNode) else "?"


def _duplicates(
    node: Node,
    source: SourceFile,
    path: tuple[str, ...],
    sink: Sink,
    visited: set[int] | None = None,
) -> None:
    visited = set() if visited is None else visited
    if id(node) in visited:
        return  # an alias: its keys were checked where its anchor is
    visited.add(id(node))
    if isinstance(node, SequenceNode):
        for item in node.value:
            _duplicates(item, source, path, sink, visited)
        return
    if not isinstance(node, MappingNode):
        return
    first: dict[str, Node] = {}
    names = path == ("landmarks",)
    for key, value in node.value:
        name = _key_text(key)
        here = _written(source, key)
        # Landmark names are equal when their normal forms are (`cafe\u0301` is `café`).
        seen = normal_name(name) if names else name
        if seen in first:
            before = first[seen]
            earlier = _key_text(before)
            there = _written(source, before)
            notes = []
            if names and earlier != name:
                notes.append(
                    "the two spellings differ only in how their accents are encoded (one "
                    "character or a letter and a combining mark); names are compared after "
                    "Unicode NFC normalisation"
                )
            if names:
                message = f"landmark `{name}` is defined twice"
            elif path:
                message = f"key `{name}` appears twice in `{'.'.join(path)}`"
            else:
                message = f"key `{name}` appears twice"
            sink.add(
                error(
                    "E331",
                    message,
                    here,
                    "defined again here",
                    secondary=[Label(there, f"first defined here, on line {there.line}")],
                    notes=notes,
                    help="rename or remove one of them",
                )
            )
        else:
            first[seen] = key
        _duplicates(value, source, (*path, name), sink, visited)


class _Reader:
    def __init__(self, source: SourceFile, keys: dict[tuple[int, int], tuple[Node, Node]]) -> None:
        self.source = source
        self.keys = keys
        self.sink = Sink()

    def _key_span(self, mapping: Any, key: Any) -> Span:
        return _written(self.source, self.keys[mapping.lc.key(key)][0])

    def _value_span(self, mapping: Any, key: Any) -> Span:
        """The value as written when it stands on one line (inside a flow mapping, the rest of
        the line holds the entry's other keys); else the rest of its first line."""
        pair = self.keys.get(mapping.lc.key(key))
        if pair is not None and pair[1].start_mark.line == pair[1].end_mark.line:
            return _written(self.source, pair[1])
        return self._rest_of_line(*mapping.lc.value(key))

    def _item_span(self, items: Any, index: int | None) -> Span | None:
        """The text of one item of a list on its line (a flow mapping), when known."""
        where = getattr(items, "lc", None)
        if index is None or where is None:
            return None
        return self._rest_of_line(*where.item(index))

    def _rest_of_line(self, line0: int, col0: int) -> Span:
        """From a 0-based position to its line's end, without a trailing comment."""
        text = self.source.line_text(line0 + 1)[col0:]
        cut = text.find(" #")
        value = (text[:cut] if cut >= 0 else text).rstrip()
        return _mark_span(self.source, line0, col0, len(value))

    def _whole(self) -> Span:
        return Span.whole_line(self.source.name, 1, len(self.source.line_text(1)))

    def read(self, document: Any) -> dict[str, LandmarkEntry]:
        if document is None:
            self.sink.add(
                error(
                    "E332",
                    "landmark file is empty",
                    file=self.source.name,
                    help="start it with `landmarks:` followed by one entry per landmark",
                )
            )
            self.sink.raise_if_errors()
        if not isinstance(document, dict):
            self.sink.add(
                error(
                    "E332",
                    "landmark file must be a mapping with a `landmarks:` key",
                    self._whole(),
                    f"found {_kind(document)}",
                )
            )
            self.sink.raise_if_errors()
        for key in document:
            if key not in TOP_KEYS:
                self.sink.add(
                    error(
                        "E333",
                        f"unknown top-level key `{key}` in the landmark file",
                        self._key_span(document, key),
                        "not a key navlang knows",
                        help=suggestion_help(str(key), TOP_KEYS),
                    )
                )
        entries: dict[str, LandmarkEntry] = {}
        if "landmarks" not in document:
            self.sink.add(
                error(
                    "E332",
                    "landmark file has no `landmarks:` mapping",
                    self._whole(),
                    help="put the entries under a top-level `landmarks:` key",
                )
            )
        else:
            table = document["landmarks"]
            if table is None:
                table = {}
            if not isinstance(table, dict):
                self.sink.add(
                    error(
                        "E332",
                        "`landmarks` must map names to entries",
                        self._value_span(document, "landmarks"),
                        f"found {_kind(table)}",
                    )
                )
            else:
                for name in table:
                    entry = self._entry(table, name)
                    if entry is not None:
                        entries[normal_name(entry.name)] = entry
        self.sink.raise_if_errors()
        return entries

    def _entry(self, table: Any, name: Any) -> LandmarkEntry | None:
        span = self._key_span(table, name)
        if not isinstance(name, str) or not name.strip():
            self.sink.add(
                error(
                    "E332",
                    f"landmark name `{name}` must be text",
                    span,
                    f"found {_kind(name)}",
                    help=f'quote it: `"{name}":`',
                )
            )
            return None
        body = table[name]
        if not isinstance(body, dict):
            self.sink.add(
                error(
                    "E332",
                    f"landmark `{name}` must be a mapping of keys such as `keyframe`",
                    self._value_span(table, name) if body is not None else span,
                    f"found {_kind(body)}",
                )
            )
            return None
        values: dict[str, Any] = {}
        fields: dict[str, Span] = {}
        for key in body:
            if key not in ENTRY_KEYS:
                self.sink.add(
                    error(
                        "E333",
                        f"unknown key `{key}` in landmark `{name}`",
                        self._key_span(body, key),
                        "not a landmark key",
                        help=suggestion_help(str(key), ENTRY_KEYS),
                    )
                )
                continue
            where = self._value_span(body, key)
            problem, value = _CHECKS[key](body[key])
            if problem:
                label = f"found {_kind(body[key])}"
                item = (
                    self._item_span(body[key], bad_item(body[key])) if key == "seen_from" else None
                )
                if item is not None:
                    where, label = item, "this sighting"
                self.sink.add(
                    error("E332", f"`{key}` of landmark `{name}` {problem}", where, label)
                )
                continue
            values[key] = value
            fields[key] = where
        if "keyframe" not in body and "node" not in body:
            self.sink.add(
                error(
                    "E334",
                    f"landmark `{name}` has neither `keyframe` nor `node`",
                    span,
                    "needs a keyframe or a node",
                    help="add `keyframe: ID` (a pose-graph vertex id) or `node: ID`",
                )
            )
        return LandmarkEntry(name=name, span=span, fields=fields, **values)


def _kind(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int):
        return f"`{quoted(value)}`"
    if isinstance(value, float):
        return f"`{value:g}`"
    if isinstance(value, str):
        return "text"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    return f"a {type(value).__name__}"


def _integer(minimum: int | None) -> Any:
    def check(value: Any) -> tuple[str | None, Any]:
        if not isinstance(value, int) or isinstance(value, bool):
            return "must be a whole number", None
        if abs(value) >= 2**63:
            return "is too large for an id", None
        if minimum is not None and value < minimum:
            return f"must be at least {minimum}", None
        return None, int(value)

    return check


def _string(value: Any) -> tuple[str | None, Any]:
    if not isinstance(value, str):
        return "must be text", None
    return None, str(value)


def _bbox(value: Any) -> tuple[str | None, Any]:
    numbers = (
        isinstance(value, list)
        and len(value) == 4
        and all(isinstance(x, int | float) and not isinstance(x, bool) for x in value)
    )
    if not numbers:
        return "must be `[x, y, w, h]` (4 numbers)", None
    box = tuple(float(x) for x in value)
    if not all(math.isfinite(x) for x in box):
        return "must hold finite numbers", None
    if box[2] <= 0 or box[3] <= 0:
        return "must have positive width and height", None
    return None, box


_CHECKS = {
    "keyframe": _integer(None),
    "node": _integer(None),
    "label": _string,
    "camera": _integer(0),
    "bbox": _bbox,
    "thumbnail": _string,
    "seen_from": check_seen_from,
}
