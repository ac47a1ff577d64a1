"""`--shard K/N`: which programs one of N CI jobs runs, so that together they run each once.

The split is a function of the program paths alone (no timing, no state shared by the jobs):
programs are sorted by (world, path) and cut into N runs of consecutive programs whose sizes
differ by one at most. Consecutive programs mostly share a world, so a job loads few worlds
(with W worlds, at most W / N + 2 of them) rather than every world of the fleet.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import TypeVar

T = TypeVar("T")


class ShardError(ValueError):
    """`--shard` text that is not K/N with 1 <= K <= N."""


def parse_shard(text: str) -> tuple[int, int]:
    """`"K/N"` -> (K, N), both counted from 1."""
    # ASCII digits only: `int` would also take " 1" and other scripts' digits, which a CI
    # matrix never means and which the summary would then echo back.
    found = re.fullmatch(r"([0-9]+)/([0-9]+)", text)
    k, n = (int(found[1]), int(found[2])) if found else (0, 0)
    if n < 1 or not 1 <= k <= n:
        raise ShardError(
            f"`{text}` is not a shard: give K/N with 1 <= K <= N, e.g. 2/4 for the second of "
            "four jobs"
        )
    return k, n


def shard(items: Sequence[T], keys: Sequence[tuple[str, str]], k: int, n: int) -> list[T]:
    """The items of shard `k` of `n`; `keys[i]` is (world, program path) of `items[i]`, both
    as text that every job spells the same (POSIX paths relative to where the jobs run)."""
    order = sorted(range(len(items)), key=lambda i: keys[i])
    start, end = (len(order) * (k - 1)) // n, (len(order) * k) // n
    return [items[i] for i in sorted(order[start:end])]
