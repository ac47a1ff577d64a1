"""Pose-graph load speed: navlang's g2o reader vs `numpy.loadtxt` on the same file.

The baseline is what a hand-written loader would do at best: `numpy.loadtxt` over the
vertex block and over the edge block of the same file (the tag column skipped with
`usecols`), numbers only, no checks. navlang must stay within 2x of it (issue 3), while also
classifying lines, checking ids, quaternions and information matrices.

    python benchmarks/bench_load.py [--sizes 1000 1000000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import median_time
from worlds import random_walk_world, write_world

from navlang.world.posegraph import read_posegraph

LIMIT = 2.0


def write_se2(path: Path, n: int, seed: int) -> None:
    """A 2-D variant of the benchmark world: VERTEX_SE2 / EDGE_SE2 lines."""
    world = random_walk_world(n, seed)
    p = world.positions
    heading = np.zeros(world.n)
    vertex = np.column_stack([world.ids, p[:, 0], p[:, 1], heading])
    d = p[world.edges[:, 1]] - p[world.edges[:, 0]]
    info = np.tile([500.0, 0.0, 0.0, 500.0, 0.0, 5000.0], (len(d), 1))
    edge = np.column_stack([world.edges, d[:, 0], d[:, 1], np.zeros(len(d)), info])
    with path.open("w", encoding="utf-8", newline="\n") as out:
        np.savetxt(out, vertex, fmt=["VERTEX_SE2 %d"] + ["%.6f"] * 3)
        np.savetxt(out, edge, fmt=["EDGE_SE2 %d", "%d"] + ["%.6f"] * 3 + ["%g"] * 6)


def baseline(path: Path, vertex_columns: int, edge_columns: int) -> None:
    with path.open("rb") as f:
        lines = f.read().splitlines()
    split = next(i for i, line in enumerate(lines) if line.startswith(b"EDGE"))
    for block, columns in ((lines[:split], vertex_columns), (lines[split:], edge_columns)):
        np.loadtxt((line.decode("ascii") for line in block), usecols=range(1, columns + 1), ndmin=2)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1_000_000])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for n in args.sizes:
            se2 = folder / f"se2-{n}.g2o"
            write_se2(se2, n, seed=1)
            se3 = write_world(folder / f"se3-{n}", random_walk_world(n, seed=1)).parent
            se3 = se3 / "posegraph.g2o"
            for kind, path, columns in (("SE2", se2, (4, 11)), ("SE3:QUAT", se3, (8, 30))):
                ours = median_time(lambda p=path: read_posegraph(p), args.repeat)
                base = median_time(lambda p=path, c=columns: baseline(p, *c), args.repeat)
                size = path.stat().st_size / 1e6
                rows.append((n, kind, size, ours, base, ours / base))
    print(f"{'n':>9} {'tags':>9} {'MB':>7} {'navlang s':>10} {'loadtxt s':>10} {'ratio':>6}")
    failed = False
    for n, kind, size, ours, base, ratio in rows:
        verdict = "PASS" if ratio <= LIMIT else "FAIL"
        failed |= verdict == "FAIL"
        print(
            f"{n:>9} {kind:>9} {size:>7.1f} {ours:>10.3f} {base:>10.3f} {ratio:>6.2f}  "
            f"{verdict} (load <= {LIMIT:g}x loadtxt)"
        )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
