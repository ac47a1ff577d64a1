"""Compile tests import the networkx reference from benchmarks/ (one copy, also the benchmark
baseline) and the hand-built fixtures beside this file."""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
for folder in (HERE, HERE.parent.parent / "benchmarks"):
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))
