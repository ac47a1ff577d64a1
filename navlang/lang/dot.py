"""The motion-command graph as Graphviz DOT text (`navlang graph --format dot`).

Written by hand: networkx can only write DOT through pydot or pygraphviz, which navlang does
not depend on, and the text is a few lines.
"""

from __future__ import annotations

from navlang.lang.motion import Edge, Kind, MotionGraph

_SHAPES = {Kind.LOOP: "diamond", Kind.AVOID_BEGIN: "house", Kind.AVOID_END: "invhouse"}


def to_dot(graph: MotionGraph) -> str:
    lines = [
        f"digraph {_quote(graph.program)} {{",
        '  node [shape=box, fontname="Helvetica"];',
        '  edge [fontname="Helvetica"];',
    ]
    for node in graph.nodes:
        where = f"{node.span.line}:{node.span.column}"
        attrs = [f'label="{_escape(node.text)}\\n{where}"']
        if node.kind in _SHAPES:
            attrs.append(f"shape={_SHAPES[node.kind]}")
        if node.id == graph.entry:
            attrs.append("penwidth=2")
        lines.append(f"  n{node.id} [{', '.join(attrs)}];")
    for edge in graph.edges:
        label = _edge_label(edge)
        shown = f" [label={_quote(label)}]" if label else ""
        lines.append(f"  n{edge.source} -> n{edge.target}{shown};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _edge_label(edge: Edge) -> str:
    parts = []
    if edge.condition is not None:
        c = edge.condition
        parts.append(f"visits(n{c.node}) {c.op.value} {c.value}")
    if edge.resets:
        parts.append("reset " + ", ".join(f"n{r}" for r in edge.resets))
    return "; ".join(parts)


def _escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def _quote(text: str) -> str:
    return f'"{_escape(text)}"'
