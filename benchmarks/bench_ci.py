"""Golden tests at CI scale: the pytest plugin on pytest-xdist, CI shards and the shared cache.

    python benchmarks/bench_ci.py             # 8 worlds of 1e4 nodes, 400 programs (issue 17)
    python benchmarks/bench_ci.py --smoke     # 2 worlds of 1e3 nodes, 16 programs, not judged

The worlds are generated into a temporary folder (benchmarks/worlds.py, seeds 0..7), each with
an even share of the programs (bench_compile's generator: three searches, a plain and a scoped
avoid), and `navlang test --bless` writes their expected files. Then, every run a fresh
`python -m pytest --navlang` process (wall time):
  * `-n 0` (serial) against `-n 2 --dist loadgroup` (pytest-xdist): >= 1.7x faster;
  * `--navlang-shard K/4` for K = 1..4, each alone: each <= 35 % of the serial time;
  * the world-loading part (`load_world` + the roadmap, every world, in this process) with an
    empty cache folder against the same folder filled by that run: >= 3x faster warm; the
    whole `pytest --navlang --navlang-cache-dir` run cold and warm is reported too;
  * the peak memory of `navlang test` over every world against over two, with a budget for
    loaded worlds (`KEEP_LOADED_MB`) of about two of them: <= 1.25x (navlang's own bound), and
    with the default budget, which holds every world of this fleet, as information.
Every process finds navlang's bytecode cached (a folder in the temporary one, filled by the
blessing and one collecting run), as any installed navlang has it. The serial, parallel,
sharded and "halves" runs alternate in --repeat rounds (3) and each is judged on its median, so a
slow minute of the machine does not land on one side of a ratio. "Halves" starts two
`--navlang-shard K/2` processes at once: the best any engine on two processes could do, shown
beside the xdist row; "empty items" times as many empty test functions, grouped as the programs
are, with `-n 0` and `-n 2`: what pytest-xdist costs by itself. Two cores are assumed (the
targets are set for them); the machine's load average is printed with
the table, since other work on the machine distorts every ratio. Exit 1 when a judged target
fails.
"""

from __future__ import annotations

import argparse
import gc
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_compile import many_programs
from timing import cold_env
from worlds import random_walk_world, write_world

from navlang.cachedir import CacheFolder
from navlang.workspace.worlds import KEEP_LOADED_MB

CLI = "import sys; from navlang.cli import main; sys.exit(main(sys.argv[1:]))"
# The same with a budget for loaded worlds (MB, `KEEP_LOADED_MB`), printing the process's peak
# resident memory (KiB on Linux) as stderr's last line.
PEAK = (
    "import resource, sys; import navlang.workspace.worlds as w; from navlang.cli import main; "
    "w.KEEP_LOADED_MB = float(sys.argv[1]); code = main(sys.argv[2:]); "
    "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr); sys.exit(code)"
)
# navlang's own bound, not the issue's: with a budget of about two of the fleet's worlds, a run
# over all of them peaks at about the memory of a run over two.
MEMORY_RATIO = 1.25


def make_fleet(root: Path, worlds: int, nodes: int, programs: int) -> Path:
    """`root/fleet/worldI/` with its programs and their expected files; returns the fleet."""
    fleet = root / "fleet"
    rng = np.random.default_rng(0)
    for i in range(worlds):
        folder = fleet / f"world{i}"
        write_world(folder, random_walk_world(nodes, seed=i))
        share = programs // worlds + (1 if i < programs % worlds else 0)
        (folder / "programs").mkdir()
        for j, text in enumerate(many_programs(share, rng)):
            (folder / "programs" / f"p{j:03d}.nav").write_text(text, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-c", CLI, "test", "--bless", str(fleet)],
        capture_output=True,
        text=True,
        env=_env(),
    )
    if done.returncode != 0:
        raise SystemExit(f"navlang test --bless failed:\n{done.stdout}{done.stderr}")
    return fleet


_PYCACHE: list[str] = []  # the run's bytecode folder, set by main


def _env() -> dict[str, str]:
    # No cache unless a run asks for one; no hash-seed effects on timing. Bytecode is cached
    # (in the run's temporary folder) as every installed or once-imported navlang has it:
    # PYTHONDONTWRITEBYTECODE in this machine's environment would otherwise make each process
    # compile navlang from source (~0.3 s, lark's tables alone 0.1 s), a start-up no user pays.
    return cold_env(
        _PYCACHE[0], NAVLANG_CACHE_DIR="", PYTHONHASHSEED="0", PYTEST_DISABLE_PLUGIN_AUTOLOAD="1"
    )


