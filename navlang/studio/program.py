"""A program's analysis as the page shows it: diagnostics with their quick fixes, the path in
the picture plane coloured per command (as `navlang render` colours it), the statement table
and the motion-command graph. The analysis itself is the workspace engine's."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from navlang.compile.path import CompiledPath
from navlang.lang.motion import MotionGraph
from navlang.render.picture import avoided_rings, command_colours, commands
from navlang.report import diagnostic_json
from navlang.studio.mapdata import colour, plane_nodes, plane_of
from navlang.workspace.engine import Analysis
from navlang.workspace.fixes import Fix, fixes


def diagnostics_payload(analysis: Analysis, folder: Path) -> list[dict[str, Any]]:
    """Every diagnostic, those of the program itself marked `here` (others are about the
    world's files) with the engine's quick fixes (navlang.workspace.fixes), files named
    relative to the world's folder."""
    out = []
    for d in analysis.diagnostics:
        item = _relative(diagnostic_json(d), folder)
        item["here"] = d.path == str(analysis.path)
        item["fixes"] = [_fix_json(f) for f in fixes(analysis, d)] if item["here"] else []
        out.append(item)
    return out


def _fix_json(fix: Fix) -> dict[str, Any]:
    span = fix.span
    where = {
        "line": span.line,
        "column": span.column,
        "end_line": span.end_line,
        "end_column": span.end_column,
    }
    return {"title": fix.title, "text": fix.text, "range": where}


def _relative(item: dict[str, Any], folder: Path) -> dict[str, Any]:
    def shown(name: object) -> object:
        if isinstance(name, str) and Path(name).is_absolute() and Path(name).is_relative_to(folder):
            return Path(name).relative_to(folder).as_posix()
        return name

    item["file"] = shown(item["file"])
    for label in [item["primary"], *item["secondary"]]:
        if label is not None:
            label["file"] = shown(label["file"])
    return item


def path_payload(analysis: Analysis, compiled: CompiledPath) -> dict[str, Any]:
    world = analysis.world.world if analysis.world is not None else None
    assert world is not None  # a compiled path needs a loaded world
    plane = plane_of(world)
    points = plane.project([w.position for w in compiled.waypoints]).round(3).tolist()
    colours = command_colours(analysis.graph, compiled)
    listed = commands(compiled, colours)
    segments = []
    for s in compiled.segments:
        rgb = colours.get((s.line, s.column))
        segments.append(
            {
                "command": s.command,
                "line": s.line,
                "column": s.column,
                "iterations": list(s.iterations),
                "landmark": s.landmark,
                "start": s.start,
                "end": s.end,
                "from": compiled.waypoints[s.start].node,
                "to": compiled.waypoints[s.end].node,
                "length": round(s.length, 3),
                "colour": colour(rgb) if rgb else None,
            }
        )
    assert analysis.world is not None and analysis.world.roadmap is not None
    roadmap = analysis.world.roadmap
    # The rings `navlang render` draws around what the program avoids (its own helper, so
    # both pictures agree on which ring and how big).
    rings = avoided_rings(world, roadmap, analysis.graph, plane_nodes(roadmap, world.up))
    return {
        "avoided": [
            {
                "name": r.name,
                "at": [round(r.centre[0], 3), round(r.centre[1], 3)],
                "radius": r.radius,
                "commands": [text for _, text in r.commands],
            }
            for r in rings
        ],
        "points": points,
        "nodes": [w.node for w in compiled.waypoints],
        "segments": segments,
        "legend": [
            {"text": c.legend_text(), "colour": colour(c.colour), "moves": c.moves} for c in listed
        ],
        "length": round(compiled.length, 3),
        "summary": compiled.summary(),
    }


def graph_payload(graph: MotionGraph) -> dict[str, Any]:
    """The paper's M: commands in program order and the edges with their visit-count
    conditions and resets."""
    return {
        "entry": graph.entry,
        "nodes": [
            {
                "id": n.id,
                "kind": n.kind.value,
                "text": n.text,
                "line": n.span.line,
                "column": n.span.column,
                "loops": list(n.loops),
            }
            for n in graph.nodes
        ],
        "edges": [
            {
                "source": e.source,
                "target": e.target,
                "condition": None
                if e.condition is None
                else [e.condition.node, e.condition.op.value, e.condition.value],
                "resets": list(e.resets),
            }
            for e in graph.edges
        ],
    }


def analysis_payload(analysis: Analysis, folder: Path) -> dict[str, Any]:
    return {
        "version": analysis.version,
        "superseded": analysis.superseded,
        "diagnostics": diagnostics_payload(analysis, folder),
        "errors": sum(1 for d in analysis.diagnostics if d.severity.value == "error"),
        "path": None if analysis.compiled is None else path_payload(analysis, analysis.compiled),
        "graph": None if analysis.graph is None else graph_payload(analysis.graph),
    }
