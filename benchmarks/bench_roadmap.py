"""Roadmap build (Algorithm 1) benchmark: navlang vs the bare kd-tree and vs networkx.

    python benchmarks/bench_roadmap.py                     # n = 1e3, 1e4 (quick)
    python benchmarks/bench_roadmap.py --sizes 1e3,1e4,1e5,1e6 --repeat 3

For each size, on the same seeded random-walk world (benchmarks/worlds.py), k = 5, radius 1.5,
no map, medians of --repeat runs:
  * kd-tree: `cKDTree(points)` + the one k-NN query Algorithm 1 needs (k + 1 nearest, self
    included, within the radius), same `workers` as navlang — the floor any implementation
    pays (DECISIONS: roadmap build baseline); navlang builds its tree with other options
    (`KD_TREE_OPTIONS`), and the ratio against a baseline with those options is printed too;
  * navlang: `build_from_arrays` (pose-graph edges, the exact k-NN rule, symmetric CSR);
  * networkx, naive: Algorithm 1 as the paper writes it — an `nx.Graph` of the pose graph,
    then for each vertex one kd-tree k-NN search and the edges the graph lacks (the judged
    baseline);
  * networkx, batched (information): the same with one vectorised query up front;
    both only up to --networkx-max nodes (larger sizes are reported as skipped);
  * peak memory of the build (tracemalloc, a separate run) vs the final CSR arrays plus the
    kd-tree (its arrays as tracemalloc sees them).
Targets (issue 3): build <= 1.5x kd-tree at 1e6, >= 5x faster than networkx, memory <= 2x.
"""

from __future__ import annotations

import argparse
import gc
import sys
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_time
from worlds import BenchWorld, random_walk_world

from navlang.roadmap.build import KD_TREE_OPTIONS, build_from_arrays
from navlang.roadmap.model import Roadmap
from navlang.world.settings import RoadmapParams

K = 5
RADIUS = 1.5
PARAMS = RoadmapParams(k=K, radius=RADIUS)
TARGET_N = 1_000_000


def kdtree_baseline(world: BenchWorld, workers: int, **options: Any) -> Any:
    from scipy.spatial import cKDTree

    tree = cKDTree(world.positions, **options)
    tree.query(world.positions, k=K + 1, distance_upper_bound=RADIUS, workers=workers)
    return tree


def navlang_build(world: BenchWorld, workers: int) -> Roadmap:
    return build_from_arrays(world.ids, world.positions, world.edges, PARAMS, workers=workers)


def _networkx_pose_graph(world: BenchWorld) -> Any:
    import networkx as nx

    points = world.positions
    graph = nx.Graph()
    graph.add_nodes_from(world.ids.tolist())
    for u, v in world.edges.tolist():
        if u != v:
            graph.add_edge(u, v, weight=float(np.linalg.norm(points[u] - points[v])))
    return graph


def networkx_paper_loop(world: BenchWorld, workers: int) -> Any:
    """Algorithm 1 as the paper writes it: R <- P, a kd-tree, then for each vertex a k-NN
    search within the radius and the edges R lacks. The naive build the target is about."""
    from scipy.spatial import cKDTree

    graph = _networkx_pose_graph(world)
    points = world.positions
    tree = cKDTree(points)
    n = world.n
    for i in range(n):
        dist, near = tree.query(points[i], k=K + 1, distance_upper_bound=RADIUS)
        for d, j in zip(dist.tolist(), near.tolist(), strict=True):
            if j != i and j < n and not graph.has_edge(i, j):
                graph.add_edge(i, j, weight=d)
    return graph


def networkx_batched(world: BenchWorld, workers: int) -> Any:
    """A stronger script: one vectorised query (same workers), then the networkx loop."""
    from scipy.spatial import cKDTree

    graph = _networkx_pose_graph(world)
    points = world.positions
    dist, near = cKDTree(points).query(
        points, k=K + 1, distance_upper_bound=RADIUS, workers=workers
    )
    n = world.n
    for i, (drow, jrow) in enumerate(zip(dist.tolist(), near.tolist(), strict=True)):
        for d, j in zip(drow, jrow, strict=True):
            if j != i and j < n and not graph.has_edge(i, j):
                graph.add_edge(i, j, weight=d)
    return graph


def traced_peak(run: Callable[[], Any]) -> tuple[int, Any]:
    gc.collect()
    tracemalloc.start()
    try:
        result = run()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return peak, result


