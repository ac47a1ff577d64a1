"""`visit` benchmark: the best order of 12 landmarks on a large world, against its baselines.

    python benchmarks/bench_visit.py                   # n = 1e5, 12 names (the issue's size)
    python benchmarks/bench_visit.py --size 2e4 --repeat 1

On a seeded random-walk world (benchmarks/worlds.py; landmarks spread evenly, so every leg is
long), with the roadmap built once, `start at lm0; visit lm1, ..., lm12` is compiled by
navlang's `execute` (median of --repeat) and compared, in the same run, with
  * the least work any exact order needs: one full scipy single-source Dijkstra per listed
    landmark plus one from the start (13 runs), the lengths all 66 pairs share;
  * the naive way: one scipy point-to-point search per ordered pair and per first leg (12 +
    132 runs, each a full single-source run without an early exit).
Target: the visit takes <= 2 s at n = 1e5 with 12 names. Prints a table (milliseconds, the
baselines' time over navlang's) and PASS/FAIL; exit 1 when the target fails.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_compile import PARAMS, graph_of, in_memory_world
from timing import median_time
from worlds import random_walk_world, spread_nodes

from navlang.compile.execute import execute
from navlang.roadmap.build import build_from_arrays

TARGET_SECONDS = 2.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=float, default=1e5, help="roadmap nodes (default 1e5)")
    parser.add_argument("--names", type=int, default=12, help="landmarks to visit (max 12)")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs (median)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    from scipy.sparse.csgraph import dijkstra

    bench = random_walk_world(int(args.size), args.seed)
    roadmap = build_from_arrays(bench.ids, bench.positions, bench.edges, PARAMS, None)
    nodes = spread_nodes(bench, args.names + 1, args.seed).tolist()
    landmarks = {f"lm{i}": int(v) for i, v in enumerate(nodes)}
    world = in_memory_world(landmarks)
    listed = ", ".join(f"lm{i}" for i in range(1, len(nodes)))
    graph = graph_of(f"start at lm0\nvisit {listed}\n", "visit.nav")
    indices = [roadmap.index(v) for v in nodes]

    def ours() -> None:
        result = execute(graph, world, roadmap)
        assert result.path is not None, [d.message for d in result.diagnostics]

    def shared() -> None:
        dijkstra(roadmap.csgraph, directed=True, indices=indices)

    def naive() -> None:
        for a in indices:
            for b in indices[1:]:
                if a != b:
                    dijkstra(roadmap.csgraph, directed=True, indices=a)

    ours()  # warm-up: imports and the roadmap's search matrix
    mine = median_time(ours, args.repeat)
    base = median_time(shared, args.repeat)
    slow = median_time(naive, 1)
    names = len(nodes) - 1
    print(
        f"visit of {names} names on n = {roadmap.node_count} nodes, "
        f"{roadmap.indices.shape[0] // 2} edges (seed {args.seed}, median of {args.repeat})"
    )
    print(f"{'':<52} {'ms':>10} {'ratio':>8}")
    print(f"{'navlang execute (visit)':<52} {mine * 1e3:>10.1f} {1.0:>7.2f}x")
    print(f"{f'{names + 1} shared single-source runs (scipy)':<52} {base * 1e3:>10.1f} ", end="")
    print(f"{base / mine:>7.2f}x")
    pairs = names * names
    print(f"{f'{pairs} point-to-point runs, unshared (scipy)':<52} {slow * 1e3:>10.1f} ", end="")
    print(f"{slow / mine:>7.2f}x")
    ok = mine <= TARGET_SECONDS
    print(f"target: visit <= {TARGET_SECONDS:g} s: {mine:.2f} s {'PASS' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
