"""The program a graph JSON was made from, for diagnostic snippets of `compile --graph`.

A graph file names its program, but the file is someone else's input: that name may point at
`/etc/passwd`, a FIFO, a device or a key file, and the graph's author writes the nodes' spans
and texts too. The program is read only when it is a regular file under the program size
limit, and used only when it is the program the graph was made from: compiling its text again
must give exactly the graph's nodes and edges, spans included. A file that is no program never
does, so its lines are never shown; anything else shows no snippet either (the diagnostics
keep their positions).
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
    from navlang.lang.pipeline import front_end

    again = front_end(source).graph
    return again is not None and (again.entry, again.nodes, again.edges) == (
        graph.entry,
        graph.nodes,
        graph.edges,
    )
