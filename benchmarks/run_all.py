"""Every navlang benchmark in one run, one table, PASS/FAIL for each target the issues state.

    python benchmarks/run_all.py                    # quick: n = 1e3, 1e4; batch on 1e5
    python benchmarks/run_all.py --smoke            # n = 1e3, batch on 1e4, nothing judged
    python benchmarks/run_all.py --sizes 1e3,1e4,1e5,1e6 --repeat 3 --runs 15

Stages, each on the same seeded random-walk world (benchmarks/worlds.py; k = 5, radius 1.5),
timed as the median of --repeat runs, every ratio against a baseline measured in this run:
  1. pose-graph load: navlang's g2o reader vs `numpy.loadtxt` on the same file (bench_load);
  2. roadmap build vs the bare kd-tree (construction + the one k-NN query) and vs a naive
     networkx build (bench_roadmap);
  3. a 5-search program with a plain avoid, a scoped avoid and a turn: navlang's `execute` vs
     the networkx reference of Algorithm 2 (nx_reference) and vs one scipy csgraph
     single-source Dijkstra per search; also 5 short searches (bench_compile's helpers);
  4. whole cold processes: `navlang check` (office sample, a 100-line program) and
     `navlang compile` (office sample) vs `python -c pass` and `python -c "import lark"`;
     parsing a 10,000-line program (bench_check's generator);
  5. batch: --batch-programs programs on the --batch-size world in one `navlang compile` call
     vs one world load + roadmap build plus the sum of the programs' searches;
  6. peak memory (tracemalloc, a separate untimed run) of every stage, and the peak resident
     size of each cold process.
A target the issues state for one size (1e6 for load, roadmap and search; 1e5 for the batch)
is judged (PASS/FAIL) at that size only; at other sizes the same comparison is printed as
`info`. Exit status 1 when a judged target fails. Benchmarks are not part of the test suite.
"""

from __future__ import annotations

import argparse
import gc
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_check
import bench_compile
import bench_load
import bench_roadmap
import nx_reference
from timing import cold_env, median_time
from worlds import BenchWorld, random_walk_world, spread_nodes, write_world

from navlang.compile.execute import execute
from navlang.lang.motion import MotionGraph
from navlang.roadmap.build import build_from_arrays, build_roadmap
from navlang.roadmap.model import Roadmap
from navlang.world.model import World
from navlang.world.posegraph import read_posegraph

STAGES = ("load", "roadmap", "search", "processes", "batch")
OFFICE = Path(__file__).resolve().parents[1] / "programs" / "office"

# Five searches (`start at` only sets the start) with a plain avoid, a turn and a scoped avoid.
PROGRAM = """\
start at lm0
avoid {plain} within 3 m
go to lm2
{side} at lm2
go to lm3
avoid {scoped} within 2 m <
  go to lm1
>
go to lm4
stop at lm5
"""


@dataclass
class Result:
    """One table row: navlang's measurement against a baseline in the same run."""

    stage: str
    n: int | None
    ours: float
    base: float | None = None
    unit: str = "s"
    # "le": ours <= limit * base;  "ge": base / ours >= limit (speed-up).
    rule: str = ""
    limit: float = 0.0
    judged: bool = False
    note: str = ""

    @property
    def ratio(self) -> float | None:
        if self.base is None or self.base == 0 or self.ours == 0:
            return None
        return self.base / self.ours if self.rule == "ge" else self.ours / self.base

    @property
    def ok(self) -> bool | None:
        ratio = self.ratio
        if not self.rule or ratio is None:
            return None
        return ratio <= self.limit if self.rule == "le" else ratio >= self.limit

    def target(self) -> str:
        if not self.rule:
            return ""
        return f"{'<=' if self.rule == 'le' else '>='} {self.limit:g}x"


@dataclass
class Report:
    """The rows so far; with `judging` off (--smoke) every target is only reported."""

    judging: bool = True
    rows: list[Result] = field(default_factory=list)
    memory: list[tuple[str, int | None, float, str]] = field(default_factory=list)

    def add(self, row: Result) -> None:
        row.judged = row.judged and self.judging
        self.rows.append(row)
        print(f"  {format_row(row)}", flush=True)

    def mem(self, stage: str, n: int | None, peak_bytes: float, note: str = "") -> None:
        self.memory.append((stage, n, peak_bytes / 1e6, note))
        print(f"  memory {stage} n={n}: {peak_bytes / 1e6:.1f} MB {note}", flush=True)


def traced_peak(run: Callable[[], Any]) -> tuple[int, Any]:
    return bench_roadmap.traced_peak(run)


