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
# And by less than this: a robot that turns round at a dead end or a goal has no left or right
# there to name, and on explored maps such turn-arounds outnumber the corners.
MAX_TURN = 135.0
REACH = 0.5
STEPS_EITHER_SIDE = 1.5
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
    roadmap: Roadmap,
    up: Sequence[float],
    min_turn: float = MIN_TURN,
    reach: float = REACH,
    max_turn: float = MAX_TURN,
) -> list[Place]:
    """Nodes of the driven path where it turns by more than `min_turn` and less than
    `max_turn` degrees in the plane perpendicular to `up`, measured `reach` metres (at least a
    step and a half) either side; of corners closer than that to each other only the sharpest
    is kept. In node id order. The path is the vertices in id
    order (the order of recording, for TUM and KITTI files and most g2o files) where a
    pose-graph edge joins consecutive ones, so a turn is left or right as the robot drove it;
    the other pose-graph edges are loop closures, which join places, not steps of the drive."""
    chain = _Chain(roadmap)
    # Keyposes metres apart (a car park's, 4 m) spread a corner over several of them, each
    # turning less than `min_turn`: look at least a step and a half either side.
    reach = max(reach, STEPS_EITHER_SIDE * chain.typical_step())
    axis = np.asarray(up, dtype=np.float64)
    found: list[tuple[float, int]] = []
    # Near a turn-round the chords either side also turn, by about 90°: not corners either.
    turned_round: list[npt.NDArray[np.float64]] = []
    for k in np.flatnonzero(chain.inner).tolist():
        here = chain.positions[k]
        incoming = _flat(here - chain.walk(k, -1, reach), axis)
        outgoing = _flat(chain.walk(k, 1, reach) - here, axis)
        if incoming is None or outgoing is None:
            continue
        cross = float(np.dot(np.cross(incoming, outgoing), axis))
        turn = math.degrees(math.atan2(cross, float(np.dot(incoming, outgoing))))
        if abs(turn) >= max_turn:
            turned_round.append(here)
        elif abs(turn) > min_turn:
            found.append((turn, int(chain.order[k])))
    kept: list[tuple[float, int]] = []
    # Sharpest first, ties by node id, so the choice does not depend on the file's order.
    for turn, index in sorted(found, key=lambda f: (-abs(f[0]), int(roadmap.ids[f[1]]))):
        here = roadmap.positions[index]
        others = [roadmap.positions[k] for _, k in kept] + turned_round
        if all(np.linalg.norm(other - here) >= reach for other in others):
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
    """The driven path: the roadmap's nodes in vertex id order, `linked[k]` where a pose-graph
    edge joins the k-th and the next of them. An edge from the last to the first makes the
    drive a loop that ends where it began (`linked[-1]`)."""

    def __init__(self, roadmap: Roadmap) -> None:
        self.order = np.argsort(roadmap.ids, kind="stable")
        self.positions = roadmap.positions[self.order]
        driven = roadmap.kinds == POSE_GRAPH
        n = self.size = roadmap.node_count
        rank = np.empty(n, dtype=np.int64)
        rank[self.order] = np.arange(n)
        a, b = rank[roadmap.rows[driven]], rank[roadmap.indices[driven]]
        low, gap = np.minimum(a, b), np.abs(a - b)
        self.linked = np.zeros(n, dtype=bool)
        self.linked[low[gap == 1]] = True
        self.linked[-1:] = n > 2 and bool(np.any(gap == n - 1))
        # Nodes with a step of the drive on both sides.
        self.inner = self.linked & np.roll(self.linked, 1)

    def typical_step(self) -> float:
        """The median length of the drive's steps (0 when it has none)."""
        steps = np.linalg.norm(np.roll(self.positions, -1, axis=0) - self.positions, axis=1)
        return float(np.median(steps[self.linked])) if self.linked.any() else 0.0

    def walk(self, start: int, step: int, reach: float) -> npt.NDArray[np.float64]:
        """The position `reach` metres (or the end of the chain) from the `start`-th node along
        the driven path, backwards (`step` -1) or forwards (1)."""
        current, travelled = start, 0.0
        for _ in range(min(MAX_STEPS, self.size - 1)):
            if (
                travelled >= reach
                or not self.linked[(current if step > 0 else current - 1) % self.size]
            ):
                break
            following = (current + step) % self.size
            travelled += float(np.linalg.norm(self.positions[following] - self.positions[current]))
            current = following
        return self.positions[current]
