"""What `navlang roadmap` reports: counts, components, where the landmarks sit; and the
warnings that go with them. Pure functions over a built roadmap and its world."""

from __future__ import annotations

from typing import Any

from navlang.diagnostics import Diagnostic, warning
from navlang.roadmap.components import components
from navlang.roadmap.model import ADDED, POSE_GRAPH, Roadmap
from navlang.world.model import World

# Component sizes and edges through obstacles listed in the text report (the JSON lists all).
_SIZES_SHOWN = 10
_CROSSINGS_SHOWN = 20


def collision_check_state(world: World) -> str:
    if world.map is None:
        return "off (no map)"
    return "on" if world.config.roadmap.collision_check else "off"


def roadmap_report(roadmap: Roadmap, world: World, display: str) -> dict[str, Any]:
    """The report as JSON-ready data; `display` is how to name the world file."""
    labels, sizes = components(roadmap)
    counts = {
        kind: int((roadmap.kinds == code).sum()) // 2
        for kind, code in (("pose-graph", POSE_GRAPH), ("added", ADDED))
    }
    params = world.config.roadmap
    stats = roadmap.stats
    landmarks = {
        lm.name: {"node": lm.node, "component": int(labels[roadmap.index(lm.node)])}
        for lm in world.landmarks.values()
    }
    return {
        "world": display,
        "nodes": roadmap.node_count,
        "edges": roadmap.edge_count,
        "edges_by_kind": counts,
        "k": params.k,
        "radius": params.radius,
        "collision_check": collision_check_state(world),
        "dropped_by_collision_check": stats.get("dropped_by_collision_check", 0),
        "pose_graph_edges_through_obstacles": stats.get("pose_graph_edges_through_obstacles", 0),
        "self_loops_dropped": stats.get("self_loops_dropped", 0),
        "duplicate_pose_graph_edges_merged": stats.get("duplicate_pose_graph_edges_merged", 0),
        "components": sizes,
        "landmarks": landmarks,
        "edges_through_obstacles": crossings_json(world),
    }


def crossings_json(world: World) -> list[dict[str, Any]]:
    """Each pose-graph edge through an obstacle: its vertex ids, the frame (x, y) of the
    first blocked cell it meets going from `start`, how many blocked cells it touches, and
    whether the roadmap kept it."""
    from navlang.roadmap.crossings import pose_graph_crossings

    kept = not world.config.roadmap.drop_pose_edges_through_obstacles
    return [
        {
            "start": c.start,
            "end": c.end,
            "first_blocked_cell": [round(c.cell[0], 6) + 0.0, round(c.cell[1], 6) + 0.0],
            "blocked_cells": c.cells,
            "kept": kept,
        }
        for c in pose_graph_crossings(world)
    ]


def crossing_text(edge: dict[str, Any]) -> str:
    """`1 - 2: first blocked cell at (2.05, 0.55), 2 blocked cells`."""
    x, y = edge["first_blocked_cell"]
    cells = edge["blocked_cells"]
    return (
        f"{edge['start']} - {edge['end']}: first blocked cell at ({x:g}, {y:g}), "
        f"{cells} blocked cell{'s' if cells != 1 else ''}"
    )


def report_text(report: dict[str, Any]) -> str:
    sizes: list[int] = report["components"]
    shown = ", ".join(str(s) for s in sizes[:_SIZES_SHOWN])
    if len(sizes) > _SIZES_SHOWN:
        shown += f", ... ({len(sizes) - _SIZES_SHOWN} more)"
    rows = [
        ("pose-graph edges", report["edges_by_kind"]["pose-graph"]),
        ("added edges", report["edges_by_kind"]["added"]),
        ("collision check", report["collision_check"]),
        ("dropped by the collision check", report["dropped_by_collision_check"]),
        ("pose-graph edges through obstacles", report["pose_graph_edges_through_obstacles"]),
        ("self-loops dropped", report["self_loops_dropped"]),
        ("duplicate pose-graph edges merged", report["duplicate_pose_graph_edges_merged"]),
        ("components", f"{len(sizes)} (sizes {shown})" if sizes else "0"),
    ]
    width = max(len(label) for label, _ in rows)
    lines = [
        f"roadmap of {report['world']}: {report['nodes']} nodes, {report['edges']} edges "
        f"(k = {report['k']}, radius = {report['radius']:g})"
    ]
    lines += [f"  {label:<{width}}  {value}" for label, value in rows]
    crossings: list[dict[str, Any]] = report["edges_through_obstacles"]
    if crossings:
        kept = "kept" if crossings[0]["kept"] else "dropped"
        lines.append(f"pose-graph edges through obstacles ({kept}):")
        lines += [f"  {crossing_text(edge)}" for edge in crossings[:_CROSSINGS_SHOWN]]
        if len(crossings) > _CROSSINGS_SHOWN:
            lines.append(
                f"  ... ({len(crossings) - _CROSSINGS_SHOWN} more; --format json lists all)"
            )
    landmarks: dict[str, dict[str, int]] = report["landmarks"]
    if landmarks:
        lines.append("landmarks:")
        name_width = max(len(name) for name in landmarks)
        for name, place in landmarks.items():
            lines.append(
                f"  {name:<{name_width}}  node {place['node']}, component {place['component']}"
            )
    return "\n".join(lines) + "\n"


def report_warnings(report: dict[str, Any], landmark_file: str | None) -> list[Diagnostic]:
    """W401 when landmarks sit in different components (no path joins them); W402 when
    pose-graph edges cross obstacles (often a misaligned map)."""
    found: list[Diagnostic] = []
    groups: dict[int, list[str]] = {}
    for name, place in report["landmarks"].items():
        groups.setdefault(place["component"], []).append(name)
    if len(groups) > 1:
        notes = [
            f"component {c}: " + ", ".join(f"`{name}`" for name in names)
            for c, names in sorted(groups.items())
        ]
        found.append(
            warning(
                "W401",
                f"the landmarks sit in {len(groups)} separate roadmap components",
                notes=notes,
                help="no path joins landmarks of different components; raise `radius` or "
                "`k` in `[roadmap]`, or add pose-graph edges",
                file=landmark_file,
            )
        )
    crossing = report["pose_graph_edges_through_obstacles"]
    if crossing:
        edges = "edge crosses" if crossing == 1 else "edges cross"
        listed: list[dict[str, Any]] = report.get("edges_through_obstacles", [])
        kept = not listed or listed[0]["kept"]
        shown = [f"edge {crossing_text(edge)}" for edge in listed[:3]]
        if len(listed) > 3:
            shown.append(f"and {len(listed) - 3} more (the report lists them)")
        if kept:
            fate = "pose-graph edges are kept: the robot drove them"
            drop = "; to plan around them, set `drop_pose_edges_through_obstacles = true`"
        else:
            fate, drop = "they are dropped (`drop_pose_edges_through_obstacles = true`)", ""
        found.append(
            warning(
                "W402",
                f"{crossing} pose-graph {edges} obstacles of the map",
                notes=[fate, *shown],
                help="many of them usually means the map and the pose graph are not aligned "
                f"(check `map_from_world` and the map's `origin`){drop}",
                file=report["world"],
            )
        )
    return found