# -- 1. pose-graph load --------------------------------------------------------------------


def stage_load(report: Report, folder: Path, world: BenchWorld, repeat: int) -> Path:
    toml = write_world(folder / f"world-{world.n}", world)
    g2o = toml.parent / "posegraph.g2o"
    ours = median_time(lambda: read_posegraph(g2o), repeat)
    base = median_time(lambda: bench_load.baseline(g2o, 8, 30), repeat)
    size = g2o.stat().st_size / 1e6
    report.add(
        Result(
            "load g2o vs numpy.loadtxt",
            world.n,
            ours,
            base,
            rule="le",
            limit=bench_load.LIMIT,
            judged=world.n == 1_000_000,
            note=f"{size:.0f} MB SE3:QUAT",
        )
    )
    peak, _ = traced_peak(lambda: read_posegraph(g2o))
    report.mem("load g2o", world.n, peak, f"(file {size:.0f} MB)")
    return toml


# -- 2. roadmap build ----------------------------------------------------------------------


def stage_roadmap(
    report: Report, world: BenchWorld, repeat: int, workers: int, networkx_max: float
) -> Roadmap:
    base = median_time(lambda: bench_roadmap.kdtree_baseline(world, workers), repeat)
    options = bench_roadmap.KD_TREE_OPTIONS
    same = median_time(lambda: bench_roadmap.kdtree_baseline(world, workers, **options), repeat)
    ours = median_time(lambda: bench_roadmap.navlang_build(world, workers), repeat)
    judged = world.n >= bench_roadmap.TARGET_N
    report.add(
        Result("roadmap build vs bare kd-tree", world.n, ours, base, rule="le", limit=1.5,
               judged=judged)
    )  # fmt: skip
    report.add(
        Result("roadmap build vs kd-tree, navlang's options", world.n, ours, same,
               note=", ".join(f"{k}={v}" for k, v in sorted(options.items())))
    )  # fmt: skip
    if world.n <= networkx_max:
        # bench_roadmap's two networkx scripts: Algorithm 1 as the paper writes it (one k-NN
        # query per vertex, the judged baseline) and one batched query (information).
        nx_repeat = repeat if world.n <= 100_000 else 1
        for what, build, judge in (
            ("naive networkx (paper loop)", bench_roadmap.networkx_paper_loop, judged),
            ("networkx, batched query", bench_roadmap.networkx_batched, False),
        ):
            seconds = median_time(lambda b=build: b(world, workers), nx_repeat)
            report.add(
                Result(f"roadmap build vs {what}", world.n, ours, seconds, rule="ge", limit=5,
                       judged=judge, note=f"median of {nx_repeat}")
            )  # fmt: skip
    peak, roadmap = traced_peak(lambda: bench_roadmap.navlang_build(world, workers))
    final = bench_roadmap.csr_bytes(roadmap) + bench_roadmap.tree_bytes(world)
    report.add(
        Result(
            "roadmap peak memory vs CSR + kd-tree",
            world.n,
            peak / 1e6,
            final / 1e6,
            unit="MB",
            rule="le",
            limit=2,
            judged=judged,
        )
    )
    report.mem("roadmap build", world.n, peak, f"({roadmap.edge_count} edges)")
    return roadmap


# -- 3. a 5-search program -----------------------------------------------------------------


def turn_program(world: World, roadmap: Roadmap) -> tuple[str, MotionGraph]:
    """The benchmark program with the first avoided landmarks and turn side that leave a
    route on this world (on small worlds, which are nearly a single corridor, avoiding lm1 or
    lm5 can cut every route, so landmarks the searches do not visit are tried next)."""
    spare = ["lm6", "lm7", "lm8", "lm9"]
    choices = [("lm1", "lm5")] + [(a, b) for a in spare for b in spare if a != b]
    for plain, scoped in choices:
        for side in ("left", "right"):
            text = PROGRAM.format(plain=plain, scoped=scoped, side=side)
            graph = bench_compile.graph_of(text, "bench.nav")
            if execute(graph, world, roadmap).path is not None:
                return text, graph
    raise SystemExit("no variant of the benchmark program compiles on this world")


