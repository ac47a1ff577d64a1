"""The whole front end for one program: limits, parse, checks, names, lowering."""

from __future__ import annotations

from dataclasses import dataclass

from navlang.diagnostics import Diagnostic, Sink, warning
from navlang.lang.ast import Program
from navlang.lang.checks import check_structure
from navlang.lang.lower import lower, unused_edits
from navlang.lang.motion import MotionGraph
from navlang.lang.names import ActionTable, LandmarkTable, resolve, resolve_actions
from navlang.lang.parser import parse, without_gc
from navlang.lang.reader import MAX_BYTES, too_large
from navlang.source import SourceFile, Span


@dataclass(frozen=True)
class FrontEnd:
    """`program` is None after syntax errors; `graph` is None after any error.
    `diagnostics` are sorted and deduplicated. `comments` are the parser's (`Parsed.comments`,
    also after syntax errors), None when the text was not parsed (over the size limit)."""

    source: SourceFile
    program: Program | None
    graph: MotionGraph | None
    diagnostics: list[Diagnostic]
    comments: tuple[Span, ...] | None = None


def front_end(
    source: SourceFile,
    *,
    landmarks: LandmarkTable | None = None,
    actions: ActionTable | None = None,
    max_steps: int = 100_000,
    max_depth: int = 200,
    max_bytes: int = MAX_BYTES,
) -> FrontEnd:
    with without_gc():
        return _front_end(source, landmarks, actions, max_steps, max_depth, max_bytes)


def _front_end(
    source: SourceFile,
    landmarks: LandmarkTable | None,
    actions: ActionTable | None,
    max_steps: int,
    max_depth: int,
    max_bytes: int,
) -> FrontEnd:
    sink = Sink(limit=10**9)
    if too_big(source.text, max_bytes):
        sink.add(too_large(source.name, max_bytes))
        return FrontEnd(source, None, None, sink.sorted())
    parsed = parse(source, max_depth=max_depth)
    sink.extend(parsed.diagnostics)
    program = parsed.program
    if program is None:
        return FrontEnd(source, None, None, sink.sorted(), parsed.comments)
    sink.extend(check_structure(program, max_steps=max_steps))
    if landmarks is not None:
        sink.extend(resolve(program, landmarks))
    if actions is not None:
        sink.extend(resolve_actions(program, actions))
    graph = None
    if not sink.has_errors:
        graph = lower(program)
        for node in unused_edits(graph):
            sink.add(
                warning(
                    "W101",
                    f"`{node.text}` has no later move to apply to",
                    node.span,
                    "no `go to` or `stop at` can follow this",
                    help="move it before the `go to` it should change, or delete it",
                )
            )
    return FrontEnd(source, program, graph, sink.sorted(), parsed.comments)


def too_big(text: str, max_bytes: int) -> bool:
    """UTF-8 size over the limit, without encoding when the length alone decides."""
    if len(text) > max_bytes:
        return True
    return len(text) * 4 > max_bytes and len(text.encode("utf-8", "surrogatepass")) > max_bytes
