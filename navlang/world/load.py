"""`load_world`: the pose graph, map, landmarks and rig of a `world.toml`, checked together.

Positions in the returned `World.posegraph` are in frame coordinates (after
`map_from_world`), its orientations turned by the same rotation; `World.up` is the frame's unit
up vector. With a map, `map_from_world` must be rigid and take `up` to +z. Each distinct world
(same resolved paths, same file contents by size and modification time) is loaded once per
process.
"""

from __future__ import annotations

import dataclasses
from collections import OrderedDict
from pathlib import Path
from typing import Any

import numpy as np

from navlang.cachedir import CacheFolder
from navlang.diagnostics import Diagnostic, DiagnosticError, Sink, error, warning
from navlang.sizes import approximate_bytes
from navlang.world.config import load_config
from navlang.world.files import display_name, file_stamp
from navlang.world.landmarks import LandmarkEntry, LandmarkFile, read_landmark_file
from navlang.world.model import Landmark, OccupancyMap, PoseGraph, Rig, World
from navlang.world.plane import frame_problem, map_from_world_line
from navlang.world.plausible import far_vertices
from navlang.world.posegraph import framed_orientations
from navlang.world.ranges import MAX_COORDINATE
from navlang.world.settings import RoadmapParams, WorldConfig

UP_VECTORS = {
    "z": (0.0, 0.0, 1.0),
    "-z": (0.0, 0.0, -1.0),
    "y": (0.0, 1.0, 0.0),
    "-y": (0.0, -1.0, 0.0),
    "x": (1.0, 0.0, 0.0),
    "-x": (-1.0, 0.0, 0.0),
}
RIGID_TOLERANCE = 1e-6
# A rotation part off a rotation by less than this was typed with rounded entries.
ROUNDED_TOLERANCE = 1e-2

# Loaded worlds kept per process, by count and by their size (the pose graph's and the map's
# arrays, `navlang.sizes`), so that a run over many worlds, small or huge, stays bounded; the
# newest always stays.
CACHE_SIZE = 8
CACHE_MB = 256
_CACHE: OrderedDict[tuple[Any, ...], World] = OrderedDict()


def load_world_file(path: Path) -> World:
    """`load_world(load_config(path))`."""
    return load_world(load_config(path))


def load_world(config: WorldConfig, cache: CacheFolder | None = None) -> World:
    """Load and check everything `config` names; raises `DiagnosticError` with every problem.
    With `cache`, the pose graph comes from that folder when it holds this file's
    (`navlang.world.graph_cache`)."""
    key = _cache_key(config)
    cached = _CACHE.get(key)
    if cached is not None and _image_unchanged(cached):
        _CACHE.move_to_end(key)
        return cached
    world = _load(config, cache)
    _CACHE[key] = world
    while len(_CACHE) > 1 and (len(_CACHE) > CACHE_SIZE or _kept_bytes() > CACHE_MB * (1 << 20)):
        _CACHE.popitem(last=False)
    return world


def _image_unchanged(world: World) -> bool:
    # The key stamps the files `world.toml` names; the map's image is named by the map YAML.
    return world.map is None or file_stamp(world.map.image) == world.map.image_stamp


def _kept_bytes() -> int:
    # Two levels reach the pose graph's and the map's arrays.
    return sum(approximate_bytes(kept, 2) for kept in _CACHE.values())


def _cache_key(config: WorldConfig) -> tuple[Any, ...]:
    """Resolved paths with size and modification time of every input, plus the settings, so
    `a/../a/world.toml` is the same world and an edited file is a new one."""
    stamps: list[tuple[Any, ...] | None] = []
    settings: list[Any] = []
    for item in dataclasses.fields(config):
        value = getattr(config, item.name)
        if not isinstance(value, Path):
            settings.append((item.name, value))
            continue
        try:
            stat = value.stat()
        except OSError:
            stamps.append((str(value.resolve()), None))
        else:
            stamps.append((str(value.resolve()), stat.st_size, stat.st_mtime_ns))
    return (tuple(stamps), tuple(settings))


def _load(config: WorldConfig, cache: CacheFolder | None = None) -> World:
    sink = Sink(limit=10_000)
    warnings: list[Diagnostic] = []
    posegraph = _attempt(sink, lambda: _read_posegraph(config, cache))
    grid_map = _attempt(sink, lambda: _read_map(config)) if config.map else None
    landmark_file = (
        _attempt(sink, lambda: read_landmark_file(config.landmarks)) if config.landmarks else None
    )
    rig = _attempt(sink, lambda: _read_rig(config.rig)) if config.rig else None
    rotation, translation, up = _frame(config, grid_map is not None, sink)
    landmarks: dict[str, Landmark] = {}
    positions = None
    if posegraph is not None:
        positions = _framed_positions(config, posegraph, rotation, translation, sink)
        if landmark_file is not None:
            landmarks = _landmarks(landmark_file, posegraph, rig, sink)
    sink.raise_if_errors()
    assert posegraph is not None
    warnings.extend(posegraph.warnings)
    far = far_vertices(posegraph, display_name(config.posegraph))
    if far is not None:
        warnings.append(far)
    many = too_many_neighbours(config, len(posegraph.ids))
    if many is not None:
        warnings.append(many)
    if grid_map is not None:
        warnings.extend(grid_map.warnings)
    framed = dataclasses.replace(
        posegraph,
        positions=positions,
        orientations=framed_orientations(posegraph.orientations, rotation),
    )
    return World(
        config=config,
        posegraph=framed,
        landmarks=landmarks,
        map=grid_map,
        up=up,
        warnings=warnings,
    )


