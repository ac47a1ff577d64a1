"""Run work over consecutive blocks of rows, on several threads when asked.

numpy and cKDTree release the GIL in their heavy loops, so threads share the cores; each
block writes its own slice of a preallocated result, so the result does not depend on the
thread count or on the order blocks finish in.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor


def thread_count(workers: int) -> int:
    """cKDTree's convention: -1 (any negative) means one per CPU."""
    return (os.cpu_count() or 1) if workers < 0 else max(workers, 1)


def for_blocks(
    total: int,
    size: int,
    workers: int,
    work: Callable[[int, int], None],
    progress: Callable[[float], None] | None = None,
) -> None:
    """Call `work(start, stop)` for [0, size), [size, 2 size), ... up to `total`; `progress`
    gets the fraction done, in block order."""
    starts = range(0, total, size)

    def run(start: int) -> int:
        stop = min(total, start + size)
        work(start, stop)
        return stop

    threads = thread_count(workers)
    if threads == 1 or len(starts) <= 1:
        for start in starts:
            stop = run(start)
            if progress is not None:
                progress(stop / total)
        return
    with ThreadPoolExecutor(max_workers=threads) as pool:
        for stop in pool.map(run, starts):
            if progress is not None:
                progress(stop / total)
