"""The motion-command graph as JSON (`navlang.graph/2`): written by `navlang graph`, read back
by the compiler (`navlang compile --graph`). docs/formats.md describes the format. `/1` files
(without `wait`, `do`, `visit` and `budget` and their keys) are still read.

One node or edge per line keeps the files diffable; keys are always present (null when
unset), so the bytes depend on the graph only.
"""

from __future__ import annotations

import json
import math
import os
import posixpath
import re
from typing import Any

from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.lang.motion import MAX_VISIT, Condition, Edge, Kind, MotionGraph, Node, Op
from navlang.source import SourceFile, Span
from navlang.textlimits import limit_error

FORMAT = "navlang.graph/2"
READS = ("navlang.graph/1", FORMAT)
# Keys `/2` added; a `/1` file has none of them.
_NEW_KEYS = ("duration", "action", "targets")


def dump_graph(graph: MotionGraph) -> str:
    """The JSON text; `graph.program` is written as it is (the CLI makes it relative to the
    output file's folder)."""
    program = graph.program.replace(os.sep, "/")
    nodes = ",\n".join(f"    {_compact(_node_json(n))}" for n in graph.nodes)
    edges = ",\n".join(f"    {_compact(_edge_json(e))}" for e in graph.edges)
    return (
        "{\n"
        f'  "format": "{FORMAT}",\n'
        f'  "program": {_compact(program)},\n'
        f'  "entry": {_compact(graph.entry)},\n'
        f'  "nodes": [{chr(10) + nodes + chr(10) + "  " if nodes else ""}],\n'
        f'  "edges": [{chr(10) + edges + chr(10) + "  " if edges else ""}]\n'
        "}\n"
    )


def _compact(value: object) -> str:
    return json.dumps(value, ensure_ascii=False, separators=(", ", ": "))


def _node_json(node: Node) -> dict[str, object]:
    s = node.span
    return {
        "id": node.id,
        "kind": node.kind.value,
        "text": node.text,
        "landmark": node.landmark,
        "radius": node.radius,
        "count": node.count,
        "scope": node.scope,
        "loops": list(node.loops),
        "duration": node.duration,
        "action": node.action,
        "targets": list(node.targets),
        "span": [s.line, s.column, s.end_line, s.end_column, s.start, s.end],
    }


def _edge_json(edge: Edge) -> dict[str, object]:
    condition = edge.condition
    return {
        "source": edge.source,
        "target": edge.target,
        "condition": None
        if condition is None
        else {"node": condition.node, "op": condition.op.value, "value": condition.value},
        "resets": list(edge.resets),
    }