def make_empty(root: Path, worlds: int, programs: int) -> Path:
    """`root/empty/`: as many empty test functions as the fleet has programs, grouped alike (one
    `xdist_group` per world), so that timing them shows what pytest and xdist cost alone."""
    folder = root / "empty"
    folder.mkdir()
    for i in range(worlds):
        share = programs // worlds + (1 if i < programs % worlds else 0)
        (folder / f"test_world{i}.py").write_text(
            "import pytest\n\n"
            f"pytestmark = pytest.mark.xdist_group('world{i}')\n\n\n"
            f"@pytest.mark.parametrize('n', range({share}))\n"
            "def test_nothing(n):\n    pass\n",
            encoding="utf-8",
        )
    return folder


def _pytest_command(*args: str) -> list[str]:
    # Only the plugins the run uses: the development environment's others (hypothesis, the
    # language server's test client) would add their start-up to every process, which a CI
    # job of a project using navlang does not pay.
    plugins = ["-p", "navlang.pytest_plugin", "-p", "xdist.plugin", "-p", "no:cacheprovider"]
    return [sys.executable, "-m", "pytest", "-q", *plugins, "--navlang", *args]


def pytest_seconds(root: Path, *runs: tuple[str, ...]) -> float:
    """Wall time of `python -m pytest --navlang ARGS` processes started together, one
    per ARGS in `runs`, until the last one ends; each must pass."""
    start = time.perf_counter()
    started = [
        (
            args,
            subprocess.Popen(
                _pytest_command(*args),
                cwd=root,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                text=True,
                env=_env(),
            ),
        )
        for args in runs
    ]
    outputs = [(args, process.communicate()[0], process.returncode) for args, process in started]
    elapsed = time.perf_counter() - start
    for args, output, code in outputs:
        if code != 0:
            raise SystemExit(f"pytest {' '.join(args)} failed:\n{output[-3000:]}")
    return elapsed


def median(run: Callable[[], float], repeat: int) -> float:
    return statistics.median(run() for _ in range(repeat))


def alternating(
    root: Path, rounds: int, runs: dict[str, list[tuple[str, ...]]]
) -> dict[str, float]:
    """The median wall time of each named set of processes (`pytest_seconds`), measured in
    `rounds` rounds that take every set once in turn: the machine's drift over minutes then
    moves every set alike instead of whichever happened to run in a slow minute."""
    seconds: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(rounds):
        for name, processes in runs.items():
            seconds[name].append(pytest_seconds(root, *processes))
    return {name: statistics.median(values) for name, values in seconds.items()}


def loading_seconds(fleet: Path, cache: CacheFolder) -> float:
    """`load_world` and the roadmap of every world of the fleet, in this process, through
    `cache` (the per-process world memo cleared, so every world is really loaded)."""
    import navlang.world.load as world_load
    from navlang.roadmap.store import cached_roadmap
    from navlang.world.config import load_config

    world_load._CACHE.clear()
    gc.collect()
    start = time.perf_counter()
    for toml in sorted(fleet.glob("*/world.toml")):
        world = world_load.load_world(load_config(toml), cache)
        cached_roadmap(world, cache)
    world_load._CACHE.clear()
    return time.perf_counter() - start


def peak_mb(root: Path, folders: list[Path], budget_mb: float) -> float:
    """Peak resident memory of one `navlang test FOLDERS` process, which must pass, with
    `budget_mb` for its loaded worlds."""
    done = subprocess.run(
        [sys.executable, "-c", PEAK, str(budget_mb), "test", *map(str, folders)],
        cwd=root,
        capture_output=True,
        text=True,
        env=_env(),
    )
    if done.returncode != 0:
        raise SystemExit(f"navlang test failed:\n{done.stdout[-3000:]}{done.stderr[-3000:]}")
    return int(done.stderr.strip().splitlines()[-1]) / 1024


def two_worlds_mb(fleet: Path) -> float:
    """A budget for about two of the fleet's worlds loaded (`loaded_bytes` of the first, its
    programs compiled, so the searches' structures are counted)."""
    from navlang.goldens.case import run_case
    from navlang.goldens.outputs import GoldenCompiler
    from navlang.workspace.worlds import loaded_bytes

    compiler = GoldenCompiler()
    first = sorted(fleet.glob("world*"))[0]
    for program in sorted(first.rglob("*.nav")):
        run_case(compiler, program, bless_it=False)
    state = compiler.workspace.world_at(first / "world.toml")
    return 2.5 * loaded_bytes(state) / (1 << 20)


