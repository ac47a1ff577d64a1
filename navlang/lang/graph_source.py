"""The program a graph JSON was made from, for diagnostic snippets of `compile --graph`.

A graph file names its program, but the file is someone else's input: that name may point at
`/etc/passwd`, a FIFO or a device. The program is read only when it is a regular file under
the program size limit, and used only when it matches the graph: every node's span, given as
offsets and as line/column in the JSON, must land on the same place in the text, on the first
word of the node's command. Anything else shows no snippet (the diagnostics keep their
positions).
"""

from __future__ import annotations

from pathlib import Path

from navlang.files import ReadError, read_regular
from navlang.lang.motion import MotionGraph
from navlang.lang.reader import MAX_BYTES
from navlang.source import SourceFile


def graph_source(graph: MotionGraph) -> SourceFile | None:
    """The program's text as a `SourceFile` named `graph.program`, or None when it cannot be
    read or is not the program the graph was made from."""
    try:
        data = read_regular(Path(graph.program), MAX_BYTES)
        source = SourceFile(graph.program, data.decode("utf-8").removeprefix("\ufeff"))
    except (ReadError, UnicodeDecodeError):
        return None
    return source if matches(graph, source) else None


def matches(graph: MotionGraph, source: SourceFile) -> bool:
    for node in graph.nodes:
        span = node.span
        if not 0 <= span.start <= span.end <= len(source.text):
            return False
        if source.span(span.start, span.end) != span:
            return False
        words = node.text.split()
        if words and not source.text.startswith(words[0], span.start):
            return False
    return True
