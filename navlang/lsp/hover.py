"""Hover: on a landmark, what the world knows of it (node, position, component, keyframe,
camera box) with a picture of its crop; on a statement, what it compiled to."""

from __future__ import annotations

import base64

from lsprotocol import types

from navlang.lang.ast import head_text
from navlang.lsp.context import Context
from navlang.lsp.positions import from_position, span_range
from navlang.names import normal_name
from navlang.workspace.engine import Analysis
from navlang.workspace.facts import crop_jpeg, landmark_facts
from navlang.workspace.lookup import name_at, segments_of, statement_at
from navlang.workspace.worlds import WorldState


def _number(value: float) -> str:
    return f"{value:.2f}".rstrip("0").rstrip(".")


def _landmark(state: WorldState | None, name: str) -> str | None:
    if state is None:
        return None
    facts = landmark_facts(state).get(normal_name(name))
    if facts is None:
        return None
    lines = [f"**{facts.name}**" + (f" — {facts.label}" if facts.label else ""), ""]
    lines.append(f"- node {facts.node}")
    if facts.position is not None:
        lines.append("- position (" + ", ".join(_number(c) for c in facts.position) + ")")
    if facts.component is not None:
        lines.append(f"- roadmap component {facts.component}")
    if facts.keyframe is not None:
        lines.append(f"- keyframe {facts.keyframe}")
    if facts.camera is not None:
        box = ", ".join(_number(v) for v in facts.bbox) if facts.bbox else "no box"
        lines.append(f"- camera {facts.camera}, box [{box}]")
    picture = crop_jpeg(state, facts)
    if picture is not None:
        data = base64.b64encode(picture).decode("ascii")
        lines += ["", f"![{facts.name}](data:image/jpeg;base64,{data})"]
    return "\n".join(lines)


def _statement(analysis: Analysis, line: int, column: int) -> str | None:
    program = analysis.program
    statement = statement_at(program, line, column) if program is not None else None
    if statement is None:
        return None
    segments = segments_of(analysis.compiled, statement)
    if not segments or analysis.compiled is None:
        return None
    waypoints = analysis.compiled.waypoints
    lines = [f"`{head_text(statement)}` compiled to:", ""]
    for segment in segments:
        where = ", ".join(f"iteration {i}" for i in segment.iterations)
        lines.append(
            f"- {_number(segment.length)} m, node {waypoints[segment.start].node} → "
            f"node {waypoints[segment.end].node}" + (f" ({where})" if where else "")
        )
    total = sum(s.length for s in segments)
    if len(segments) > 1:
        lines += ["", f"{len(segments)} runs, {_number(total)} m in all"]
    return "\n".join(lines)


def hover(context: Context, params: types.HoverParams) -> types.Hover | None:
    analysis = context.analysis(params.text_document.uri)
    source = context.source(params.text_document.uri)
    if analysis is None or analysis.source is None or analysis.program is None or source is None:
        return None
    line, column = from_position(source, params.position, context.encoding)
    name = name_at(analysis.program, line, column)
    if name is not None:
        # Loaded here too: a program with errors is not compiled, so its world may not be yet.
        text = _landmark(context.engine.loaded_world(analysis.path), name.text)
        if text is not None:
            return types.Hover(
                contents=types.MarkupContent(types.MarkupKind.Markdown, text),
                range=span_range(source, name.span, context.encoding),
            )
    compiled = _statement(analysis, line, column)
    if compiled is None:
        return None
    return types.Hover(contents=types.MarkupContent(types.MarkupKind.Markdown, compiled))
