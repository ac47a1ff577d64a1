"""Finding node ids without reading the pose graph: the nodes nearest a point
(`navlang roadmap --near`) and the corners of the driven path (`navlang roadmap --corners`),
the natural places for `left at` / `right at`."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from navlang.roadmap.components import components
from navlang.roadmap.model import POSE_GRAPH, Roadmap
from navlang.world.nearest import nearest

# A corner turns by more than this (degrees), measured between the driven directions REACH
# metres before and after the node: closely spaced keyposes (a camera at 30 Hz) jitter by
# more than 45° from one pose to the next, a path a robot can follow does not.
MIN_TURN = 45.0
REACH = 0.5
# Walking the driven path farther than this many poses from a node is never needed.
MAX_STEPS = 10_000


@dataclass(frozen=True)
class Place:
    """One listed node: vertex id, frame position, roadmap degree and component; `distance`
    (metres) for `--near`, `turn` (degrees, positive = left) for `--corners`."""

    node: int
    position: tuple[float, float, float]
    degree: int
    component: int
    distance: float | None = None
    turn: float | None = None


def near(roadmap: Roadmap, point: Sequence[float], count: int) -> list[Place]:
    """The `count` nodes nearest `point`, nearest first (see `navlang.world.nearest`)."""
    found = nearest(roadmap.ids, roadmap.positions, point, count)
    labels, _ = components(roadmap)
    return [
        _place(roadmap, labels, roadmap.index(node), distance=distance) for node, distance in found
    ]


def corners(
    roadmap: Roadmap, up: Sequence[float], min_turn: float = MIN_TURN, reach: float = REACH
) -> list[Place]:
    """Nodes on the driven path (exactly two pose-graph edges) where it turns by more than
    `min_turn` degrees in the plane perpendicular to `up`; of corners closer than `reach`
    to each other only the sharpest is kept. In node id order. The path is taken as driven
    in the order of the vertex ids (the order of recording, for TUM and KITTI files and most
    g2o files), so a turn is left or right as the robot drove it."""
    chain = _Chain(roadmap)
    axis = np.asarray(up, dtype=np.float64)
    found: list[tuple[float, int]] = []
    for index in np.flatnonzero(chain.count == 2).tolist():
        before, after = sorted(chain.neighbours(index).tolist(), key=lambda i: roadmap.ids[i])
        here = roadmap.positions[index]
        incoming = _flat(here - chain.walk(index, before, reach), axis)
        outgoing = _flat(chain.walk(index, after, reach) - here, axis)
        if incoming is None or outgoing is None:
            continue
        cross = float(np.dot(np.cross(incoming, outgoing), axis))
        turn = math.degrees(math.atan2(cross, float(np.dot(incoming, outgoing))))
        if abs(turn) > min_turn:
            found.append((turn, index))
    kept: list[tuple[float, int]] = []
    # Sharpest first, ties by node id, so the choice does not depend on the file's order.
    for turn, index in sorted(found, key=lambda f: (-abs(f[0]), int(roadmap.ids[f[1]]))):
        here = roadmap.positions[index]
        if all(np.linalg.norm(roadmap.positions[k] - here) >= reach for _, k in kept):
            kept.append((turn, index))
    labels, _ = components(roadmap)
    places = [_place(roadmap, labels, index, turn=turn) for turn, index in kept]
    return sorted(places, key=lambda p: p.node)


def _place(
    roadmap: Roadmap,
    labels: npt.NDArray[np.int64],
    index: int,
    *,
    distance: float | None = None,
    turn: float | None = None,
) -> Place:
    x, y, z = (float(v) for v in roadmap.positions[index])
    degree = int(roadmap.indptr[index + 1] - roadmap.indptr[index])
    node = int(roadmap.ids[index])
    return Place(node, (x, y, z), degree, int(labels[index]), distance, turn)


def _flat(
    v: npt.NDArray[np.float64], up: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64] | None:
    """`v` in the plane perpendicular to `up`, or None when it has no direction there."""
    flat = v - float(np.dot(v, up)) * up
    return flat if float(np.linalg.norm(flat)) > 1e-9 else None


class _Chain:
    """The roadmap's pose-graph edges alone: the path the robot drove."""

    def __init__(self, roadmap: Roadmap) -> None:
        self.positions = roadmap.positions
        driven = roadmap.kinds == POSE_GRAPH
        self.targets = roadmap.indices[driven]
        self.count = np.bincount(roadmap.rows[driven], minlength=roadmap.node_count)
        self.starts = np.concatenate(([0], np.cumsum(self.count)))

    def neighbours(self, index: int) -> npt.NDArray[np.int64]:
        return self.targets[self.starts[index] : self.starts[index + 1]]

    def walk(self, start: int, first: int, reach: float) -> npt.NDArray[np.float64]:
        """The position `reach` metres (or the end of the chain) from `start` along the driven
        path that leaves it towards `first`."""
        previous, current = start, first
        travelled = float(np.linalg.norm(self.positions[first] - self.positions[start]))
        for _ in range(MAX_STEPS):
            if travelled >= reach or self.count[current] != 2:
                break
            a, b = self.neighbours(current).tolist()
            previous, current = current, (b if a == previous else a)
            if current == start:
                break  # a closed loop shorter than reach
            travelled += float(np.linalg.norm(self.positions[current] - self.positions[previous]))
        return self.positions[current]