def stage_search(
    report: Report, bench: BenchWorld, repeat: int, networkx_max: float, seed: int
) -> None:
    landmarks = {f"lm{i}": int(v) for i, v in enumerate(spread_nodes(bench, 10, seed).tolist())}
    roadmap = build_from_arrays(bench.ids, bench.positions, bench.edges, bench_compile.PARAMS, None)
    world = bench_compile.in_memory_world(landmarks)
    roadmap.index(0)  # the id -> index table is built once per roadmap, not per program
    text, graph = turn_program(world, roadmap)
    print("  program: " + "; ".join(text.split("\n")[1:4]) + " ...", flush=True)
    ours = median_time(lambda: execute(graph, world, roadmap), repeat)
    pairs = bench_compile.searches(graph, world, roadmap)
    judged = bench.n >= 1_000_000
    if bench.n <= networkx_max:
        t0 = time.perf_counter()
        nxg = nx_reference.roadmap_graph(
            bench.ids.tolist(), bench.positions.tolist(), bench_compile.roadmap_edges(roadmap)
        )
        nx_build = time.perf_counter() - t0
        t0 = time.perf_counter()
        ref = nx_reference.run(graph, nxg, landmarks)
        nx_time = time.perf_counter() - t0
        got = execute(graph, world, roadmap).path
        assert got is not None and ref.error is None, ref.error
        assert abs(got.length - ref.length) <= 1e-9 * max(1.0, ref.length), "lengths differ"
        del nxg
        report.add(
            Result(
                "5 searches + avoid + turn vs networkx ref",
                bench.n,
                ours,
                nx_time,
                rule="ge",
                limit=20,
                judged=judged,
                note=f"nx graph build {nx_build:.1f} s not counted; same length",
            )
        )
    base = median_time(lambda: bench_compile.scipy_single_source(roadmap, pairs), repeat)
    report.add(
        Result(
            "5 searches + avoid + turn vs scipy 1-source",
            bench.n,
            ours,
            base,
            rule="ge",
            limit=1,
            judged=judged,
            note=f"{len(pairs)} searches",
        )
    )
    short_text, short_marks = bench_compile.short_program(bench)
    short_world = bench_compile.in_memory_world(short_marks)
    short_graph = bench_compile.graph_of(short_text, "short.nav")
    ours_short = median_time(lambda: execute(short_graph, short_world, roadmap), repeat)
    short_pairs = bench_compile.searches(short_graph, short_world, roadmap)
    base_short = median_time(
        lambda: bench_compile.scipy_single_source(roadmap, short_pairs), repeat
    )
    report.add(
        Result(
            "5 short searches vs scipy 1-source",
            bench.n,
            ours_short,
            base_short,
            rule="ge",
            limit=1,
            judged=judged,
        )
    )
    peak, _ = traced_peak(lambda: execute(graph, world, roadmap))
    report.mem("execute 5-search program", bench.n, peak)


# -- 4. whole cold processes ---------------------------------------------------------------


