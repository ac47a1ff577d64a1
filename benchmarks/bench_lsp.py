"""Language server benchmark: `navlang lsp` over stdio, driven by a real LSP client.

    python benchmarks/bench_lsp.py                  # office + a 1e5-node world, 200 edits each
    python benchmarks/bench_lsp.py --smoke          # 20 edits, a 2e4-node world, 300 edits memory

Measured, each edit waited for before the next:
  * didChange -> publishDiagnostics latency (p50, p95) over 200 scripted edits of a program
    that compiles on every version, so each edit runs the front end and Algorithm 2: on the
    office sample (target p95 <= 30 ms) and on a 1e5-node random-walk world (benchmarks/worlds.py,
    landmarks spread evenly, far apart; target p95 <= 250 ms), once with the move targets cycling
    (searches of earlier versions come back, and the engine keeps them) and once with a radius
    typed anew at every edit (one search never run before per edit);
  * completion latency (p95 <= 20 ms) on the office sample;
  * the server's resident memory after 10,000 edits within 10 % of after 100.
The first analysis of each world (loading it and building its roadmap) happens before timing.
The baseline of each latency row, measured in the same run, is what an editor without the
server does at every save: one `navlang compile` process on the version's text (median of
--baseline-runs), whose time over the server's p95 is the speed-up shown. Prints a table with
PASS/FAIL on the targets; exit 1 when a target fails (not with --smoke).
"""

from __future__ import annotations

import argparse
import asyncio
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from lsprotocol import types
from pygls.lsp.client import LanguageClient
from pygls.uris import from_fs_path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from worlds import random_walk_world, write_world

ROOT = Path(__file__).resolve().parents[1]
OFFICE = ROOT / "programs" / "office" / "mcs2.nav"
SERVER = [sys.executable, "-c", "import sys; from navlang.cli import main; sys.exit(main(['lsp']))"]
CLI = "import sys; from navlang.cli import main; sys.exit(main(sys.argv[1:]))"
TARGETS = {"office": 0.030, "large": 0.250, "completion": 0.020, "memory": 0.10}


class Client:
    """A pygls client that wakes the benchmark when the diagnostics of a version arrive."""

    def __init__(self) -> None:
        self.client = LanguageClient("bench-lsp", "1")
        self.arrived: dict[tuple[str, int | None], asyncio.Event] = {}

        @self.client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        def published(params: types.PublishDiagnosticsParams) -> None:
            self.event(params.uri, params.version).set()

    def event(self, uri: str, version: int | None) -> asyncio.Event:
        return self.arrived.setdefault((uri, version), asyncio.Event())

    async def start(self) -> None:
        env = {**os.environ, "PYTHONPATH": str(ROOT), "NAVLANG_CACHE_DIR": ""}
        await self.client.start_io(*SERVER, env=env)
        await self.client.initialize_async(
            types.InitializeParams(capabilities=types.ClientCapabilities(), root_uri=uri(ROOT))
        )
        self.client.initialized(types.InitializedParams())

    @property
    def pid(self) -> int:
        server = self.client._server
        assert server is not None
        return server.pid

    async def stop(self) -> None:
        await self.client.shutdown_async(None)
        self.client.exit(None)
        await self.client.stop()

    async def open(self, path: Path, text: str) -> None:
        wanted = self.event(uri(path), 1)
        self.client.text_document_did_open(
            types.DidOpenTextDocumentParams(types.TextDocumentItem(uri(path), "navlang", 1, text))
        )
        await asyncio.wait_for(wanted.wait(), 600)

    async def edit(self, path: Path, text: str, version: int) -> float:
        """Seconds from sending the change to its diagnostics."""
        wanted = self.event(uri(path), version)
        start = time.perf_counter()
        self.client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                types.VersionedTextDocumentIdentifier(version, uri(path)),
                [types.TextDocumentContentChangeWholeDocument(text)],
            )
        )
        await asyncio.wait_for(wanted.wait(), 60)
        took = time.perf_counter() - start
        del self.arrived[(uri(path), version)]
        return took

    async def complete(self, path: Path, where: types.Position) -> float:
        start = time.perf_counter()
        await self.client.text_document_completion_async(
            types.CompletionParams(types.TextDocumentIdentifier(uri(path)), where)
        )
        return time.perf_counter() - start


def uri(path: Path) -> str:
    return from_fs_path(str(path)) or ""


def percentiles(times: list[float]) -> tuple[float, float]:
    ordered = sorted(times)
    return statistics.median(ordered), ordered[max(0, round(0.95 * len(ordered)) - 1)]


def office_texts() -> list[str]:
    """Versions that all compile: the last move alternates between two landmarks, and a
    comment line changes on every edit (as typing does)."""
    base = OFFICE.read_text(encoding="utf-8")
    return [
        base.replace("stop at corner", f"# edit {i}\nstop at {'corner' if i % 2 else 'sign'}")
        for i in range(100_000)
    ]


def large_program(landmarks: int, *, new_radius: bool = False) -> list[str]:
    """Versions of a 1e5-node program as typing makes them: the targets of its moves cycle
    through the landmarks (so searches of earlier versions come back), or (`new_radius`) the
    avoid's radius changes at every edit, so every version has a search never run before."""
    stops = [f"lm{i}" for i in range(1, landmarks)]
    out = []
    for i in range(100_000):
        radius = f"{2 + i / 100:.2f}" if new_radius else "2"
        a, b, c = (stops[(i + k) % len(stops)] for k in (0, 3, 5))
        out.append(f"# edit {i}\nstart at lm0\ngo to {a}\navoid {b} within {radius} m\ngo to {c}\n")
    return out


