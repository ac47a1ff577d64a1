"""The studio's speed in real headless Chromium (docs/performance.md, "Studio"):

    python benchmarks/bench_studio.py                    # office sample and a 1e5-node world
    python benchmarks/bench_studio.py --sizes 1e4 --keys 20
    python benchmarks/bench_studio.py --screenshots docs/images   # also the README's pictures

  * page ready (the page's `ready` performance mark: map, program and first analysis drawn),
    median of --loads fresh loads: <= 1 s on the office sample (reported for the others);
  * edit -> redrawn path: one keystroke of a comment at a time, from the `input` event to the
    path drawn on the map (the page's performance measures), p95: <= 150 ms on the office
    sample, <= 500 ms on the 1e5-node world (benchmarks/worlds.py, landmarks spread evenly,
    so the program's searches cross the world).
The server runs in this process, as `navlang studio` runs it. Exit 1 when a target fails.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import threading
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from navlang.studio.server import make_server, url  # noqa: E402
from tests.studio import browser  # noqa: E402
from tests.studio.studio_fixtures import office_copy  # noqa: E402

OFFICE_PROGRAM = "start at door\ngo to pillar\navoid sign\ngo to exit\nstop at corner\n"
KEYS = "patrol the office at night"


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
    parser.add_argument("--screenshots", type=Path, help="write the README's pictures here")
    args = parser.parse_args(argv)
    why = browser.missing()
    if why:
        print(f"bench_studio: {why}", file=sys.stderr)
        return 2
    keys = (KEYS * (1 + args.keys // len(KEYS)))[: args.keys]
    rows: list[tuple[str, float, float, float | None, float]] = []
    with tempfile.TemporaryDirectory() as tmp:
        office = office_copy(Path(tmp))
        if args.screenshots is not None:
            screenshots(office / "world.toml", args.screenshots)
        ready, edit = measure(office / "world.toml", "mcs1.nav", OFFICE_PROGRAM, keys, args.loads)
        rows.append(("office (45 nodes)", ready, edit, 1000.0, 150.0))
        for size in [s for s in args.sizes.split(",") if s and s != "none"]:
            n = int(float(size))
            toml, text = big_world(Path(tmp) / f"n{n}", n)
            ready, edit = measure(toml, "tour.nav", text, keys, args.loads)
            rows.append((f"random walk, {n:.0e} nodes", ready, edit, None, 500.0))
    print("| world | page ready (median) | edit → path p95 | targets | result |")
    print("|---|---|---|---|---|")
    failed = False
    for name, ready, edit, ready_target, edit_target in rows:
        ok = edit <= edit_target and (ready_target is None or ready <= ready_target)
        failed |= not ok
        target = f"edit ≤ {edit_target:.0f} ms" + (
            f", ready ≤ {ready_target:.0f} ms" if ready_target else ""
        )
        verdict = "PASS" if ok else "FAIL"
        print(f"| {name} | {ready:.0f} ms | {edit:.0f} ms | {target} | {verdict} |")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
