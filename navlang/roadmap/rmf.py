"""The roadmap as an Open-RMF navigation graph (`NAME.nav_graph.yaml`), and the names of its
vertices, which the RMF task (`navlang compile --format rmf-task`) uses as places.

The file is what `rmf_fleet_adapter`'s `parse_graph` reads: a `levels` map with one level (named
by the world's `frame`), its `vertices` as `[x, y, {name: ...}]` in the map plane and its `lanes`
as `[from, to, {}]` vertex indices, one lane per direction of every roadmap edge; empty `lifts`
and `doors` maps, so the reader has nothing to warn about. Every vertex is named, because RMF
finds a task's places by name: a landmark node by the landmark (the first in the landmark file
when several share a node), any other node `n<vertex id>` (with `_` added while a landmark
already has that name). Names are written as JSON strings, which YAML reads as they are.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence

import numpy as np

from navlang.roadmap.model import Roadmap
from navlang.world.model import Landmark


def place_names(ids: Sequence[int], landmarks: Mapping[str, Landmark]) -> dict[int, str]:
    """Vertex id -> its RMF place name, for every id."""
    named: dict[int, str] = {}
    for landmark in sorted(landmarks.values(), key=lambda m: (m.line, m.name)):
        named.setdefault(landmark.node, landmark.name)
    taken = set(named.values())
    out: dict[int, str] = {}
    for vid in ids:
        name = named.get(vid)
        if name is None:
            name = f"n{vid}"
            while name in taken:
                name += "_"
            taken.add(name)
        out[vid] = name
    return out


def nav_graph_yaml(roadmap: Roadmap, names: Mapping[int, str], level: str) -> str:
    """The navigation graph text; x, y are the first two coordinates (the caller has checked
    that the world has a map plane)."""
    xy = (np.asarray(roadmap.positions[:, :2], dtype=np.float64) + 0.0).tolist()
    lines = [
        "# An Open-RMF navigation graph written by `navlang roadmap --export`.",
        "building_name: navlang",
        "lifts: {}",
        "doors: {}",
        "levels:",
        f"  {json.dumps(level, ensure_ascii=False)}:",
        "    vertices:",
    ]
    for vid, (x, y) in zip(roadmap.ids.tolist(), xy, strict=True):
        name = json.dumps(names[vid], ensure_ascii=False)
        lines.append(f"      - [{round(x, 6) + 0.0!r}, {round(y, 6) + 0.0!r}, {{name: {name}}}]")
    if not roadmap.node_count:
        lines[-1] = "    vertices: []"
    lines.append("    lanes:" if roadmap.indices.size else "    lanes: []")
    for a, b in zip(roadmap.rows.tolist(), roadmap.indices.tolist(), strict=True):
        lines.append(f"      - [{a}, {b}, {{}}]")
    return "\n".join(lines) + "\n"
