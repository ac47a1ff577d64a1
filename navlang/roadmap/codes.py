"""Diagnostic codes of the roadmap (E4xx/W4xx)."""

from __future__ import annotations

from navlang.diagnostics import CodeDoc

CODES: dict[str, CodeDoc] = {
    "E401": CodeDoc(
        "inconsistent pose-graph arrays",
        "The roadmap is built from the pose graph's vertex ids, positions and edges. The world "
        "loader rejects bad pose graphs first, so this is only seen when the roadmap is built "
        "from arrays directly: a repeated vertex id, a position that is not finite, positions "
        "of the wrong shape, or an edge to a vertex that does not exist.",
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 0 1 0 0   # vertex id 0 twice",
    ),
    "E402": CodeDoc(
        "no world found",
        "`navlang roadmap` works on a world: the `world.toml` given with `--world`, or else "
        "the nearest `world.toml` in the current folder or one of its parents.",
        "cd /tmp && navlang roadmap   # no world.toml in /tmp or above",
    ),
    "E403": CodeDoc(
        "roadmap ids do not fit a Nav2 route graph",
        "Nav2's route server reads node and edge ids as unsigned 32-bit integers, and nodes "
        "and edges share one id space: node ids are the pose graph's vertex ids, edge ids "
        "follow the largest vertex id. A negative vertex id, or ids so large that the edge ids "
        "pass 4294967295, cannot be exported.",
        "VERTEX_SE2 -1 0 0 0   # then navlang roadmap --export graph.geojson",
    ),
    "E404": CodeDoc(
        "a roadmap without edges cannot be a Nav2 route graph",
        "Nav2's route server refuses a graph file with no edges as malformed. A roadmap has "
        "none when the pose graph has no edges and no two vertices are within `radius` of "
        "each other (or there is a single vertex).",
        "VERTEX_SE2 0 0 0 0   # one vertex; then navlang roadmap --export graph.geojson",
    ),
    "W401": CodeDoc(
        "landmarks in separate roadmap components",
        "No roadmap path joins two landmarks of different connected components, so a program "
        "that goes from one to the other cannot compile. The notes list which landmarks sit "
        "in which component. A larger `radius` or `k` in `[roadmap]` adds more "
        "nearest-neighbour edges; pose-graph edges (loop closures) join parts too.",
        "[roadmap]\nradius = 0.1   # too small to link the two corridors",
    ),
    "W402": CodeDoc(
        "pose-graph edges cross obstacles of the map",
        "With a map and the collision check on, nearest-neighbour edges through obstacles are "
        "dropped, but pose-graph edges are kept because the robot drove them. Pose-graph edges "
        "that cross obstacles are counted and named (vertex ids, the first blocked cell, how "
        "many cells; `navlang roadmap` lists them all): a few are normal (doors, noise), many "
        "usually mean the map and the pose graph are not aligned. A path over one gets W521 "
        "when compiled; `drop_pose_edges_through_obstacles = true` in `[roadmap]` drops them.",
        "map_from_world = [[1,0,0,5],[0,1,0,0],[0,0,1,0],[0,0,0,1]]   # map shifted 5 m",
    ),
}
