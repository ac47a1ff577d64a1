"""What every benchmark times alike: the median of `repeat` runs, each after a full garbage
collection so one run's garbage is not charged to the next; and the environment of a cold
`navlang` process."""

from __future__ import annotations

import gc
import os
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any


def median_time(run: Callable[[], Any], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        gc.collect()
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def cold_env(pycache: Path | str, **extra: str) -> dict[str, str]:
    """This process's environment for a cold `navlang` process as a user's is: bytecode kept in
    `pycache`, as an installed navlang has it (this machine's PYTHONDONTWRITEBYTECODE would make
    every process compile navlang from source, ~0.3 s no user pays); then `extra`."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    return {**env, "PYTHONPYCACHEPREFIX": str(pycache), **extra}