def _framed_positions(
    config: WorldConfig, posegraph: PoseGraph, rotation: Any, translation: Any, sink: Sink
) -> Any:
    """The positions in frame coordinates. Every coordinate, as read and as framed, must lie
    within `MAX_COORDINATE` (E318): past it, squared distances and grid coordinates overflow
    float64 and an edge would get an infinite length, which the search takes for blocked."""
    raw = np.asarray(posegraph.positions, dtype=np.float64)
    with np.errstate(over="ignore", invalid="ignore"):
        framed = raw @ rotation.T + translation
    for positions, key in ((raw, "posegraph"), (framed, "map_from_world")):
        far = np.flatnonzero(~(np.abs(positions) <= MAX_COORDINATE).all(axis=1))
        if far.size:
            sink.add(_far_from_origin(config, posegraph.ids, positions, far, key))
            break
    return framed


def _far_from_origin(config: WorldConfig, ids: Any, positions: Any, far: Any, key: str) -> Any:
    """E318 at the `world.toml` value that put the vertices `far` out of range: the pose graph
    as read, or `map_from_world`."""
    from navlang.world.config import value_span

    shown = display_name(config.posegraph)
    if far.size == 1:
        which = f"vertex `{int(ids[far[0]])}` of `{shown}`"
    else:
        which = f"{far.size} vertices of `{shown}`"
    if key == "posegraph":
        message = f"{which} {'lies' if far.size == 1 else 'lie'}"
        label, frame = "the positions come from this pose graph", ""
    else:
        message = f"`map_from_world` takes {which}"
        label, frame = "this transform", "in frame coordinates: "
    listed = ", ".join(
        f"`{int(ids[row])}` at ({', '.join(f'{v + 0.0:g}' for v in positions[row])})"
        for row in far[:5]
    )
    more = f" and {far.size - 5} more" if far.size > 5 else ""
    message += f" more than {MAX_COORDINATE:g} m from the origin"
    notes = [f"{frame}{listed}{more}"]
    help = "positions are in metres; check the file's units and the vertices' coordinates"
    span = value_span(config.path, "world", key)
    if span is None:
        return error("E318", message, file=display_name(config.path), notes=notes, help=help)
    return error("E318", message, span, label, notes=notes, help=help)


def _attempt(sink: Sink, read: Any) -> Any:
    try:
        return read()
    except DiagnosticError as exc:
        sink.extend(exc.diagnostics)
        return None


def _read_posegraph(config: WorldConfig, cache: CacheFolder | None) -> PoseGraph:
    from navlang.world.posegraph import read_posegraph

    if cache is None:
        return read_posegraph(config.posegraph, config.posegraph_format)
    from navlang.world.graph_cache import cached_posegraph

    return cached_posegraph(config.posegraph, config.posegraph_format, cache, read_posegraph)


def _read_map(config: WorldConfig) -> OccupancyMap:
    from navlang.world.occupancy import load_map

    assert config.map is not None
    return load_map(config.map)


def _read_rig(path: Path | None) -> Rig | None:
    try:
        from navlang.world.rig import load_rig
    except ImportError:  # the rig reader is optional; without it, rigs are not checked
        return None
    assert path is not None
    return load_rig(path)


def _frame(
    config: WorldConfig, has_map: bool, sink: Sink
) -> tuple[Any, Any, tuple[float, float, float]]:
    """Rotation part, translation and frame up vector of `map_from_world`."""
    matrix = np.array(config.map_from_world, dtype=np.float64)
    rotation, translation = matrix[:3, :3], matrix[:3, 3]
    up_world = np.array(UP_VECTORS[config.up])
    up = rotation @ up_world

    def problem(message: str, help: str) -> None:
        sink.add(frame_problem(config, message, help))

    if abs(np.linalg.det(rotation)) < 1e-12 or np.linalg.norm(up) < 1e-12:
        problem("`map_from_world` is singular", "give an invertible 4x4 transform")
        return rotation, translation, (0.0, 0.0, 1.0)
    up = up / np.linalg.norm(up)
    if has_map:
        rigid = np.allclose(rotation.T @ rotation, np.eye(3), atol=RIGID_TOLERANCE) and (
            np.linalg.det(rotation) > 0
        )
        if not rigid:
            off = float(np.abs(rotation.T @ rotation - np.eye(3)).max())
            if np.linalg.det(rotation) > 0 and off < ROUNDED_TOLERANCE:
                # A rotation typed with a few decimals, not a scaling.
                help = (
                    f"its rotation part is off a rotation by {off:.1g}, as when entries are "
                    "rounded: write them with 7 or more decimals (cos 30° = 0.8660254)"
                )
            else:
                help = "remove any scaling, shear or mirroring from the matrix"
            problem(
                "`map_from_world` must be rigid (a rotation and a translation) when a map is given",
                help,
            )
        elif not np.allclose(up, (0.0, 0.0, 1.0), atol=1e-6):
            shown = ", ".join(f"{x:g}" for x in np.round(up, 6) + 0.0)
            problem(
                f"`map_from_world` takes the up axis `{config.up}` to ({shown}), not to +z, "
                "so the pose graph does not lie in the map's plane",
                f'rotate the up axis onto +z: for `up = "{config.up}"` use '
                f"`{map_from_world_line(config.up)}`",
            )
    return rotation, translation, (float(up[0]), float(up[1]), float(up[2]))


