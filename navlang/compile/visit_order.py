"""The order of a `visit`: the shortest tour from the robot through every listed landmark
(an open path, no return), found exactly by Held-Karp dynamic programming.

`first[j]` is the length of the first leg to landmark j (with the pending edits), `between[i][j]`
the length of a later leg from i to j (scoped avoids only); inf where there is no route. Among
orders of equal length (within a relative 1e-9, as float sums of the same edges in another
order differ in the last bits) the one that comes first in the listed order wins: at each step
the earliest listed landmark that still completes a shortest order.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
_TIE = 1e-9


def best_order(first: FloatArray, between: FloatArray) -> tuple[list[int], float] | None:
    """(indices in visiting order, total length), or None when no order reaches every one."""
    n = len(first)
    if n == 0:
        return [], 0.0
    rest = _rest_costs(between)
    full = (1 << n) - 1
    totals = np.array([first[j] + rest[full ^ (1 << j), j] for j in range(n)])
    best = float(totals.min())
    if not np.isfinite(best):
        return None
    slack = _TIE * max(1.0, best)
    order: list[int] = []
    left, spent, here = full, 0.0, -1
    while left:
        for j in range(n):
            if not left >> j & 1:
                continue
            leg = first[j] if here < 0 else between[here, j]
            if spent + leg + rest[left ^ (1 << j), j] <= best + slack:
                order.append(j)
                spent += float(leg)
                left ^= 1 << j
                here = j
                break
        else:  # unreachable: the minimum above is achieved by some j at every step
            raise AssertionError("no landmark completes the shortest order")
    return order, best


def _rest_costs(between: FloatArray) -> FloatArray:
    """rest[S, j]: the shortest path that starts at j and visits every landmark of the set S
    (a bit mask, j not in S). Filled set size by set size; each step is one array operation
    over all sets of that size."""
    n = between.shape[0]
    size = 1 << n
    rest = np.full((size, n), np.inf)
    rest[0, :] = 0.0
    masks = np.arange(size)
    counts = np.zeros(size, dtype=np.int64)
    for bit in range(n):
        counts += (masks >> bit) & 1
    for k in range(1, n + 1):
        layer = masks[counts == k]
        for last in range(n):
            sets = layer[(layer >> last) & 1 == 1]
            if sets.size == 0:
                continue
            # From j, go to `last` first, then cover the remaining set from `last`.
            via = between[:, last][None, :] + rest[sets ^ (1 << last), last][:, None]
            rest[sets] = np.minimum(rest[sets], via)
    return rest
