"""Path generation (Algorithm 2) benchmark: navlang vs networkx and vs plain scipy Dijkstra.

    python benchmarks/bench_compile.py                        # n = 2e4, 20 programs (quick)
    python benchmarks/bench_compile.py --size 1e6 --programs 100 --repeat 3

On a seeded random-walk world (benchmarks/worlds.py; landmarks spread evenly, so searches are
far apart), with the roadmap built once:
  * one program with 5 searches and edits (a plain avoid with a radius and a scoped avoid):
    navlang's `execute` (median of --repeat) against
      - the networkx reference (benchmarks/nx_reference.py) on the same program: >= 20x faster
        (its graph construction is reported but not counted), skipped above --networkx-max;
      - one full scipy `csgraph.dijkstra` single-source run per search: navlang no slower;
  * short searches (landmark pairs a few metres apart) against the same single-source runs;
  * `navlang compile FOLDER --out-dir ...` on --programs programs of one world, in process:
    <= 1.2x (one world load + roadmap build, timed on a copy of the world so nothing is
    cached) + the sum of the programs' `execute` times.
Prints a table with the ratios and PASS/FAIL. The targets are set for the issue's size
(`--size 1e6 --programs 100`); the quick default is a smoke run on which fixed costs (a
search's first limited attempt, parsing and fsync per program) weigh more, so its ratios are
indicative only. Exit 1 when a target fails at the full size.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import io
import shutil
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import nx_reference
from timing import median_time
from worlds import random_walk_world, spread_nodes, write_world

from navlang.compile.execute import execute
from navlang.lang.motion import MotionGraph
from navlang.lang.pipeline import front_end
from navlang.roadmap.build import build_from_arrays, build_roadmap
from navlang.roadmap.model import Roadmap
from navlang.source import SourceFile
from navlang.world.model import Landmark, PoseGraph, World
from navlang.world.settings import RoadmapParams, WorldConfig

FULL_SIZE = 1_000_000
PARAMS = RoadmapParams(k=5, radius=1.5, collision_check=False)

# Five searches (start at only sets the start) with a plain and a scoped avoid.
PROGRAM = """\
start at lm0
avoid lm1 within 3 m
go to lm2
avoid lm5 within 2 m <
  go to lm3
  go to lm1
>
go to lm4
stop at lm5
"""


def paired_times(
    ours: Callable[[], Any], other: Callable[[], Any], repeat: int
) -> tuple[float, float]:
    """Medians of the two, timed alternately, so a busy machine slows both alike."""
    a, b = [], []
    for _ in range(repeat):
        a.append(median_time(ours, 1))
        b.append(median_time(other, 1))
    return statistics.median(a), statistics.median(b)


def graph_of(text: str, name: str) -> MotionGraph:
    result = front_end(SourceFile(name, text))
    if result.graph is None:
        raise SystemExit(f"benchmark program does not compile: {result.diagnostics}")
    return result.graph


def in_memory_world(landmarks: dict[str, int]) -> World:
    config = WorldConfig(path=Path("bench/world.toml"), posegraph=Path("bench/poses.g2o"))
    empty = PoseGraph(Path("bench/poses.g2o"), np.zeros(0), np.zeros((0, 3)), np.zeros((0, 2)))
    marks = {k: Landmark(k, v, i + 1) for i, (k, v) in enumerate(landmarks.items())}
    return World(config, empty, marks)


def searches(graph: MotionGraph, world: World, roadmap: Roadmap) -> list[tuple[int, int]]:
    """(source, target) index pairs of the program's searches, in execution order."""
    path = execute(graph, world, roadmap).path
    assert path is not None
    index = roadmap.index
    return [
        (index(path.waypoints[s.start].node), index(path.waypoints[s.end].node))
        for s in path.segments
        if s.start != s.end
    ]


def scipy_single_source(roadmap: Roadmap, pairs: list[tuple[int, int]]) -> None:
    from scipy.sparse.csgraph import dijkstra

    for source, _ in pairs:
        dijkstra(roadmap.csgraph, directed=True, indices=source)


def row(name: str, ours: float, other: float, target: float) -> tuple[str, bool]:
    ratio = other / ours if ours > 0 else float("inf")
    ok = ratio >= target
    return (
        f"{name:<44} {ours * 1e3:>10.1f} {other * 1e3:>11.1f} {ratio:>8.2f}x "
        f">= {target:<5g} {'PASS' if ok else 'FAIL'}",
        ok,
    )