def cold_compile(program: Path, text: str, world: Path, runs: int) -> float:
    """Median seconds of a `navlang compile` process on `text`, written beside `program`."""
    import subprocess

    source = program.with_name(f"baseline-{program.name}")
    source.write_text(text, encoding="utf-8")
    command = [sys.executable, "-c", CLI, "compile", str(source), "--world", str(world)]
    seconds = []
    for _ in range(runs):
        start = time.perf_counter()
        done = subprocess.run(
            [*command, "-o", os.devnull],
            capture_output=True,
            text=True,
            env={**os.environ, "NAVLANG_CACHE_DIR": ""},
        )
        seconds.append(time.perf_counter() - start)
        if done.returncode != 0:
            raise SystemExit(f"the baseline compile failed:\n{done.stderr[-2000:]}")
    source.unlink()
    return statistics.median(seconds)


def against(p95: float, baseline: float) -> str:
    return f"cold compile {baseline * 1e3:.0f} ms, {baseline / p95:.0f}x"


async def edits(client: Client, path: Path, texts: list[str], count: int) -> list[float]:
    await client.open(path, texts[0])
    return [await client.edit(path, texts[v - 1], v) for v in range(2, count + 2)]


def rss(pid: int) -> int:
    """Resident set size of a process in bytes (Linux /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024
    raise RuntimeError("no VmRSS")


async def run(args: argparse.Namespace) -> list[tuple[str, str, bool]]:
    rows: list[tuple[str, str, bool]] = []
    client = Client()
    await client.start()
    try:
        texts = office_texts()
        times = await edits(client, OFFICE, texts, args.edits)
        p50, p95 = percentiles(times)
        with tempfile.TemporaryDirectory() as scratch:
            base = cold_compile(
                Path(scratch) / "o.nav", texts[args.edits], OFFICE.parent, args.baseline_runs
            )
        rows.append(
            (
                f"didChange -> diagnostics, office ({args.edits} edits)",
                f"p50 {p50 * 1e3:.1f} ms, p95 {p95 * 1e3:.1f} ms; {against(p95, base)}",
                p95 <= TARGETS["office"],
            )
        )
        version = args.edits + 1
        where = types.Position(texts[version - 1].count("\n") - 1, len("stop at "))
        completions = [await client.complete(OFFICE, where) for _ in range(args.edits)]
        p50, p95 = percentiles(completions)
        rows.append(
            (
                f"completion, office ({args.edits} requests)",
                f"p50 {p50 * 1e3:.1f} ms, p95 {p95 * 1e3:.1f} ms",
                p95 <= TARGETS["completion"],
            )
        )

        with tempfile.TemporaryDirectory() as folder:
            world = random_walk_world(args.size, seed=0)
            write_world(Path(folder), world, landmarks=10)
            for name, new_radius in (("targets typed", False), ("a new search each", True)):
                program = Path(folder) / f"bench-{new_radius}.nav"
                texts_large = large_program(10, new_radius=new_radius)
                times = await edits(client, program, texts_large, args.edits)
                p50, p95 = percentiles(times)
                base = cold_compile(
                    program, texts_large[args.edits], Path(folder), args.baseline_runs
                )
                rows.append(
                    (
                        f"didChange -> diagnostics, {args.size:.0e} nodes, {name} "
                        f"({args.edits} edits)",
                        f"p50 {p50 * 1e3:.1f} ms, p95 {p95 * 1e3:.1f} ms; {against(p95, base)}",
                        p95 <= TARGETS["large"],
                    )
                )
    finally:
        await client.stop()

    memory = Client()
    await memory.start()
    try:
        path = OFFICE
        await memory.open(path, texts[0])
        after: dict[int, int] = {}
        for version in range(2, args.memory_edits + 2):
            await memory.edit(path, texts[version - 1], version)
            if version - 1 in (100, args.memory_edits):
                after[version - 1] = rss(memory.pid)
        growth = after[args.memory_edits] / after[100] - 1
        rows.append(
            (
                f"resident memory after {args.memory_edits} edits vs 100",
                f"{after[100] / 2**20:.1f} MiB -> {after[args.memory_edits] / 2**20:.1f} MiB "
                f"({growth * 100:+.1f} %)",
                growth <= TARGETS["memory"],
            )
        )
    finally:
        await memory.stop()
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="small sizes, no exit status")
    parser.add_argument("--edits", type=int, default=200)
    parser.add_argument("--size", type=float, default=1e5)
    parser.add_argument("--memory-edits", type=int, default=10_000)
    parser.add_argument("--baseline-runs", type=int, default=5)
    args = parser.parse_args()
    if args.smoke:
        args.edits, args.size, args.memory_edits, args.baseline_runs = 20, 2e4, 300, 1
    args.size = int(args.size)
    rows = asyncio.run(run(args))
    width = max(len(r[0]) for r in rows)
    print(f"{'measurement'.ljust(width)}  result")
    for name, result, ok in rows:
        print(f"{name.ljust(width)}  {result}  {'PASS' if ok else 'FAIL'}")
    return 0 if args.smoke or all(ok for *_, ok in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
