"""Path file writers: json (canonical `navlang.path/2`), csv, geojson, nav2-yaml, ros-path.

Every writer is a pure function of the path and the context and returns text that is the same
bytes on every machine and hash seed: floats rounded to 1e-6, keys in a fixed order, `\\n` line
ends and a final newline.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from navlang.compile.path import Action, CompiledPath, Segment, Waypoint
from navlang.compile.rmf_task import write_rmf_task
from navlang.compile.rounding import num

FORMAT = "navlang.path/2"


@dataclass(frozen=True)
class WriteContext:
    """`program` and `world` as they appear in the file: POSIX paths relative to the output
    file's folder (DECISIONS: Positions, spans, ids). `places` names roadmap vertex ids as the
    RMF navigation graph does (`navlang.roadmap.rmf.place_names`); only `rmf-task` reads it."""

    program: str
    world: str
    places: Mapping[int, str] | None = None


def _dump(value: object) -> str:
    return json.dumps(value, ensure_ascii=False, allow_nan=False)


def _lines(items: list[object], indent: str) -> str:
    """A JSON array with one compact item per line (diff-friendly)."""
    return _array([_dump(item) for item in items], indent)


def _array(texts: list[str], indent: str) -> str:
    """A JSON array of already-serialised items, one per line."""
    if not texts:
        return "[]"
    body = ",\n".join(f"{indent}  {text}" for text in texts)
    return f"[\n{body}\n{indent}]"


def write_json(path: CompiledPath, ctx: WriteContext) -> str:
    names: dict[str | None, str] = {}  # landmark -> its JSON text (paths repeat a few names)

    def name(landmark: str | None) -> str:
        if landmark not in names:
            names[landmark] = _dump(landmark)
        return names[landmark]

    # Written by hand, not json.dumps per item: paths have many waypoints. Same bytes as
    # json.dumps (floats by repr, the same separators).
    waypoints = [
        f'{{"node": {w.node}, "position": [{num(w.position[0])!r}, {num(w.position[1])!r}, '
        f'{num(w.position[2])!r}], "landmark": {name(w.landmark)}}}'
        for w in path.waypoints
    ]
    segments = [
        _dump(
            {
                "command": s.command,
                "line": s.line,
                "column": s.column,
                "iterations": list(s.iterations),
                "landmark": s.landmark,
                "from": s.start,
                "to": s.end,
                "length": num(s.length),
                "duration": num(s.duration),
            }
        )
        for s in path.segments
    ]
    actions = [
        _dump(
            {
                "kind": a.kind,
                "name": a.name,
                "waypoint": a.waypoint,
                "duration": num(a.duration),
                "line": a.line,
                "column": a.column,
                "iterations": list(a.iterations),
            }
        )
        for a in path.actions
    ]
    head = [
        ("format", FORMAT),
        ("program", ctx.program),
        ("world", ctx.world),
        ("frame", path.frame),
        ("length", num(path.length)),
        ("duration", num(path.duration)),
    ]
    out = ["{"]
    out += [f"  {_dump(k)}: {_dump(v)}," for k, v in head]
    out.append(f'  "waypoints": {_array(waypoints, "  ")},')
    out.append(f'  "segments": {_array(segments, "  ")},')
    out.append(f'  "actions": {_array(actions, "  ")}')
    out.append("}")
    return "\n".join(out) + "\n"


def write_csv(path: CompiledPath, ctx: WriteContext) -> str:
    """One row per waypoint; `command`/`line`/`duration` name the command whose segment ends
    there and its seconds. Each `wait` and `do` adds a row after its waypoint's, with the same
    index and position (`kind` tells the rows apart)."""
    # The first segment to end at a waypoint is the one that drove there (or `start at`'s);
    # later ones there have zero length and zero seconds (`go to` where the robot already is,
    # a `visit` leg to a landmark on the same node), and would hide its command and time.
    ends: dict[int, Segment] = {}
    for segment in path.segments:
        ends.setdefault(segment.end, segment)
    at: dict[int, list[Action]] = {}
    for action in path.actions:
        at.setdefault(action.waypoint, []).append(action)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(
        ["index", "node", "x", "y", "z", "landmark", "kind", "command", "line", "duration"]
    )
    for i, w in enumerate(path.waypoints):
        seg = ends.get(i)
        place = [i, w.node, *(repr(num(c)) for c in w.position)]
        writer.writerow(
            [
                *place,
                w.landmark or "",
                "waypoint",
                seg.command if seg else "",
                seg.line if seg else "",
                repr(num(seg.duration)) if seg else "",
            ]
        )
        for action in at.get(i, ()):
            row = [action.kind, action.command, action.line, repr(num(action.duration))]
            writer.writerow([*place, "", *row])
    return buffer.getvalue()


def write_geojson(path: CompiledPath, ctx: WriteContext) -> str:
    """The path as a LineString and each landmark waypoint as a Point. Coordinates are x, y in
    metres in the map plane (as Nav2's route graphs use them), not longitude/latitude; the
    `crs` member is the one Nav2's sample graphs carry (`navlang.world.plane.GEOJSON_CRS`)."""
    from navlang.world.plane import GEOJSON_CRS

    line = [[num(w.position[0]), num(w.position[1])] for w in path.waypoints]
    features: list[object] = [
        {
            "type": "Feature",
            "geometry": {"type": "LineString", "coordinates": line},
            "properties": {"kind": "path", "length": num(path.length)},
        }
    ]
    seen: set[tuple[str, int]] = set()
    for w in path.waypoints:
        if w.landmark is None or (w.landmark, w.node) in seen:
            continue
        seen.add((w.landmark, w.node))
        features.append(
            {
                "type": "Feature",
                "geometry": {
                    "type": "Point",
                    "coordinates": [num(w.position[0]), num(w.position[1])],
                },
                "properties": {"kind": "landmark", "name": w.landmark, "node": w.node},
            }
        )
    head = [
        ("type", "FeatureCollection"),
        ("name", ctx.program),
        ("crs", GEOJSON_CRS),
        (
            "navlang",
            {
                "format": FORMAT,
                "world": ctx.world,
                "frame": path.frame,
                "units": "m",
                "coordinates": f"x, y in metres in the `{path.frame}` frame, not longitude and "
                "latitude",
            },
        ),
    ]
    out = ["{"]
    out += [f"  {_dump(k)}: {_dump(v)}," for k, v in head]
    out.append(f'  "features": {_lines(features, "  ")}')
    out.append("}")
    return "\n".join(out) + "\n"


Quaternion = tuple[float, float, float, float]  # (w, x, y, z)
Vector = tuple[float, float, float]


def headings(waypoints: tuple[Waypoint, ...], up: Vector) -> list[Vector]:
    """Unit heading of each waypoint towards the next one, in the plane perpendicular to `up`;
    a waypoint with no later move keeps the previous heading, and a path that never moves
    faces the frame's +x (or +y when x is up)."""
    out: list[Vector] = []
    for i, w in enumerate(waypoints):
        found = None
        for nxt in waypoints[i + 1 :]:
            move = _flat(tuple(b - a for a, b in zip(w.position, nxt.position, strict=True)), up)
            if move is not None:
                found = move
                break
        if found is None:
            found = out[-1] if out else _flat((1.0, 0.0, 0.0), up) or _flat((0.0, 1.0, 0.0), up)
        assert found is not None
        out.append(found)
    return out


def _flat(v: tuple[float, ...], up: Vector) -> Vector | None:
    """`v` without its component along `up`, as a unit vector (None when that is zero)."""
    along = sum(a * b for a, b in zip(v, up, strict=True))
    x, y, z = (a - along * b for a, b in zip(v, up, strict=True))
    norm = math.sqrt(x * x + y * y + z * z)
    return (x / norm, y / norm, z / norm) if norm > 1e-9 else None


def orientation(heading: Vector, up: Vector) -> Quaternion:
    """The rotation taking the frame's x axis to `heading` and its z axis to `up` (the ROS
    convention of x forward, z up): for up = +z a yaw about z. Rounded, with w >= 0."""
    h, u = heading, up
    v = (u[1] * h[2] - u[2] * h[1], u[2] * h[0] - u[0] * h[2], u[0] * h[1] - u[1] * h[0])
    # Rotation matrix columns h, v, u: r[i][j] is row i, column j.
    r = [[h[i], v[i], u[i]] for i in range(3)]
    trace = r[0][0] + r[1][1] + r[2][2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = (s / 4, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s)
    elif r[0][0] >= r[1][1] and r[0][0] >= r[2][2]:
        s = 2.0 * math.sqrt(1.0 + r[0][0] - r[1][1] - r[2][2])
        q = ((r[2][1] - r[1][2]) / s, s / 4, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s)
    elif r[1][1] >= r[2][2]:
        s = 2.0 * math.sqrt(1.0 + r[1][1] - r[0][0] - r[2][2])
        q = ((r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, s / 4, (r[1][2] + r[2][1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + r[2][2] - r[0][0] - r[1][1])
        q = ((r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, s / 4)
    if q[0] < 0:  # q and -q are the same rotation: one spelling for the diff
        q = (-q[0], -q[1], -q[2], -q[3])
    return (num(q[0]), num(q[1]), num(q[2]), num(q[3]))


def orientations(path: CompiledPath) -> list[Quaternion]:
    return [orientation(h, path.up) for h in headings(path.waypoints, path.up)]


def write_nav2_yaml(path: CompiledPath, ctx: WriteContext) -> str:
    """The RViz Nav2 panel's waypoints file (`waypoints: {waypointN: {pose, orientation}}`,
    orientation as [w, x, y, z]) facing the next waypoint. Numbers are written so YAML 1.1
    readers take them for floats; the header names the frame, which the panel ignores."""
    from navlang.compile.yamltext import comment_text, yaml_float

    frame = comment_text(path.frame)
    offset = "" if path.frame == "map" else f", so they are off by the `map` <- `{frame}` transform"
    out = [
        f"# navlang path of {comment_text(ctx.program)} (world {comment_text(ctx.world)}), metres",
        f"# poses in the `{frame}` frame; the RViz Nav2 panel reads every pose in `map`{offset}",
        "waypoints:",
    ]
    for i, (w, q) in enumerate(zip(path.waypoints, orientations(path), strict=True)):
        pose = ", ".join(yaml_float(num(c)) for c in w.position)
        facing = ", ".join(yaml_float(c) for c in q)
        out += [
            f"  waypoint{i}:",
            f"    pose: [{pose}]",
            f"    orientation: [{facing}]",
        ]
    if not path.waypoints:
        out[-1] = "waypoints: {}"
    return "\n".join(out) + "\n"


def write_ros_path(path: CompiledPath, ctx: WriteContext) -> str:
    """A nav_msgs/Path message as JSON (zero stamps: the path is not tied to a time)."""
    header = {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": path.frame}
    poses: list[object] = []
    for w, (qw, qx, qy, qz) in zip(path.waypoints, orientations(path), strict=True):
        poses.append(
            {
                "header": header,
                "pose": {
                    "position": {
                        "x": num(w.position[0]),
                        "y": num(w.position[1]),
                        "z": num(w.position[2]),
                    },
                    "orientation": {"x": qx, "y": qy, "z": qz, "w": qw},
                },
            }
        )
    out = ["{", f'  "header": {_dump(header)},', f'  "poses": {_lines(poses, "  ")}', "}"]
    return "\n".join(out) + "\n"


Writer = Callable[[CompiledPath, WriteContext], str]

WRITERS: dict[str, Writer] = {
    "json": write_json,
    "csv": write_csv,
    "geojson": write_geojson,
    "nav2-yaml": write_nav2_yaml,
    "ros-path": write_ros_path,
    "rmf-task": write_rmf_task,
}

# Formats that hold poses only: a path's `wait` and `do` are dropped from them (W530).
POSES_ONLY = ("nav2-yaml", "ros-path")

# The file suffix each format gets when the output name is chosen for the user.
SUFFIXES: dict[str, str] = {
    "json": ".path.json",
    "csv": ".path.csv",
    "geojson": ".path.geojson",
    "nav2-yaml": ".waypoints.yaml",
    "ros-path": ".ros-path.json",
    "rmf-task": ".rmf-task.json",
}
