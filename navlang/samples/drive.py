"""The simulated robot drive: keyposes along a plan's legs, odometry and loop-closure edges
with seeded Gaussian noise, written as a g2o SE2 pose graph.

Each edge's information matrix is the inverse of the covariance its noise was drawn from, so
the file is honest about its own uncertainty. Vertex estimates are the true poses plus small
noise, as an optimised SLAM graph would give.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from navlang.samples.plan import FloorPlan

ODOMETRY_SIGMA = (0.02, 0.02, 0.01)  # metres, metres, radians per edge
CLOSURE_SIGMA = (0.05, 0.05, 0.02)
ESTIMATE_SIGMA = (0.02, 0.02, 0.005)
# Loop closures closer than this many keyposes (at both ends) to a kept one are redundant.
CLOSURE_SPACING = 5

Poses = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Edge:
    """`measurement` is pose j in the frame of pose i (dx, dy, dtheta)."""

    i: int
    j: int
    measurement: tuple[float, float, float]
    information: tuple[float, float, float]  # diagonal


@dataclass(frozen=True)
class Drive:
    truth: Poses  # (n, 3) x, y, theta
    estimate: Poses
    edges: tuple[Edge, ...]


def keyposes(plan: FloorPlan) -> Poses:
    """True poses: the start, then each leg's evenly spaced points; a keypose faces the way
    the robot drove to reach it (the first one faces along the first leg)."""
    x, y = plan.start
    first = plan.legs[0]
    points = [(x, y, float(np.arctan2(first.y - y, first.x - x)))]
    for leg in plan.legs:
        heading = float(np.arctan2(leg.y - y, leg.x - x))
        for step in range(1, leg.segments + 1):
            f = step / leg.segments
            points.append((x + (leg.x - x) * f, y + (leg.y - y) * f, heading))
        x, y = leg.x, leg.y
    return np.array(points, dtype=np.float64)


def loop_closures(truth: Poses, radius: float, min_gap: int) -> list[tuple[int, int]]:
    """Place recognition: pairs at most `radius` apart and at least `min_gap` keyposes apart
    in the drive, nearest first, thinned so no two closures link the same two stretches."""
    xy = truth[:, :2]
    distance = np.linalg.norm(xy[:, None, :] - xy[None, :, :], axis=2)
    i, j = np.nonzero(np.triu(distance <= radius, k=min_gap))
    order = np.lexsort((j, i, distance[i, j]))
    kept: list[tuple[int, int]] = []
    for a, b in zip(i[order].tolist(), j[order].tolist(), strict=True):
        if all(abs(a - p) >= CLOSURE_SPACING or abs(b - q) >= CLOSURE_SPACING for p, q in kept):
            kept.append((a, b))
    return sorted(kept)


def _wrap(angle: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    return np.asarray((angle + np.pi) % (2 * np.pi) - np.pi, dtype=np.float64)


def relative(truth: Poses, i: int, j: int) -> npt.NDArray[np.float64]:
    """Pose j expressed in the frame of pose i."""
    c, s = np.cos(truth[i, 2]), np.sin(truth[i, 2])
    dx, dy = truth[j, :2] - truth[i, :2]
    return np.array([c * dx + s * dy, -s * dx + c * dy, _wrap(truth[j, 2] - truth[i, 2])])


def drive(plan: FloorPlan, rng: np.random.Generator) -> Drive:
    truth = keyposes(plan)
    n = truth.shape[0]
    pairs = [(k, k + 1, ODOMETRY_SIGMA) for k in range(n - 1)]
    closures = loop_closures(truth, plan.closure_radius, plan.loop_closures_min_gap)
    pairs += [(a, b, CLOSURE_SIGMA) for a, b in closures]
    edges = []
    for a, b, sigma in pairs:
        noisy = relative(truth, a, b) + rng.normal(0.0, sigma)
        noisy[2] = _wrap(noisy[2])
        dx, dy, dt = (float(v) for v in noisy)
        ixx, iyy, itt = (1.0 / s**2 for s in sigma)
        edges.append(Edge(a, b, (dx, dy, dt), (ixx, iyy, itt)))
    estimate = truth + rng.normal(0.0, ESTIMATE_SIGMA, size=truth.shape)
    estimate[:, 2] = _wrap(estimate[:, 2])
    return Drive(truth=truth, estimate=estimate, edges=tuple(edges))


def g2o_text(result: Drive) -> str:
    """`VERTEX_SE2 id x y theta` and `EDGE_SE2 i j dx dy dtheta` + the upper triangle of the
    3×3 information matrix, 6 decimals."""
    lines = [
        f"VERTEX_SE2 {k} {x:.6f} {y:.6f} {t:.6f}"
        for k, (x, y, t) in enumerate(result.estimate.tolist())
    ]
    for e in result.edges:
        dx, dy, dt = e.measurement
        ixx, iyy, itt = e.information
        lines.append(
            f"EDGE_SE2 {e.i} {e.j} {dx:.6f} {dy:.6f} {dt:.6f} "
            f"{ixx:.6f} 0.000000 0.000000 {iyy:.6f} 0.000000 {itt:.6f}"
        )
    return "\n".join(lines) + "\n"
