"""Looking around a keypose: its panorama (built on demand, cached), the landmarks seen there as
panorama boxes, and Street View's arrows: along each road out of the keypose, the nearest
keypose with images, at the yaw it lies in the panorama."""

from __future__ import annotations

import math
import threading
from collections import OrderedDict
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from navlang.diagnostics import DiagnosticError
from navlang.pano import show
from navlang.pano.images import SUFFIXES, encode
from navlang.pano.keyframe import open_keyframe
from navlang.roadmap.model import Roadmap
from navlang.studio.mapdata import plane_nodes, plane_of
from navlang.world.model import Landmark, World
from navlang.world.posegraph import forward_axes
from navlang.world.settings import WorldConfig

PANORAMA_WIDTH = 2048
MASK_WIDTH = 512  # the landmark boxes are found on a panorama this wide: 0.2° a column
REACH = 30.0  # metres along the roadmap to look for the next keypose with images
AIM = 1.5  # metres along the road at which an arrow's direction is taken
Box = tuple[float, float, float, float]


def keyframes_with_images(config: WorldConfig) -> set[int]:
    """Keyframes that have images on disk: `keyframes/<id>/` for a rig, `keyframes/<id>.png`
    for panoramas (images of other keyposes may be rendered later, so this is read anew)."""
    folder = config.keyframes
    if folder is None or not folder.is_dir():
        return set()
    found: set[int] = set()
    for entry in folder.iterdir():
        stem, suffix = (entry.stem, entry.suffix.lower()) if entry.is_file() else (entry.name, "")
        if config.keyframes_are_panoramas != entry.is_file():
            continue
        if entry.is_file() and suffix not in SUFFIXES:
            continue
        try:
            found.add(int(stem))
        except ValueError:
            continue
    return found


class Panoramas:
    """Encoded panoramas by keyframe, the last few kept: building one takes a few hundred ms
    and looking around asks for the same one again and again."""

    def __init__(self, keep: int = 8) -> None:
        self._keep = keep
        self._items: OrderedDict[int, bytes] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, config: WorldConfig, keyframe: int) -> bytes:
        """JPEG bytes; raises DiagnosticError for missing or broken images."""
        with self._lock:
            if keyframe in self._items:
                self._items.move_to_end(keyframe)
                return self._items[keyframe]
        image = encode(open_keyframe(config, keyframe).build(PANORAMA_WIDTH), Path("p.jpg"))
        with self._lock:
            self._items[keyframe] = image
            while len(self._items) > self._keep:
                self._items.popitem(last=False)
        return image

    def forget(self) -> None:
        with self._lock:
            self._items.clear()


def heading(world: World, roadmap: Roadmap, node: int) -> float:
    """The direction camera 0 looks in at the keypose, in the picture plane (radians,
    counter-clockwise from the plane's right, as `plane_nodes`): the keypose's own x axis
    (`PoseGraph.orientations`, in frame coordinates; camera 0 looks along it) projected into
    the plane of `world.up`. Only when the pose graph has no orientations, or the x axis is
    along up, is it guessed as the direction the robot drove on to the next pose-graph vertex
    (from the previous one at the end)."""
    ids = world.posegraph.ids
    rows = np.flatnonzero(ids == node)
    if rows.size == 0:
        return 0.0
    row = int(rows[0])
    orientations = world.posegraph.orientations
    if orientations is not None:
        forward = forward_axes(orientations[row])
        du, dv = plane_of(world).project(forward)[0]
        if math.hypot(du, dv) > 1e-9:
            return math.atan2(dv, du)
    points = plane_nodes(roadmap, world.up)
    for a, b in ((row, row + 1), (row - 1, row)):
        if a < 0 or b >= len(ids) or not (roadmap.has_node(ids[a]) and roadmap.has_node(ids[b])):
            continue
        du, dv = points[roadmap.index(int(ids[b]))] - points[roadmap.index(int(ids[a]))]
        if math.hypot(du, dv) > 1e-9:
            return math.atan2(dv, du)
    return 0.0


def yaw_towards(heading_angle: float, du: float, dv: float) -> float:
    """Degrees to the right of camera 0's axis (the panorama's yaw) of a plane direction."""
    yaw = math.degrees(heading_angle - math.atan2(dv, du))
    return (yaw + 180.0) % 360.0 - 180.0


@lru_cache(maxsize=4)
def _graph(roadmap: Roadmap) -> Any:
    from scipy.sparse import csr_matrix

    n = roadmap.node_count
    # A private matrix: the compiler blocks edges of the roadmap's own one in place.
    return csr_matrix((roadmap.weights, roadmap.indices, roadmap.indptr), shape=(n, n))


