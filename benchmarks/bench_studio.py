"""The studio's speed in real headless Chromium (docs/performance.md, "Studio"):

    python benchmarks/bench_studio.py                    # office sample and a 1e5-node world
    python benchmarks/bench_studio.py --sizes 1e4 --keys 20
    python benchmarks/bench_studio.py --sizes none --keys 5 --loads 1 --baseline-runs 1  # quick
    python benchmarks/bench_studio.py --screenshots docs/images   # also the README's pictures

  * page ready (the page's `ready` performance mark: map, program and first analysis drawn),
    median of --loads fresh loads: <= 1 s on the office sample (reported for the others);
  * edit -> redrawn path: one keystroke of a comment at a time, from the `input` event to the
    path drawn on the map (the page's performance measures), p95: <= 150 ms on the office
    sample, <= 500 ms on the 1e5-node world (benchmarks/worlds.py, landmarks spread evenly,
    so the program's searches cross the world).
The server runs in this process, as `navlang studio` runs it. Exit 1 when a target fails.

The baseline, measured in the same run on the last edit's text, is what a user without the
studio does to see a program's path: one cold `navlang render` process (world, roadmap,
compile and picture), shown as its time over the edit's p95 and over the studio's own first
look, a cold `navlang studio --no-browser` process until it prints its URL plus the page's
ready time; a cold `navlang compile` (no picture, as bench_lsp's baseline) gives the edit a
second, lower bound. Each is the median of --baseline-runs processes, which keep bytecode (in
a temporary folder) as an installed navlang has it.
"""

from __future__ import annotations

import argparse
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from timing import cold_env, median_time  # noqa: E402

from navlang.studio.server import make_server, url  # noqa: E402
from tests.studio import browser  # noqa: E402
from tests.studio.studio_fixtures import office_copy  # noqa: E402

OFFICE_PROGRAM = "start at door\ngo to pillar\navoid sign\ngo to exit\nstop at corner\n"
KEYS = "patrol the office at night"
CLI = "import sys; from navlang.cli import main; sys.exit(main(sys.argv[1:]))"


def measure(world: Path, program: str, text: str, keys: str, loads: int) -> tuple[float, float]:
    """(median ready ms, p95 edit ms) for one world."""
    server = make_server(world, program)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        with browser.chromium() as driver:
            ready = [browser.open_page(driver, url(server)) for _ in range(loads)]
            times = browser.edit_timings(driver, text, keys)
    finally:
        server.shutdown()
        server.server_close()
    return statistics.median(ready), browser.p95(times)


def command_ms(
    verb: str, out: Path, world: Path, program: Path, runs: int, env: dict[str, str]
) -> float:
    """Median ms of a cold `navlang VERB PROGRAM -o OUT` process (`render` or `compile`),
    after one run that is not counted, which fills the bytecode folder."""
    command = [sys.executable, "-c", CLI, verb, str(program), "--world", str(world)]

    def once() -> None:
        done = subprocess.run([*command, "-o", str(out)], capture_output=True, text=True, env=env)
        if done.returncode != 0:
            raise SystemExit(f"the baseline {verb} failed:\n{done.stderr[-2000:]}")

    once()
    return median_time(once, runs) * 1e3