def row(name: str, ours: float, base: float, target: str, ok: bool | None) -> str:
    verdict = "info" if ok is None else ("PASS" if ok else "FAIL")
    return f"{name:<46} {ours:>9.2f} s {base:>9.2f} s {base / ours:>7.2f}x  {target:<9} {verdict}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--worlds", type=int, default=8)
    parser.add_argument("--nodes", type=float, default=1e4)
    parser.add_argument("--programs", type=int, default=400)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--smoke", action="store_true", help="a small fleet, nothing judged")
    args = parser.parse_args()
    if args.smoke:
        args.worlds, args.nodes, args.programs, args.repeat = 2, 1e3, 16, 1
    judged = not args.smoke
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        _PYCACHE.append(str(root / "pycache"))
        fleet = make_fleet(root, args.worlds, int(args.nodes), args.programs)
        # Blessing compiled the compiler's modules; one collecting run adds the plugin's.
        make_empty(root, args.worlds, args.programs)
        pytest_seconds(root, ("--collect-only", "fleet"))
        print(
            f"{args.programs} programs over {args.worlds} worlds of {int(args.nodes)} nodes; "
            f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at the start; "
            f"medians of {args.repeat} alternating rounds"
        )
        print(f"{'measurement':<46} {'ours':>11} {'baseline':>11} {'speed-up':>8}  target")
        lines: list[str] = []

        def show(line: str) -> None:  # as soon as measured: a long run is not lost to a crash
            lines.append(line)
            print(line, flush=True)

        shards: dict[str, list[tuple[str, ...]]] = {
            f"shard {k}/4": [("--navlang-shard", f"{k}/4", "fleet")] for k in range(1, 5)
        }
        times = alternating(
            root,
            args.repeat,
            {
                "serial": [("-n", "0", "fleet")],
                "parallel": [("-n", "2", "--dist", "loadgroup", "fleet")],
                # No engine on two processes can beat two independent halves started at once:
                # each pays one start-up and half the work, with no controller and no scheduler.
                "halves": [
                    ("--navlang-shard", "1/2", "fleet"),
                    ("--navlang-shard", "2/2", "fleet"),
                ],
                # What pytest-xdist itself adds, with nothing to compile.
                "empty serial": [("-n", "0", "empty")],
                "empty parallel": [("-n", "2", "--dist", "loadgroup", "empty")],
                **shards,
            },
        )
        serial, parallel = times["serial"], times["parallel"]
        ok = parallel * 1.7 <= serial if judged else None
        show(row("pytest -n 2 --dist loadgroup vs -n 0", parallel, serial, ">= 1.7x", ok))
        show(row("two --navlang-shard K/2 at once vs -n 0", times["halves"], serial, "", None))
        empty, empty_parallel = times["empty serial"], times["empty parallel"]
        extra = f"  (+{empty_parallel - empty:.2f} s)"
        show(row("empty items: -n 2 vs -n 0", empty_parallel, empty, "", None) + extra)
        for name in shards:
            ok = times[name] <= 0.35 * serial if judged else None
            shard = row(f"{name} vs the serial run", times[name], serial, "<= 35 %", ok)
            show(f"{shard}  ({times[name] / serial:.0%})")
        cache = CacheFolder(root / "cache")
        cold = loading_seconds(fleet, cache)
        warm = median(lambda: loading_seconds(fleet, cache), max(args.repeat, 3))
        ok = warm * 3 <= cold if judged else None
        show(row("world loading: warm cache vs cold", warm, cold, ">= 3x", ok))
        shutil.rmtree(cache.folder)
        flag = f"--navlang-cache-dir={cache.folder}"
        run_cold = pytest_seconds(root, (flag, "fleet"))
        run_warm = median(lambda: pytest_seconds(root, (flag, "fleet")), args.repeat)
        show(row("pytest --navlang-cache-dir: warm vs cold", run_warm, run_cold, "", None))
        worlds = sorted(fleet.glob("world*"))
        two = two_worlds_mb(fleet)
        few, every = peak_mb(root, worlds[:2], two), peak_mb(root, worlds, two)
        verdict = "info" if not judged else ("PASS" if every <= MEMORY_RATIO * few else "FAIL")
        name = f"peak memory, {two:.0f} MB budget: {len(worlds)} worlds vs 2"
        show(
            f"{name:<46} {every:>8.1f} MB {few:>8.1f} MB {every / few:>7.2f}x  "
            f"<= {MEMORY_RATIO}x {verdict}"
        )
        default = peak_mb(root, worlds, KEEP_LOADED_MB)
        name = f"peak memory, default budget: {len(worlds)} worlds vs 2"
        show(f"{name:<46} {default:>8.1f} MB {few:>8.1f} MB {default / few:>7.2f}x  info")
    print(f"load average {os.getloadavg()[0]:.2f} at the end")
    failed = any(line.endswith("FAIL") or " FAIL " in line for line in lines)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