def neighbours(
    world: World, roadmap: Roadmap, node: int, with_images: set[int]
) -> list[dict[str, Any]]:
    """One arrow per road out of `node`: the nearest keypose with images reached through that
    first edge, within REACH metres along the roadmap."""
    from scipy.sparse.csgraph import dijkstra

    if not roadmap.has_node(node):
        return []
    source = roadmap.index(node)
    distances, previous = dijkstra(
        _graph(roadmap), indices=source, limit=REACH, return_predecessors=True
    )
    hops = _first_hops(distances, previous, source)
    wanted = np.fromiter(with_images, dtype=np.int64, count=len(with_images))
    targets = np.flatnonzero(np.isin(roadmap.ids, wanted))
    targets = targets[(hops[targets] >= 0) & (targets != source)]
    # The nearest target of each first hop: sorted by (hop, distance), the first of each hop.
    order = targets[np.lexsort((distances[targets], hops[targets]))]
    first = np.ones(order.shape[0], dtype=bool)
    first[1:] = hops[order[1:]] != hops[order[:-1]]
    best = [(float(distances[t]), int(t)) for t in order[first]]
    points = plane_nodes(roadmap, world.up)
    facing = heading(world, roadmap, node)
    arrows = []
    for distance, target in sorted(best):
        aim = _aim_point(previous, distances, source, target)
        du, dv = points[aim] - points[source]
        arrows.append(
            {
                "node": int(roadmap.ids[target]),
                "distance": round(distance, 2),
                "yaw": round(yaw_towards(facing, float(du), float(dv)), 2),
            }
        )
    return arrows


def _route(previous: npt.NDArray[np.int32], source: int, target: int) -> list[int]:
    """Node indices from the one after `source` to `target`."""
    route = [target]
    while previous[route[-1]] != source:
        route.append(int(previous[route[-1]]))
    return route[::-1]


def _first_hops(
    distances: npt.NDArray[np.float64], previous: npt.NDArray[np.int32], source: int
) -> npt.NDArray[np.int64]:
    """The first node after `source` on the shortest route to each reached node (-1 where
    none): nearest first, every node takes its predecessor's, which is already known, so the
    whole search area costs one pass however many keyposes have images."""
    hops = np.full(distances.shape[0], -1, dtype=np.int64)
    reached = np.flatnonzero(np.isfinite(distances))
    for index in reached[np.argsort(distances[reached], kind="stable")].tolist():
        if index == source:
            continue
        before = int(previous[index])
        if before == source:
            hops[index] = index
        elif hops[before] >= 0:
            hops[index] = hops[before]
        else:  # a zero-length edge: the predecessor is as far and may come later in the order
            hops[index] = _route(previous, source, index)[0]
    return hops


def _aim_point(
    previous: npt.NDArray[np.int32], distances: npt.NDArray[np.float64], source: int, target: int
) -> int:
    """The first node of the route at least AIM metres out (the road's direction, not the
    jitter of its first short edge)."""
    for index in _route(previous, source, target):
        if distances[index] >= AIM:
            return index
    return target


def sightings(mark: Landmark, keyframe: int) -> list[tuple[int | None, Box]]:
    """(camera, bbox) of each time `mark` is seen in `keyframe`: the crop it was declared
    from, and the `seen_from` places `landmark find --save` wrote."""
    found: list[tuple[int | None, Box]] = []
    if mark.keyframe == keyframe and mark.bbox is not None:
        found.append((mark.camera, mark.bbox))
    for seen in mark.seen_from:
        if seen.keyframe == keyframe:
            found.append((seen.camera, seen.bbox))
    return found


def seen_landmarks(config: WorldConfig, world: World, keyframe: int) -> list[dict[str, Any]]:
    """Landmarks seen in this keyframe, each with its panorama boxes [u0, v0, u1, v1]
    (u0 > u1 when one wraps across the seam), found as `landmark show` highlights them."""
    seen = [(m, sightings(m, keyframe)) for m in world.landmarks.values()]
    seen = [(m, places) for m, places in seen if places]
    if not seen:
        return []
    try:
        opened = open_keyframe(config, keyframe)
    except DiagnosticError:
        return []
    out = []
    for mark, places in seen:
        masks = [_mask(opened.rig, opened.panorama, camera, bbox) for camera, bbox in places]
        found = [mask_box(mask) for mask in masks if mask is not None]
        boxes = [box for box in found if box is not None]
        if boxes:
            out.append({"name": mark.name, "label": mark.label, "box": boxes[0], "boxes": boxes})
    return out


def _mask(rig: Any, panorama: Any, camera: int | None, bbox: Box) -> npt.NDArray[np.bool_] | None:
    if panorama is not None:
        return show.panorama_region(bbox, panorama.shape[:2], MASK_WIDTH)
    if rig is None or camera is None or not 0 <= camera < len(rig.cameras):
        return None
    return show.camera_region(rig, camera, bbox, MASK_WIDTH)


def mask_box(mask: npt.NDArray[np.bool_]) -> list[float] | None:
    """The panorama box around one region, read circularly from an empty column, so a region
    across the seam gets u0 > u1."""
    height, width = mask.shape
    rows = np.flatnonzero(mask.any(axis=1))
    columns = mask.any(axis=0)
    if rows.size == 0:
        return None
    v0, v1 = rows[0] / height, (rows[-1] + 1) / height
    if columns.all():
        return [0.0, float(v0), 1.0, float(v1)]
    # Rotated so that column 0 is empty, the region lies in one piece between the ends.
    shift = int(np.flatnonzero(~columns)[0])
    rolled = np.roll(columns, -shift)
    filled = np.flatnonzero(rolled)
    start, end = (int(filled[0]) + shift) % width, (int(filled[-1]) + shift + 1) % width
    return [start / width, float(v0), (end or width) / width, float(v1)]