def load_graph(text: str, name: str) -> MotionGraph:
    """Parse and validate a graph file named `name` (its display path). The program path in
    it is taken relative to the file's folder. Raises `DiagnosticError` naming what is wrong."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        span = SourceFile(name, text).span(exc.pos, exc.pos + 1)
        raise DiagnosticError(
            [error("E040", f"graph file is not valid JSON: {exc.msg.lower()}", span, "here")]
        ) from None
    except (RecursionError, ValueError) as exc:
        raise limit_error("E040", "graph file", SourceFile(name, text), exc) from None
    return _Loader(SourceFile(name, text)).graph(data)


class _Loader:
    def __init__(self, source: SourceFile) -> None:
        self.source = source
        self.name = source.name
        self.problems: list[Diagnostic] = []
        self.count = 0  # problems found, also those past the cap
        self.version: object = FORMAT

    def fail(self, path: str, message: str) -> None:
        self.count += 1
        if self.count > _MAX_PROBLEMS:  # locating each one costs a scan of the file
            return
        start, end = _locate(self.source.text, path)
        span = self.source.span(start, end)
        self.problems.append(error("E041", f"`{path}` {message}", span, "here"))

    def field(self, obj: dict[str, Any], key: str, path: str, kinds: tuple[type, ...]) -> Any:
        if key not in obj:
            self.fail(f"{path}.{key}", "is missing")
            return None
        value = obj[key]
        if value is not None and isinstance(value, bool) and bool not in kinds:
            value = _WRONG
        if value is None and type(None) in kinds:
            return None
        if value is _WRONG or not isinstance(value, kinds):
            wanted = " or ".join(_TYPE_NAMES[k] for k in kinds if k is not type(None))
            self.fail(f"{path}.{key}", f"must be {wanted}")
            return None
        return value

    def graph(self, data: Any) -> MotionGraph:
        if not isinstance(data, dict):
            self.fail("$", "must be a JSON object")
            raise DiagnosticError(self.problems)
        fmt = data.get("format")
        self.version = fmt
        if fmt not in READS:
            shown = json.dumps(fmt) if fmt is not None else "missing"
            span = self.source.span(*_locate(self.source.text, "$.format"))
            raise DiagnosticError(
                [
                    error(
                        "E042",
                        f"unsupported graph format {shown}: this navlang reads "
                        + " and ".join(f"`{f}`" for f in READS),
                        span,
                        "unknown format",
                    )
                ]
            )
        program = self.field(data, "program", "$", (str,)) or ""
        folder = posixpath.dirname(self.name.replace(os.sep, "/"))
        if folder and not posixpath.isabs(program):
            program = posixpath.normpath(posixpath.join(folder, program))
        entry = self.field(data, "entry", "$", (int, type(None)))
        raw_nodes = self.field(data, "nodes", "$", (list,)) or []
        raw_edges = self.field(data, "edges", "$", (list,)) or []
        nodes = [
            n for i, r in enumerate(raw_nodes) if (n := self.node(r, f"$.nodes[{i}]", program))
        ]
        ids = {n.id: n for n in nodes}
        if len(ids) != len(nodes):
            self.fail("$.nodes", "has two nodes with the same `id`")
        edges = [e for i, r in enumerate(raw_edges) if (e := self.edge(r, f"$.edges[{i}]"))]
        if not self.count:  # a dropped node would make every reference to it a problem
            self.references(nodes, edges, ids, entry)
        if self.problems:
            raise DiagnosticError(self.problems)
        return MotionGraph(program, entry, tuple(nodes), tuple(edges))

    def node(self, raw: Any, path: str, program: str) -> Node | None:
        if not isinstance(raw, dict):
            self.fail(path, "must be an object")
            return None
        before = self.count
        node_id = self.field(raw, "id", path, (int,))
        kind_text = self.field(raw, "kind", path, (str,))
        text = self.field(raw, "text", path, (str,))
        landmark = self.field(raw, "landmark", path, (str, type(None)))
        radius = self.field(raw, "radius", path, (int, float, type(None)))
        count = self.field(raw, "count", path, (int, type(None)))
        scope = self.field(raw, "scope", path, (int, type(None)))
        loops = self.field(raw, "loops", path, (list,))
        span = self.field(raw, "span", path, (list,))
        duration, action, targets = self.new_fields(raw, path)
        kind = None
        if kind_text is not None:
            try:
                kind = Kind(kind_text)
            except ValueError:
                self.fail(f"{path}.kind", f"is not a command kind: {json.dumps(kind_text)}")
        if loops is not None and not all(_is_int(x) for x in loops):
            self.fail(f"{path}.loops", "must be a list of node ids")
        if span is not None and (len(span) != 6 or not all(_is_int(x) and x >= 0 for x in span)):
            self.fail(f"{path}.span", "must be [line, column, end_line, end_column, start, end]")
        if kind is not None and self.count == before:
            if (kind.is_search or kind.is_edit or kind is Kind.AVOID_BEGIN) and landmark is None:
                self.fail(f"{path}.landmark", f"is required for `{kind.value}`")
            if kind is Kind.LOOP and (count is None or count < 1):
                self.fail(f"{path}.count", "must be a whole number of at least 1 for `loop`")
            if kind is Kind.AVOID_END and scope is None:
                self.fail(f"{path}.scope", "must name the `avoid_begin` node")
            self.check_new(kind, path, duration, action, targets)
        if self.count != before or kind is None:
            return None
        line, column, end_line, end_column, start, end = span
        return Node(
            node_id,
            kind,
            Span(program, line, column, end_line, end_column, start, end),
            text,
            landmark,
            float(radius) if radius is not None else None,
            count,
            scope,
            tuple(loops),
            float(duration) if duration is not None else None,
            action,
            tuple(targets or ()),
        )

    def new_fields(self, raw: dict[str, Any], path: str) -> tuple[Any, Any, Any]:
        """`duration`, `action` and `targets`: required in `/2`, absent in `/1`."""
        if self.version != FORMAT:
            for key in _NEW_KEYS:
                if key in raw:
                    self.fail(f"{path}.{key}", f"is not a key of `{self.version}`")
            return None, None, []
        duration = self.field(raw, "duration", path, (int, float, type(None)))
        action = self.field(raw, "action", path, (str, type(None)))
        targets = self.field(raw, "targets", path, (list,))
        if targets is not None and not all(isinstance(t, str) and t for t in targets):
            self.fail(f"{path}.targets", "must be a list of landmark names")
            targets = None
        return duration, action, targets

    def check_new(
        self, kind: Kind, path: str, duration: Any, action: Any, targets: list[str] | None
    ) -> None:
        if kind in (Kind.WAIT, Kind.BUDGET) and (
            duration is None or not math.isfinite(duration) or duration < 0
        ):
            self.fail(f"{path}.duration", f"must be a number of seconds, at least 0, for `{kind}`")
        if kind is Kind.DO and not action:
            self.fail(f"{path}.action", "is required for `do`")
        if kind is Kind.VISIT and not targets:
            self.fail(f"{path}.targets", "must list at least one landmark for `visit`")
        elif kind is Kind.VISIT and targets and len(targets) > MAX_VISIT:
            self.fail(f"{path}.targets", f"lists more than {MAX_VISIT} landmarks")

    def edge(self, raw: Any, path: str) -> Edge | None:
        if not isinstance(raw, dict):
            self.fail(path, "must be an object")
            return None
        before = self.count
        source = self.field(raw, "source", path, (int,))
        target = self.field(raw, "target", path, (int,))
        resets = self.field(raw, "resets", path, (list,))
        cond = self.field(raw, "condition", path, (dict, type(None)))
        condition = None
        if cond is not None:
            node = self.field(cond, "node", f"{path}.condition", (int,))
            op = self.field(cond, "op", f"{path}.condition", (str,))
            value = self.field(cond, "value", f"{path}.condition", (int,))
            if op is not None and op not in {o.value for o in Op}:
                self.fail(f"{path}.condition.op", f"is not a comparison: {json.dumps(op)}")
            elif self.count == before:
                condition = Condition(node, Op(op), value)
        if resets is not None and not all(_is_int(x) for x in resets):
            self.fail(f"{path}.resets", "must be a list of node ids")
        if self.count != before:
            return None
        return Edge(source, target, condition, tuple(resets))

    def references(
        self, nodes: list[Node], edges: list[Edge], ids: dict[int, Node], entry: int | None
    ) -> None:
        if entry is not None and entry not in ids:
            self.fail("$.entry", f"names no node: {entry}")
        for i, node in enumerate(nodes):
            for head in node.loops:
                if head not in ids or ids[head].kind is not Kind.LOOP:
                    self.fail(f"$.nodes[{i}].loops", f"names no `loop` node: {head}")
            if node.scope is not None and (
                node.scope not in ids or ids[node.scope].kind is not Kind.AVOID_BEGIN
            ):
                self.fail(f"$.nodes[{i}].scope", f"names no `avoid_begin` node: {node.scope}")
        for i, edge in enumerate(edges):
            named = [("source", edge.source), ("target", edge.target)]
            named += [("resets", r) for r in edge.resets]
            if edge.condition is not None:
                named.append(("condition.node", edge.condition.node))
            for key, value in named:
                if value not in ids:
                    self.fail(f"$.edges[{i}].{key}", f"names no node: {value}")


_MAX_PROBLEMS = 100
_WHITESPACE = re.compile(r"[ \t\n\r]*")
_DECODER = json.JSONDecoder()
_STEP = re.compile(r"\.([A-Za-z_]+)|\[(\d+)\]")


def _locate(text: str, path: str) -> tuple[int, int]:
    """Offsets of the JSON value at `path` (`$.nodes[3].kind`) in valid JSON `text`, or of
    its nearest existing parent (a missing key points at the object that lacks it)."""
    start = _skip(text, 0)
    end = _DECODER.raw_decode(text, start)[1]
    for key, index in _STEP.findall(path):
        found = _member(text, start, key) if key else _item(text, start, int(index))
        if found is None:
            break
        start, end = found
    return start, end


def _skip(text: str, pos: int) -> int:
    match = _WHITESPACE.match(text, pos)
    return match.end() if match else pos


def _member(text: str, pos: int, key: str) -> tuple[int, int] | None:
    if text[pos] != "{":
        return None
    pos = _skip(text, pos + 1)
    while text[pos] != "}":
        name, pos = _DECODER.raw_decode(text, pos)
        pos = _skip(text, _skip(text, pos) + 1)  # past the `:`
        end = _DECODER.raw_decode(text, pos)[1]
        if name == key:
            return pos, end
        pos = _skip(text, end)
        if text[pos] == ",":
            pos = _skip(text, pos + 1)
    return None


def _item(text: str, pos: int, index: int) -> tuple[int, int] | None:
    if text[pos] != "[":
        return None
    pos = _skip(text, pos + 1)
    count = 0
    while text[pos] != "]":
        end = _DECODER.raw_decode(text, pos)[1]
        if count == index:
            return pos, end
        count += 1
        pos = _skip(text, end)
        if text[pos] == ",":
            pos = _skip(text, pos + 1)
    return None


_WRONG = object()
_TYPE_NAMES = {
    int: "an integer",
    float: "a number",
    str: "a string",
    list: "a list",
    dict: "an object",
    bool: "true or false",
}


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)
