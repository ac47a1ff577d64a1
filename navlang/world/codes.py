"""Diagnostic codes of the world files: `world.toml`, pose graphs, maps, landmarks (E3xx/W3xx)."""

from __future__ import annotations

from navlang.diagnostics import CodeDoc

CODES: dict[str, CodeDoc] = {
    # --- world.toml: E300-E309 ---
    "E300": CodeDoc(
        "world file cannot be read",
        "A world file (`world.toml`, a pose graph, a map, a landmark file) is missing, is not a "
        "file, cannot be read, or is not valid UTF-8 text.",
        'posegraph = "missing.g2o"',
    ),
    "E301": CodeDoc(
        "`world.toml` is not valid TOML",
        "The TOML parser rejected the file; the position is where it gave up.",
        "[world]\nposegraph = posegraph.g2o   # the value needs quotes",
    ),
    "E302": CodeDoc(
        "unknown key in `world.toml`",
        "Only the documented tables and keys are allowed, so a typo never silently falls back "
        "to a default. The help line suggests the closest known key.",
        "[roadmap]\nradious = 2.0",
    ),
    "E303": CodeDoc(
        "wrong type or value in `world.toml`",
        "A key has a value of the wrong type (a string where a number is expected, ...) or "
        "outside its allowed range.",
        '[roadmap]\nk = "five"',
    ),
    "E304": CodeDoc(
        "required key missing in `world.toml`",
        "`[world] posegraph` must always be given.",
        '[world]\nmap = "map.yaml"',
    ),
    "E305": CodeDoc(
        "file named by `world.toml` does not exist",
        "Paths in `world.toml` are relative to the folder of `world.toml`; the file it names is "
        "not there.",
        '[world]\nposegraph = "graph.g2o"   # but the folder holds posegraph.g2o',
    ),
    # --- pose graphs: E310-E319, W310-W319 ---
    "E310": CodeDoc(
        "pose graph format not recognised",
        'With `posegraph_format = "auto"` the format is chosen by extension (`.g2o`, `.json`) '
        "and otherwise by the content (a `VERTEX_`/`EDGE_` tag, 8 numbers a line for TUM, 12 "
        "for KITTI). Set `posegraph_format` explicitly when detection fails.",
        'posegraph = "poses.dat"   # holding 5 numbers a line',
    ),
    "E311": CodeDoc(
        "wrong number of values on a pose-graph line",
        "Every line of a pose graph has a fixed number of values for its tag or format "
        "(g2o `VERTEX_SE2 id x y theta`, `EDGE_SE2 i j dx dy dtheta` plus 6 information "
        "entries, TUM 8 numbers, KITTI 12).",
        "VERTEX_SE2 0 1.0 2.0",
    ),
    "E312": CodeDoc(
        "invalid number in a pose graph",
        "A value is not a number, is NaN or infinite, or an id is not a whole number (that "
        "fits 64 bits).",
        "VERTEX_SE2 0 nan 2.0 0.0",
    ),
    "E313": CodeDoc(
        "duplicate vertex id",
        "Node ids are the pose graph's vertex ids, so each may appear once.",
        "VERTEX_SE2 4 0 0 0\nVERTEX_SE2 4 1 0 0",
    ),
    "E314": CodeDoc(
        "edge to an unknown vertex",
        "An edge names a vertex id that no vertex line defines.",
        "VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 7 1 0 0 1 0 0 1 0 1",
    ),
    "E315": CodeDoc(
        "invalid rotation",
        "A quaternion is not of unit length (tolerance 1e-3), or a rotation matrix is not "
        "orthonormal with determinant +1.",
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 2",
    ),
    "E316": CodeDoc(
        "empty pose graph",
        "The pose graph has no poses, so there is nothing to navigate on.",
        "# only a comment",
    ),
    "E317": CodeDoc(
        "malformed navlang pose-graph JSON",
        'The navlang JSON pose graph is `{"keyposes": [{"id", "R", "t"}, ...], '
        '"edges": [[i, j], ...]}`; the file is not valid JSON or does not have this shape.',
        '{"keyposes": [{"id": 0, "R": [[1, 0, 0]], "t": [0, 0, 0]}]}',
    ),
    "E318": CodeDoc(
        "pose-graph position too far from the origin",
        "Every coordinate of a vertex, as the pose graph gives it and after `map_from_world`, "
        "must lie within 1e12 m of the origin (a million million metres). Beyond that, "
        "distances and their squares leave float64's range, so the roadmap could not measure "
        "its edges. A value this large is a unit mistake or a damaged file; the note lists the "
        "vertices.",
        "VERTEX_SE2 7 1e200 0.0 0.0",
    ),
    "W310": CodeDoc(
        "information matrices that are not positive definite",
        "Some g2o edges carry an information matrix that is not positive definite. navlang "
        "only uses the edges' connectivity, so it goes on; real files have them.",
        "EDGE_SE2 0 1 1 0 0 1 0 0 -1 0 1",
    ),
    "W311": CodeDoc(
        "pose-graph lines skipped",
        "Lines with g2o tags navlang does not read (e.g. `FIX`, `VERTEX_XY`) are skipped and "
        "counted.",
        "FIX 0",
    ),
    "W312": CodeDoc(
        "edges-only pose graph is not connected",
        "A g2o file without vertex lines gets its positions chained from the edge measurements "
        "along a breadth-first tree; each further part of the graph starts again at the origin.",
        "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 5 6 1 0 0 1 0 0 1 0 1",
    ),
    "W313": CodeDoc(
        "a pose-graph vertex is far from all its neighbours",
        "Every pose-graph edge of the vertex is over 1000 times the graph's median edge "
        "length. Real pose graphs stay within a few hundred times (the public datasets reach "
        "350x); a vertex this far off is almost always a mistyped coordinate, and every path "
        "through it is that long. The note lists the vertices and how far each one's nearest "
        "neighbour is. A single long edge between otherwise ordinary vertices (a loop closure) "
        "is not reported.",
        "VERTEX_SE2 20 14100000.967651 3.1 0.0   # 14.967651 with digits slipped in",
    ),
    # --- occupancy maps: E320-E329, W320 ---
    "E320": CodeDoc(
        "map YAML is not valid",
        "The map file is not valid YAML or not a mapping of keys to values.",
        "image: map.pgm\nresolution: [0.05",
    ),
    "E321": CodeDoc(
        "map YAML is missing a key",
        "ROS map_server needs `image`, `resolution` and `origin`.",
        "image: map.pgm\nresolution: 0.05",
    ),
    "E322": CodeDoc(
        "invalid value in the map YAML",
        "`resolution` must be positive, `origin` three finite numbers, thresholds within "
        "[0, 1] with `free_thresh` <= `occupied_thresh`, `mode` one of trinary, scale, raw, "
        "`negate` 0 or 1.",
        "resolution: -0.05",
    ),
    "E323": CodeDoc(
        "map image cannot be read",
        "The image named by the map YAML is missing, is not a PGM/PNG image OpenCV can decode, "
        "or is corrupt.",
        "image: nowhere.pgm",
    ),
    "E324": CodeDoc(
        "map image too large",
        "The image header declares more pixels than the limit (20000 x 20000); it is refused "
        "before decoding so a bad header cannot exhaust memory.",
        "P5\n100000 100000\n255",
    ),
    "W320": CodeDoc(
        "unknown key in the map YAML",
        "map_server ignores keys it does not know; navlang warns, because it is usually a typo.",
        "ocupied_thresh: 0.65",
    ),
    "W321": CodeDoc(
        "map origin with a yaw",
        "The map YAML's `origin` has a yaw other than 0. navlang turns the map by it, as "
        "map_server's OccupancyGrid message says and RViz draws it, but Nav2's costmap and AMCL "
        "ignore the yaw and use the map unturned, so the obstacles navlang checks the roadmap "
        "against are not where the robot's planner puts them. Rotate the image instead and "
        "write a yaw of 0.",
        "image: map.pgm\nresolution: 0.05\norigin: [-10.0, -5.0, 0.3]",
    ),
    # --- landmark file: E330-E339 ---
    "E330": CodeDoc(
        "landmark file is not valid YAML",
        "The landmark file could not be parsed as YAML.",
        "landmarks:\n  door: {keyframe: 3",
    ),
    "E331": CodeDoc(
        "duplicate key in the landmark file",
        "A landmark name (or a key inside one entry) appears twice. YAML libraries often keep "
        "the last one silently; navlang refuses and names both lines.",
        "landmarks:\n  door: {keyframe: 1}\n  door: {keyframe: 2}",
    ),
    "E332": CodeDoc(
        "wrong structure or type in the landmark file",
        "The file is a top-level `landmarks:` mapping from name to an entry with `keyframe` "
        "(int), `node` (int), `label` (text), `camera` (int), `bbox` ([x, y, w, h], w and h "
        "positive), `thumbnail` (text).",
        "landmarks:\n  door: {keyframe: twelve}",
    ),
    "E333": CodeDoc(
        "unknown key in a landmark entry",
        "Landmark entries know `keyframe`, `node`, `label`, `camera`, `bbox` and `thumbnail`.",
        "landmarks:\n  door: {keyfrme: 3}",
    ),
    "E334": CodeDoc(
        "landmark has neither `keyframe` nor `node`",
        "Each landmark needs a keyframe (its node defaults to that keyframe's node) or an "
        "explicit `node`.",
        "landmarks:\n  door: {label: front door}",
    ),
    "E335": CodeDoc(
        "landmark keyframe or node is not in the pose graph",
        "`keyframe` and `node` are pose-graph vertex ids.",
        "landmarks:\n  door: {keyframe: 99999}",
    ),
    "E336": CodeDoc(
        "landmark camera not in the rig",
        "`camera` is an index into the rig's cameras.",
        "landmarks:\n  door: {keyframe: 3, camera: 9}",
    ),
    "E337": CodeDoc(
        "landmark box outside the camera image",
        "`bbox: [x, y, w, h]` must lie inside the image of its camera.",
        "landmarks:\n  door: {keyframe: 3, camera: 0, bbox: [600, 10, 100, 50]}",
    ),
    # --- whole world: E340-E349 ---
    "E340": CodeDoc(
        "invalid `map_from_world`",
        "`map_from_world` must be a 4x4 matrix with last row 0 0 0 1; with a map present it "
        "must be rigid (a rotation and a translation) and take the `up` axis to +z, so the "
        "pose graph lies in the map's plane. The 2-D outputs (the route export, `geojson`, "
        "`nav2-yaml`, `ros-path`) need the same map plane in every world, map or not: when the "
        "frame's up is not +z they are refused, and the help gives the `map_from_world` line "
        'for that `up` (for `up = "-y"`, `[[1,0,0,0],[0,0,1,0],[0,-1,0,0],[0,0,0,1]]`).',
        'up = "-y"   # with a map and the identity map_from_world',
    ),
    "E360": CodeDoc(
        "action without a duration",
        "Every `[actions.NAME]` table in `world.toml` gives the action's `duration` in "
        "seconds: the compiler adds it to the program's estimated time. `rmf_category` (the "
        "Open-RMF action category, default the action's name) and `description` are optional.",
        '[actions.photo]\ndescription = "take a picture"',
    ),
    "E361": CodeDoc(
        "action declared twice",
        "Two `[actions.NAME]` tables have names that are equal after Unicode NFC normalisation "
        "(the same letters, encoded differently), so a program could not tell them apart.",
        '[actions."caf\\u00e9"]\nduration = 1\n[actions."cafe\\u0301"]\nduration = 2',
    ),
    "W341": CodeDoc(
        "`k` larger than the pose graph",
        "`[roadmap] k` asks each node for more nearest neighbours than there are other vertices "
        "in the pose graph. The roadmap links each node to all the others in range (k is "
        "clamped to the vertex count minus one); a k this large usually means a typing slip. "
        "`k` itself may be at most 1000.",
        "[roadmap]\nk = 500   # the pose graph has 45 vertices",
    ),
    "W370": CodeDoc(
        "two landmarks look like the same object",
        "The `seen_from` list that `navlang landmark find --save` wrote shows one landmark's "
        "crop found where another landmark is declared (its keyframe and camera, a box "
        "overlapping its box by at least half): the two crops match each other, so they are "
        "likely one object under two names. `navlang check` reports it from the landmark file "
        "alone, without looking at images.",
        "landmarks:\n  door: {keyframe: 3, camera: 0, bbox: [10, 10, 50, 80],\n"
        "         seen_from: [{keyframe: 9, camera: 1, bbox: [200, 40, 60, 90]}]}\n"
        "  entrance: {keyframe: 9, camera: 1, bbox: [205, 42, 58, 88]}",
    ),
}