def tree_bytes(world: BenchWorld) -> int:
    """Memory the kd-tree keeps, measured the same way as the build's peak."""
    from scipy.spatial import cKDTree

    gc.collect()
    tracemalloc.start()
    try:
        tree = cKDTree(world.positions)
        kept, _ = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    del tree
    return kept


def csr_bytes(roadmap: Roadmap) -> int:
    arrays = (roadmap.indptr, roadmap.indices, roadmap.weights, roadmap.kinds)
    return sum(int(a.nbytes) for a in arrays)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1e3,1e4", help="comma-separated node counts")
    parser.add_argument("--repeat", type=int, default=3, help="runs per measurement (median)")
    parser.add_argument("--workers", type=int, default=-1, help="cKDTree workers (both sides)")
    parser.add_argument(
        "--networkx-max", type=float, default=1e6, help="largest n for the networkx baseline"
    )
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    sizes = [int(float(s)) for s in args.sizes.split(",")]

    header = (
        f"{'n':>9} {'edges':>9} {'kd-tree s':>10} {'navlang s':>10} {'ratio':>6} "
        f"{'nx naive s':>11} {'speed-up':>9} {'nx batch s':>11} {'speed-up':>9} "
        f"{'peak MB':>8} {'CSR+tree MB':>12} {'ratio':>6}"
    )
    print(f"roadmap build, k={K}, radius={RADIUS}, workers={args.workers}, median of {args.repeat}")
    print(header)
    verdicts: list[str] = []
    for n in sizes:
        world = random_walk_world(n, args.seed)
        base = median_time(lambda w=world: kdtree_baseline(w, args.workers), args.repeat)
        same = median_time(
            lambda w=world: kdtree_baseline(w, args.workers, **KD_TREE_OPTIONS), args.repeat
        )
        ours = median_time(lambda w=world: navlang_build(w, args.workers), args.repeat)
        peak, roadmap = traced_peak(lambda w=world: navlang_build(w, args.workers))
        final = csr_bytes(roadmap) + tree_bytes(world)
        nx_time = batched = None
        if n <= args.networkx_max:
            nx_repeat = args.repeat if n <= 1e5 else 1  # a minute a run at 1e6
            nx_time = median_time(lambda w=world: networkx_paper_loop(w, args.workers), nx_repeat)
            batched = median_time(lambda w=world: networkx_batched(w, args.workers), nx_repeat)
        print(
            f"{n:>9} {roadmap.edge_count:>9} {base:10.3f} {ours:10.3f} {ours / base:6.2f} "
            f"{_seconds(nx_time)} {_speed_up(nx_time, ours)} "
            f"{_seconds(batched)} {_speed_up(batched, ours)} "
            f"{peak / 1e6:8.1f} {final / 1e6:12.1f} {peak / final:6.2f}"
        )
        # The targets are stated for n = 1e6; below it fixed costs dominate, so those sizes
        # are reported, not judged.
        judged = n >= TARGET_N
        verdicts.append(
            _verdict(
                judged, f"n={n}: build <= 1.5x kd-tree", ours / base <= 1.5, f"{ours / base:.2f}x"
            )
        )
        if nx_time is not None:
            verdicts.append(
                _verdict(
                    judged,
                    f"n={n}: >= 5x faster than a naive networkx build",
                    nx_time / ours >= 5,
                    f"{nx_time / ours:.1f}x",
                )
            )
        verdicts.append(
            f"INFO n={n}: build vs the kd-tree built with navlang's options {KD_TREE_OPTIONS}: "
            f"{ours / same:.2f}x"
        )
        verdicts.append(
            _verdict(
                judged,
                f"n={n}: peak memory <= 2x CSR + kd-tree",
                peak / final <= 2,
                f"{peak / final:.2f}x",
            )
        )
        del roadmap, world
    skipped = [n for n in sizes if n > args.networkx_max]
    if skipped:
        print(
            f"networkx baseline skipped for n > {args.networkx_max:g} (minutes per run): "
            f"{', '.join(str(n) for n in skipped)}"
        )
    print("\n".join(verdicts))
    return 0


def _seconds(value: float | None) -> str:
    return f"{value:11.3f}" if value is not None else f"{'skipped':>11}"


def _speed_up(value: float | None, ours: float) -> str:
    return f"{value / ours:8.1f}x" if value is not None else f"{'-':>9}"


def _verdict(judged: bool, what: str, ok: bool, value: str) -> str:
    if not judged:
        return f"INFO {what} ({value}; the target applies at n >= {TARGET_N:.0e})"
    return f"{'PASS' if ok else 'FAIL'} {what} ({value})"


if __name__ == "__main__":
    sys.exit(main())
