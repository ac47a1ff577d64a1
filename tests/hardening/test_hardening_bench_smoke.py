"""`benchmarks/run_all.py --smoke` runs every stage and prints the whole table.

Timings are not judged here (a loaded CI machine would make that flaky); the full run and its
PASS/FAIL lines are in docs/performance.md.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_smoke_run_prints_every_stage() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "run_all.py"), "--smoke"],
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    table = done.stdout.split("\nmeasurement ")[1]
    for row in (
        "load g2o vs numpy.loadtxt",
        "roadmap build vs bare kd-tree",
        "roadmap build vs naive networkx (paper loop)",
        "roadmap build vs networkx, batched query",
        "roadmap peak memory vs CSR + kd-tree",
        "5 searches + avoid + turn vs networkx ref",
        "5 searches + avoid + turn vs scipy 1-source",
        "5 short searches vs scipy 1-source",
        "check office/mcs1.nav vs import lark",
        "compile office/mcs1.nav vs import lark",
        "batch: 10 programs in one call",
        "process: check office/mcs1.nav",
        "batch compile (10 programs)",
    ):
        assert row in table, row
    assert "info (would " in table and "0 of 0 judged targets failed" in table