def time_process(argv: list[str], env: dict[str, str], cwd: Path) -> tuple[float, int | None]:
    """Wall time and peak resident size (bytes; None without GNU time) of one process. The
    peak comes from GNU time, a small parent: a child forked from this (large) process would
    inherit its high-water mark. Every command pays the same tiny wrapper cost."""
    gnu_time = shutil.which("time", path="/usr/bin:/bin")
    wrapped = [gnu_time, "-f", "%M", *argv] if gnu_time else argv
    start = time.perf_counter()
    done = subprocess.run(
        wrapped, env=env, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(
            f"benchmark command failed ({done.returncode}): {' '.join(argv)}\n{done.stderr}"
        )
    last = done.stderr.strip().splitlines()[-1:] or [""]
    return elapsed, int(last[0]) * 1024 if gnu_time and last[0].isdigit() else None


def stage_processes(report: Report, folder: Path, runs: int, warm: bool = True) -> None:
    # as bench_check: warm bytecode and warm landmark names
    env = cold_env(folder / "pycache", NAVLANG_CACHE_DIR=str(folder / "cache"))
    work = folder / "office"
    shutil.copytree(OFFICE, work)
    small = folder / "p100.nav"
    small.write_text(bench_check.program(100), encoding="utf-8")
    navlang = [sys.executable, "-c", bench_check.CHECK]
    commands = {
        "python -c pass": [sys.executable, "-c", "pass"],
        'python -c "import lark"': [sys.executable, "-c", "import lark"],
        "check office/mcs1.nav": [*navlang, "check", "mcs1.nav"],
        "check 100-line program": [*navlang, "check", str(small)],
        "compile office/mcs1.nav": [*navlang, "compile", "mcs1.nav", "-o", str(folder / "o")],
    }
    for argv in commands.values() if warm else []:  # warm the bytecode and landmark-name caches
        time_process(argv, env, work)
    samples: dict[str, list[float]] = {name: [] for name in commands}
    rss: dict[str, int] = {}
    for _ in range(runs):  # interleaved, so load changes hit every command alike
        for name, argv in commands.items():
            elapsed, peak = time_process(argv, env, work)
            samples[name].append(elapsed)
            if peak is not None:
                rss[name] = max(rss.get(name, 0), peak)
    median = {name: statistics.median(v) for name, v in samples.items()}
    bare, lark = median["python -c pass"], median['python -c "import lark"']
    report.add(Result('python -c "import lark" vs python -c pass', None, lark, bare))
    for name in ("check office/mcs1.nav", "check 100-line program"):
        report.add(
            Result(
                f"{name} vs import lark",
                None,
                median[name],
                lark,
                rule="le",
                limit=1.5,
                judged=True,
                note=f"{median[name] / bare:.1f}x bare",
            )
        )
    name = "compile office/mcs1.nav"
    report.add(
        Result(
            f"{name} vs import lark",
            None,
            median[name],
            lark,
            note=f"{median[name] / bare:.1f}x bare; no target stated",
        )
    )
    for name, peak in rss.items():
        report.mem(f"process: {name}", None, peak, "(max RSS)")

    from navlang.lang.parser import parse
    from navlang.source import SourceFile

    big = SourceFile("p10000.nav", bench_check.program(10_000))
    parse(SourceFile("warm.nav", bench_check.program(10)))
    seconds = median_time(lambda: parse(big), 3)
    cpu = time.process_time()
    parse(big)
    cpu = time.process_time() - cpu  # on a shared machine, wall time also counts waiting
    report.add(
        Result(
            "parse 10,000 lines vs 1 s",
            None,
            seconds,
            1.0,
            rule="le",
            limit=1,
            judged=True,
            note=f"cpu time {cpu:.2f} s",
        )
    )


# -- 5. batch ------------------------------------------------------------------------------


def stage_batch(
    report: Report, folder: Path, bench: BenchWorld, count: int, repeat: int, seed: int
) -> None:
    from navlang.world.config import load_config
    from navlang.world.load import load_world

    source = write_world(folder / "batch-world", bench).parent
    texts = bench_compile.many_programs(count, np.random.default_rng(seed))
    graphs = [bench_compile.graph_of(t, f"p{i}.nav") for i, t in enumerate(texts)]

    def fresh(tag: str) -> Path:
        # A new folder per run: the world cache is keyed by path, so nothing is reused.
        copy = folder / f"batch-{tag}"
        shutil.copytree(source, copy)
        return copy

    def baseline(copy: Path) -> tuple[float, float]:
        gc.collect()
        t0 = time.perf_counter()
        world = load_world(load_config(copy / "world.toml"))
        roadmap = build_roadmap(world)
        roadmap.index(0)
        load = time.perf_counter() - t0
        total = 0.0
        for graph in graphs:
            t0 = time.perf_counter()
            execute(graph, world, roadmap)
            total += time.perf_counter() - t0
        return load, total

    def one_call(copy: Path) -> float:
        programs = copy / "programs"
        programs.mkdir()
        for i, text in enumerate(texts):
            (programs / f"p{i:03d}.nav").write_text(text, encoding="utf-8")
        return bench_compile.timed_compile(programs, copy / "out")

    loads, searches, calls = [], [], []
    for r in range(repeat):
        load, total = baseline(fresh(f"base{r}"))
        loads.append(load)
        searches.append(total)
        calls.append(one_call(fresh(f"call{r}")))
    load, total = statistics.median(loads), statistics.median(searches)
    report.add(
        Result(
            f"batch: {count} programs in one call",
            bench.n,
            statistics.median(calls),
            load + total,
            rule="le",
            limit=1.2,
            judged=bench.n == 100_000,
            note=f"vs load+roadmap {load:.2f} s + searches {total:.2f} s",
        )
    )
    copy = fresh("mem")
    peak, _ = traced_peak(lambda: one_call(copy))
    report.mem(f"batch compile ({count} programs)", bench.n, peak)


# -- the table -----------------------------------------------------------------------------


def _num(value: float | None, unit: str) -> str:
    if value is None:
        return "-"
    if unit == "MB":
        return f"{value:.1f} MB"
    return f"{value * 1e3:.1f} ms" if value < 1 else f"{value:.2f} s"


def verdict(row: Result) -> str:
    ok = row.ok
    if ok is None:
        return ""
    word = "PASS" if ok else "FAIL"
    return word if row.judged else f"info (would {word.lower()})"


def format_row(row: Result) -> str:
    n = f"{row.n:.0e}".replace("e+0", "e") if row.n else "-"
    ratio = f"{row.ratio:.2f}x" if row.ratio is not None else "-"
    return (
        f"{row.stage:<44} {n:>4} {_num(row.ours, row.unit):>11} {_num(row.base, row.unit):>11}"
        f" {ratio:>8} {row.target():>7}  {verdict(row):<24} {row.note}"
    ).rstrip()


def print_report(report: Report, started: float) -> int:
    print()
    print(
        f"{'measurement':<44} {'n':>4} {'navlang':>11} {'baseline':>11} {'ratio':>8} "
        f"{'target':>7}  verdict"
    )
    for row in report.rows:
        print(format_row(row))
    print()
    print(f"{'peak memory (tracemalloc; processes: max RSS)':<52} {'n':>4} {'MB':>9}")
    for stage, n, mb, note in report.memory:
        size = f"{n:.0e}".replace("e+0", "e") if n else "-"
        print(f"{stage:<52} {size:>4} {mb:>9.1f} {note}")
    import resource

    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{'benchmark process max RSS':<52} {'-':>4} {rss:>9.1f}")
    print()
    failed = [r for r in report.rows if r.judged and r.ok is False]
    for row in report.rows:
        if row.judged and row.ok is not None:
            size = f" at n={row.n:.0e}".replace("e+0", "e") if row.n else ""
            print(f"{verdict(row)} {row.stage}{size}: {row.ratio:.2f}x (target {row.target()})")
    print(
        f"\n{len(failed)} of {sum(r.judged for r in report.rows)} judged targets failed; "
        f"total {time.perf_counter() - started:.0f} s"
    )
    return 1 if failed else 0


def environment() -> str:
    import lark
    import networkx
    import scipy

    return (
        f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"networkx {networkx.__version__}, lark {lark.__version__}; {platform.platform()}, "
        f"{os.cpu_count()} cpus; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1e3,1e4", help="comma-separated world sizes")
    parser.add_argument(
        "--smoke",
        action="store_true",
        help="smallest size, one cold run each, nothing judged: does every stage still run?",
    )
    parser.add_argument("--repeat", type=int, default=3, help="runs per timing (median)")
    parser.add_argument("--runs", type=int, default=5, help="cold processes per command")
    parser.add_argument("--batch-size", type=float, default=1e5, help="world size of the batch")
    parser.add_argument("--batch-programs", type=int, default=100)
    parser.add_argument("--networkx-max", type=float, default=1e6, help="largest n for networkx")
    parser.add_argument("--workers", type=int, default=-1, help="cKDTree workers (both sides)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--stages", default=",".join(STAGES), help=f"comma-separated subset of {','.join(STAGES)}"
    )
    args = parser.parse_args(argv)
    stages = set(args.stages.split(","))
    if not stages <= set(STAGES):
        parser.error(f"--stages: choose from {', '.join(STAGES)}")
    if args.smoke:
        # The batch's generated programs need a world with more than one corridor (at 1e3 a
        # 2 m avoid can cut every route), so the smoke batch runs at 1e4.
        args.sizes, args.repeat, args.runs = "1e3", 1, 1
        args.batch_size, args.batch_programs = 1e4, 10
    sizes = [int(float(s)) for s in args.sizes.split(",")]
    started = time.perf_counter()
    report = Report(judging=not args.smoke)
    print(environment())
    print(
        f"sizes {sizes}, median of {args.repeat} (processes: {args.runs}), "
        f"batch {args.batch_programs} programs at n={int(args.batch_size)}"
    )
    with tempfile.TemporaryDirectory(prefix="navlang-bench-") as tmp:
        folder = Path(tmp)
        if "processes" in stages:
            print("4. cold processes", flush=True)
            stage_processes(report, folder, args.runs, warm=not args.smoke)
        for n in sizes if stages & {"load", "roadmap", "search"} else []:
            print(f"n = {n}", flush=True)
            bench = random_walk_world(n, args.seed)
            if "load" in stages:
                shutil.rmtree(stage_load(report, folder, bench, args.repeat).parent)
            if "roadmap" in stages:
                stage_roadmap(report, bench, args.repeat, args.workers, args.networkx_max)
            if "search" in stages:
                stage_search(report, bench, args.repeat, args.networkx_max, args.seed)
            del bench
            gc.collect()
        if "batch" in stages:
            print(f"5. batch at n = {int(args.batch_size)}", flush=True)
            batch_world = random_walk_world(int(args.batch_size), args.seed)
            stage_batch(report, folder, batch_world, args.batch_programs, args.repeat, args.seed)
    return print_report(report, started)


if __name__ == "__main__":
    sys.exit(main())
