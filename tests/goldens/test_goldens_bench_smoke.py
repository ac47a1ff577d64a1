"""`benchmarks/bench_ci.py --smoke` builds its fleet, runs every measurement and prints the
table. Timings are not judged here (a loaded machine would make that flaky); the full run and
its verdicts are in docs/performance.md."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_smoke_run_prints_every_row() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "bench_ci.py"), "--smoke"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "16 programs over 2 worlds of 1000 nodes" in done.stdout
    for row in (
        "pytest -n 2 --dist loadgroup vs -n 0",
        "two --navlang-shard K/2 at once vs -n 0",
        "empty items: -n 2 vs -n 0",
        "shard 1/4 vs the serial run",
        "shard 4/4 vs the serial run",
        "world loading: warm cache vs cold",
        "pytest --navlang-cache-dir: warm vs cold",
        "default budget: 2 worlds vs 2",
    ):
        assert row in done.stdout, row
    assert "FAIL" not in done.stdout