def _landmarks(
    file: LandmarkFile, posegraph: PoseGraph, rig: Rig | None, sink: Sink
) -> dict[str, Landmark]:
    known = np.sort(posegraph.ids)

    def is_vertex(vertex: int) -> bool:
        at = int(np.searchsorted(known, vertex))
        return at < len(known) and int(known[at]) == vertex

    out: dict[str, Landmark] = {}
    for name, entry in file.entries.items():
        node = _node(entry, is_vertex, posegraph, sink)
        if rig is not None:
            _check_view(entry, rig, sink)
        if node is None:
            continue
        out[name] = Landmark(  # keyed by the normal form, spelled as in the file
            name=entry.name,
            node=node,
            line=entry.line,
            keyframe=entry.keyframe,
            label=entry.label,
            camera=entry.camera,
            bbox=entry.bbox,
            thumbnail=entry.thumbnail,
            seen_from=entry.seen_from,
        )
    return out


def _node(entry: LandmarkEntry, is_vertex: Any, posegraph: PoseGraph, sink: Sink) -> int | None:
    shown = posegraph.source.as_posix()
    if entry.node is not None:
        if not is_vertex(entry.node):
            sink.add(
                error(
                    "E335",
                    f"node `{entry.node}` of landmark `{entry.name}` is not in the pose graph",
                    entry.where("node"),
                    "no such vertex",
                    notes=[f"the pose graph is `{shown}`"],
                )
            )
            return None
        return entry.node
    if entry.keyframe is None:
        return None  # already reported by the landmark reader (E334)
    if not is_vertex(entry.keyframe):
        sink.add(
            error(
                "E335",
                f"keyframe `{entry.keyframe}` of landmark `{entry.name}` is not a pose-graph "
                "vertex",
                entry.where("keyframe"),
                "no such vertex",
                notes=[f"the pose graph is `{shown}`"],
                help="use a vertex id of the pose graph, or give the landmark's `node`",
            )
        )
        return None
    return entry.keyframe


def _check_view(entry: LandmarkEntry, rig: Rig, sink: Sink) -> None:
    camera = entry.camera if entry.camera is not None else 0
    count = len(rig.cameras)
    if camera >= count:
        if entry.camera is not None:
            sink.add(
                error(
                    "E336",
                    f"camera {camera} of landmark `{entry.name}` is not in the rig, which has "
                    f"{count} camera{'s' if count != 1 else ''}",
                    entry.where("camera"),
                    _camera_range(count),
                )
            )
        return
    if entry.bbox is None:
        return
    cam = rig.cameras[camera]
    x, y, w, h = entry.bbox
    if x < 0 or y < 0 or x + w > cam.width or y + h > cam.height:
        sink.add(
            error(
                "E337",
                f"box of landmark `{entry.name}` is outside the {cam.width} x {cam.height} "
                f"image of camera {camera}",
                entry.where("bbox"),
                f"spans x {x:g}..{x + w:g}, y {y:g}..{y + h:g}",
            )
        )


def _camera_range(count: int) -> str:
    if count == 0:
        return "the rig has no cameras"
    return "the only camera is 0" if count == 1 else f"cameras are numbered 0 to {count - 1}"


def too_many_neighbours(config: WorldConfig, vertices: int) -> Diagnostic | None:
    """W341 when `[roadmap] k` asks for more neighbours than the other vertices there are:
    the roadmap uses all of them (k is clamped), which is rarely what a large k meant."""
    k = config.roadmap.k
    # The default k is fine on a tiny test graph; only a k someone raised is worth a word.
    if k <= max(vertices - 1, RoadmapParams().k):
        return None
    from navlang.world.config import value_span

    message = (
        f"`roadmap.k` is {k} but the pose graph has {vertices} vertices, so each has at most "
        f"{max(vertices - 1, 0)} neighbours; k = {max(vertices - 1, 0)} is used"
    )
    help = "k is the number of nearest neighbours each node links to; 5 to 10 is usual"
    span = value_span(config.path, "roadmap", "k")
    if span is None:
        return warning("W341", message, file=display_name(config.path), help=help)
    return warning("W341", message, span, "more than the other vertices", help=help)
