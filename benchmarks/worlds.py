"""Seeded benchmark worlds: a robot's random-walk keypose trajectory through a building.

The building has floors of FLOOR_SIZE x FLOOR_SIZE metres, 3 m apart (so the 1.5 m roadmap
radius never links floors); each floor holds up to KEYPOSES_PER_FLOOR keyposes, so the density
(about 10 keyposes per m², 0.24-0.36 m apart along the path) is the same at every size and n only
changes the number of floors. The robot walks each floor with a smoothly turning heading,
bouncing off the outer walls, then takes the lift to the next floor (one long pose-graph
edge). Loop closures: about one keypose in 20 gets an edge to a spatially close keypose at
least 30 steps away on the path, as a SLAM back end finds them.

Reused by the roadmap, compile and whole-pipeline benchmarks; `write_world` writes the world
as files (g2o pose graph, landmarks, `world.toml`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

FLOOR_SIZE = 100.0
FLOOR_HEIGHT = 3.0
KEYPOSES_PER_FLOOR = 100_000
STEP = 0.3
TURN_SIGMA = 0.25
LOOP_CLOSURE_EVERY = 20
LOOP_CLOSURE_MIN_GAP = 30


@dataclass(frozen=True)
class BenchWorld:
    """`ids` (n,), `positions` (n, 3), `edges` (m, 2) vertex-id pairs (chain + closures)."""

    seed: int
    ids: npt.NDArray[np.int64]
    positions: npt.NDArray[np.float64]
    edges: npt.NDArray[np.int64]

    @property
    def n(self) -> int:
        return int(self.ids.shape[0])


def _reflect(x: npt.NDArray[np.float64], size: float) -> npt.NDArray[np.float64]:
    """Fold an unbounded walk into [0, size] as if it bounced off the walls."""
    folded = np.mod(x, 2.0 * size)
    return np.where(folded > size, 2.0 * size - folded, folded)


def random_walk_world(n: int, seed: int = 0) -> BenchWorld:
    rng = np.random.default_rng(seed)
    heading = np.cumsum(rng.normal(0.0, TURN_SIGMA, n))
    step = STEP * rng.uniform(0.8, 1.2, n)
    floors = np.arange(n) // KEYPOSES_PER_FLOOR
    start = rng.uniform(0.0, FLOOR_SIZE, (int(floors[-1]) + 1 if n else 0, 2))
    x = np.cumsum(step * np.cos(heading))
    y = np.cumsum(step * np.sin(heading))
    positions = np.empty((n, 3), dtype=np.float64)
    if n:
        # Each floor's walk starts at its own random point.
        first = np.searchsorted(floors, floors)
        positions[:, 0] = _reflect(x - x[first] + start[floors, 0], FLOOR_SIZE)
        positions[:, 1] = _reflect(y - y[first] + start[floors, 1], FLOOR_SIZE)
        positions[:, 2] = floors * FLOOR_HEIGHT
    ids = np.arange(n, dtype=np.int64)
    chain = np.stack([ids[:-1], ids[1:]], axis=1)
    edges = np.concatenate([chain, _loop_closures(positions, rng)])
    return BenchWorld(seed, ids, positions, edges)


def _loop_closures(
    positions: npt.NDArray[np.float64], rng: np.random.Generator
) -> npt.NDArray[np.int64]:
    from scipy.spatial import cKDTree

    n = positions.shape[0]
    if n < LOOP_CLOSURE_MIN_GAP + 2:
        return np.zeros((0, 2), dtype=np.int64)
    chosen = np.sort(rng.choice(n, size=max(1, n // LOOP_CLOSURE_EVERY), replace=False))
    _, near = cKDTree(positions).query(positions[chosen], k=16, distance_upper_bound=1.0)
    far_enough = (near < n) & (np.abs(near - chosen[:, None]) >= LOOP_CLOSURE_MIN_GAP)
    has = far_enough.any(axis=1)
    partner = near[np.arange(chosen.shape[0]), np.argmax(far_enough, axis=1)]
    return np.stack([chosen[has], partner[has]], axis=1).astype(np.int64)


def spread_nodes(world: BenchWorld, count: int, seed: int = 0) -> npt.NDArray[np.int64]:
    """`count` distinct node ids spread evenly over the world (far-apart landmarks for
    search benchmarks): the nodes nearest to a farthest-point sample of the keyposes."""
    rng = np.random.default_rng(seed)
    pool = world.positions[rng.choice(world.n, size=min(world.n, 20_000), replace=False)]
    picked = [int(rng.integers(pool.shape[0]))]
    gap = np.linalg.norm(pool - pool[picked[0]], axis=1)
    while len(picked) < min(count, pool.shape[0]):
        nxt = int(np.argmax(gap))
        picked.append(nxt)
        gap = np.minimum(gap, np.linalg.norm(pool - pool[nxt], axis=1))
    from scipy.spatial import cKDTree

    _, nodes = cKDTree(world.positions).query(pool[picked], k=1)
    return world.ids[np.unique(nodes)]


def write_world(folder: Path, world: BenchWorld, landmarks: int = 10) -> Path:
    """Write the world as `posegraph.g2o` (VERTEX_SE3:QUAT, EDGE_SE3:QUAT with identity
    information), `landmarks.yaml` (`lm0`, `lm1`, ... on spread nodes) and `world.toml`;
    returns the `world.toml` path."""
    folder.mkdir(parents=True, exist_ok=True)
    p = world.positions
    vertex = np.column_stack([world.ids, p, np.zeros((world.n, 3)), np.ones(world.n)])
    a = np.searchsorted(world.ids, world.edges[:, 0])
    b = np.searchsorted(world.ids, world.edges[:, 1])
    info = np.zeros(21)
    info[[0, 6, 11, 15, 18, 20]] = 1.0  # upper triangle of the 6x6 identity
    edge = np.column_stack(
        [
            world.edges,
            p[b] - p[a],
            np.zeros((a.shape[0], 3)),
            np.ones(a.shape[0]),
            np.tile(info, (a.shape[0], 1)),
        ]
    )
    with (folder / "posegraph.g2o").open("w", encoding="utf-8", newline="\n") as out:
        np.savetxt(out, vertex, fmt=["VERTEX_SE3:QUAT %d"] + ["%.6f"] * 7)
        np.savetxt(out, edge, fmt=["EDGE_SE3:QUAT %d", "%d"] + ["%.6f"] * 7 + ["%g"] * 21)
    nodes = spread_nodes(world, landmarks, world.seed)
    lines = ["landmarks:"] + [f"  lm{i}:\n    node: {int(v)}" for i, v in enumerate(nodes)]
    (folder / "landmarks.yaml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (folder / "world.toml").write_text(
        '[world]\nposegraph = "posegraph.g2o"\nlandmarks = "landmarks.yaml"\n'
        "\n[roadmap]\nk = 5\nradius = 1.5\n",
        encoding="utf-8",
    )
    return folder / "world.toml"