def many_programs(count: int, rng: np.random.Generator) -> list[str]:
    """Programs over lm0..lm9, each with three searches, a plain and a scoped avoid."""
    out = []
    for _ in range(count):
        a, b, c, d = rng.choice(10, size=4, replace=False).tolist()
        out.append(
            f"start at lm{a}\navoid lm{d} within 2 m\ngo to lm{b}\n"
            f"avoid lm{a} <\n  go to lm{c}\n>\nstop at lm{d}\n"
        )
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=float, default=2e4, help="roadmap nodes (default 2e4)")
    parser.add_argument("--programs", type=int, default=20, help="programs in one call")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--networkx-max", type=float, default=2e6)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    n = int(args.size)
    bench = random_walk_world(n, args.seed)
    lm = spread_nodes(bench, 10, args.seed)
    landmarks = {f"lm{i}": int(v) for i, v in enumerate(lm.tolist())}
    roadmap = build_from_arrays(bench.ids, bench.positions, bench.edges, PARAMS, None)
    world = in_memory_world(landmarks)
    graph = graph_of(PROGRAM, "bench.nav")
    roadmap.index(0)  # the id -> index table is built once per roadmap, not per program

    lines: list[str] = []
    oks: list[bool] = []
    pairs = searches(graph, world, roadmap)  # also warms the roadmap's lazy search arrays
    ours, base = paired_times(
        lambda: execute(graph, world, roadmap),
        lambda: scipy_single_source(roadmap, pairs),
        args.repeat,
    )
    print(f"n = {n} nodes, {roadmap.edge_count} edges; {len(pairs)} searches in the program")

    if n <= args.networkx_max:
        t0 = time.perf_counter()
        nxg = nx_reference.roadmap_graph(
            bench.ids.tolist(), bench.positions.tolist(), roadmap_edges(roadmap)
        )
        build = time.perf_counter() - t0
        ref = median_time(lambda: nx_reference.run(graph, nxg, landmarks), 1)
        ref_result = nx_reference.run(graph, nxg, landmarks)
        got = execute(graph, world, roadmap).path
        assert got is not None and ref_result.error is None
        assert abs(got.length - ref_result.length) <= 1e-9 * max(1.0, ref_result.length)
        text, ok = row("5 searches + edits vs networkx reference", ours, ref, 20)
        lines.append(text + f"   (nx graph build {build:.1f} s not counted)")
        oks.append(ok)
    else:
        lines.append(
            f"{'5 searches + edits vs networkx reference':<44} skipped (n > --networkx-max)"
        )

    text, ok = row("5 searches + edits vs scipy single-source", ours, base, 1.0)
    lines.append(text)
    oks.append(ok)

    short = short_program(bench)
    world_short = in_memory_world(short[1])
    graph_short = graph_of(short[0], "short.nav")
    pairs_short = searches(graph_short, world_short, roadmap)
    ours_short, base_short = paired_times(
        lambda: execute(graph_short, world_short, roadmap),
        lambda: scipy_single_source(roadmap, pairs_short),
        args.repeat,
    )
    text, ok = row("5 short searches vs scipy single-source", ours_short, base_short, 1.0)
    lines.append(text)
    oks.append(ok)

    with tempfile.TemporaryDirectory() as tmp:
        text, ok = one_call(Path(tmp), bench, args.programs, args.seed)
        lines.append(text)
        oks.append(ok)

    print(f"{'':<44} {'navlang ms':>10} {'baseline ms':>11} {'ratio':>9}  target")
    for line in lines:
        print(line)
    if n < FULL_SIZE:
        print(f"(targets are set for --size {FULL_SIZE:.0e} --programs 100; indicative here)")
        return 0
    return 0 if all(oks) else 1


def roadmap_edges(roadmap: Roadmap) -> list[tuple[int, int]]:
    rows = np.repeat(np.arange(roadmap.node_count), np.diff(roadmap.indptr))
    keep = rows < roadmap.indices
    ids = roadmap.ids
    return list(zip(ids[rows[keep]].tolist(), ids[roadmap.indices[keep]].tolist(), strict=True))


def short_program(bench: Any) -> tuple[str, dict[str, int]]:
    """Five searches between landmarks a few metres apart along the robot's own walk."""
    start = int(bench.n // 3)
    marks = {f"s{i}": int(bench.ids[min(bench.n - 1, start + 15 * i)]) for i in range(6)}
    text = "start at s0\n" + "".join(f"go to s{i}\n" for i in range(1, 6))
    return text, marks


def timed_compile(programs: Path, out: Path) -> float:
    """Seconds of one in-process `navlang compile PROGRAMS --out-dir OUT` (which must succeed)."""
    from navlang.cli import main as cli_main

    gc.collect()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        code = cli_main(["compile", str(programs), "--out-dir", str(out)])
    elapsed = time.perf_counter() - t0
    if code != 0:
        raise SystemExit(f"navlang compile failed with exit code {code}")
    return elapsed


def one_call(tmp: Path, bench: Any, count: int, seed: int) -> tuple[str, bool]:
    from navlang.world.config import load_config
    from navlang.world.load import load_world

    write_world(tmp / "world", bench)
    copy = tmp / "copy"
    shutil.copytree(tmp / "world", copy)
    programs = tmp / "world" / "programs"
    programs.mkdir()
    rng = np.random.default_rng(seed)
    texts = many_programs(count, rng)
    for i, text in enumerate(texts):
        (programs / f"p{i:03d}.nav").write_text(text, encoding="utf-8")

    gc.collect()
    t0 = time.perf_counter()
    loaded = load_world(load_config(copy / "world.toml"))
    roadmap = build_roadmap(loaded)
    load = time.perf_counter() - t0
    roadmap.index(0)
    total_search = 0.0
    for i, text in enumerate(texts):
        g = graph_of(text, f"p{i}.nav")
        t0 = time.perf_counter()
        execute(g, loaded, roadmap)
        total_search += time.perf_counter() - t0

    call = timed_compile(programs, tmp / "out")
    baseline = load + total_search
    ratio = call / baseline
    ok = ratio <= 1.2
    text = (
        f"{f'{count} programs, one call vs load + searches':<44} {call * 1e3:>10.1f} "
        f"{baseline * 1e3:>11.1f} {ratio:>8.2f}x <= 1.2   {'PASS' if ok else 'FAIL'}"
        f"   (load {load:.2f} s, searches {total_search:.2f} s)"
    )
    return text, ok


if __name__ == "__main__":
    sys.exit(main())