def startup_ms(world: Path, program: Path, runs: int, env: dict[str, str]) -> float:
    """Median ms from starting a cold `navlang studio PROGRAM --no-browser` process to its URL
    on stdout (the world loaded, its roadmap built and the program analysed); each process
    is then stopped with Ctrl-C's signal. One run first, not counted, as for the render."""
    command = [sys.executable, "-c", CLI, "studio", str(program), "--world", str(world)]

    def once() -> float:
        start = time.perf_counter()
        process = subprocess.Popen(
            [*command, "--no-browser"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
        )
        assert process.stdout is not None
        line = process.stdout.readline()
        took = time.perf_counter() - start
        process.send_signal(signal.SIGINT)
        _, errors = process.communicate(timeout=60)
        if not line.startswith("http://"):
            raise SystemExit(f"navlang studio printed no URL:\n{line}{errors[-2000:]}")
        return took

    once()
    return statistics.median(once() for _ in range(runs)) * 1e3


def baselines(world: Path, text: str, runs: int, pycache: Path) -> tuple[float, float, float]:
    """(render ms, compile ms, studio start-up ms) on `text`, written into the world's folder
    (the studio opens only programs there)."""
    program = world.parent / "bench-baseline.nav"
    program.write_text(text, encoding="utf-8")
    picture = program.with_suffix(".png")
    env = cold_env(pycache, PYTHONPATH=str(ROOT), NAVLANG_CACHE_DIR="")
    try:
        return (
            command_ms("render", picture, world, program, runs, env),
            command_ms("compile", Path(os.devnull), world, program, runs, env),
            startup_ms(world, program, runs, env),
        )
    finally:
        program.unlink()
        picture.unlink(missing_ok=True)


def screenshots(world: Path, folder: Path) -> None:
    """The map with MCS #2's path, the look-around view at keypose 12 facing the sign, and the
    editor with a misspelt name."""
    server = make_server(world, "mcs2.nav")
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        with browser.chromium() as driver:
            browser.open_page(driver, url(server))
            driver.execute_script("return Studio.look.open(12)")
            browser.wait_for(
                lambda: (
                    driver.execute_script(
                        "return document.getElementById('look-stack').dataset.node"
                    )
                    == "12"
                )
            )
            driver.execute_script(
                "Object.assign(Studio.look.view, {yaw: -45, pitch: 5, fov: 100});"
                "Studio.look.render()"
            )
            folder.mkdir(parents=True, exist_ok=True)
            driver.find_element("id", "map-panel").screenshot(str(folder / "studio-map.png"))
            driver.find_element("id", "look-panel").screenshot(str(folder / "studio-look.png"))
            browser.set_program(driver, "start at door\ngo to pilar\n")
            browser.wait_for(lambda: "E201" in driver.find_element("id", "diagnostics").text)
            driver.find_element("id", "editor-panel").screenshot(str(folder / "studio-editor.png"))
    finally:
        server.shutdown()
        server.server_close()


def big_world(folder: Path, n: int) -> tuple[Path, str]:
    from worlds import random_walk_world, write_world

    toml = write_world(folder, random_walk_world(n, seed=0), landmarks=10)
    (folder / "tour.nav").write_text("start at lm0\n", encoding="utf-8")
    return toml, "start at lm0\ngo to lm3\ngo to lm7\nstop at lm9\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="1e5", help="comma-separated node counts, or none")
    parser.add_argument("--loads", type=int, default=3, help="page loads per world")
    parser.add_argument("--keys", type=int, default=len(KEYS), help="keystrokes per world")
    parser.add_argument(
        "--baseline-runs", type=int, default=5, help="cold processes per baseline and world"
    )
    parser.add_argument("--screenshots", type=Path, help="write the README's pictures here")
    args = parser.parse_args(argv)
    why = browser.missing()
    if why:
        print(f"bench_studio: {why}", file=sys.stderr)
        return 2
    keys = (KEYS * (1 + args.keys // len(KEYS)))[: args.keys]
    # name, ready ms, edit p95 ms, ready target, edit target, and the baselines' ms: render,
    # compile, studio start-up
    rows: list[tuple[str, float, float, float | None, float, tuple[float, float, float]]] = []
    with tempfile.TemporaryDirectory() as tmp:
        pycache = Path(tmp) / "pycache"
        office = office_copy(Path(tmp))
        if args.screenshots is not None:
            screenshots(office / "world.toml", args.screenshots)
        toml = office / "world.toml"
        ready, edit = measure(toml, "mcs1.nav", OFFICE_PROGRAM, keys, args.loads)
        base = baselines(toml, f"{OFFICE_PROGRAM}#{keys}", args.baseline_runs, pycache)
        rows.append(("office (45 nodes)", ready, edit, 1000.0, 150.0, base))
        for size in [s for s in args.sizes.split(",") if s and s != "none"]:
            n = int(float(size))
            toml, text = big_world(Path(tmp) / f"n{n}", n)
            ready, edit = measure(toml, "tour.nav", text, keys, args.loads)
            base = baselines(toml, f"{text}#{keys}", args.baseline_runs, pycache)
            rows.append((f"random walk, {n:.0e} nodes", ready, edit, None, 500.0, base))
    print(
        "| world | page ready (median) | edit → path p95 | targets | result "
        "| cold `navlang render` | edit vs render | cold `navlang compile` | edit vs compile "
        "| studio start-up + page ready | first look vs render |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    failed = False
    for name, ready, edit, ready_target, edit_target, (render, compile_, start) in rows:
        ok = edit <= edit_target and (ready_target is None or ready <= ready_target)
        failed |= not ok
        target = f"edit ≤ {edit_target:.0f} ms" + (
            f", ready ≤ {ready_target:.0f} ms" if ready_target else ""
        )
        verdict = "PASS" if ok else "FAIL"
        first = start + ready
        print(
            f"| {name} | {ready:.0f} ms | {edit:.0f} ms | {target} | {verdict} "
            f"| {render:.0f} ms | {render / edit:.1f}x "
            f"| {compile_:.0f} ms | {compile_ / edit:.1f}x | {start:.0f} + {ready:.0f} ms "
            f"| {render / first:.2f}x |"
        )
    print(f"baselines: medians of {args.baseline_runs} cold processes on the last edit's text")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
