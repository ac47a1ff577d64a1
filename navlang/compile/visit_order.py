"""The order of a `visit`: the shortest tour from the robot through every listed landmark
(an open path, no return), found exactly by Held-Karp dynamic programming.

`first[j]` is the length of the first leg to landmark j (with the pending edits), `between[i][j]`
the length of a later leg from i to j (scoped avoids only); inf where there is no route. Among
orders of equal length (within a relative 1e-9, as float sums of the same edges in another
order differ in the last bits) the one that comes first in the listed order wins: at each step
the earliest listed landmark that still completes a shortest order.

A landmark on the robot's own node (`standing`) is reached without moving, and the first leg's
edits are for the first leg that moves: until then every leg is measured as a first leg.
Without pending edits a first leg is as long as a later one from the robot's node, so the
orders and their lengths are those of the plain open tour.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
_TIE = 1e-9


def best_order(
    first: FloatArray, between: FloatArray, standing: Sequence[bool] | None = None
) -> tuple[list[int], float] | None:
    """(indices in visiting order, total length), or None when no order reaches every one.
    `standing[j]`: landmark j is on the robot's node (its first leg is zero and moves
    nothing)."""
    n = len(first)
    if n == 0:
        return [], 0.0
    rest = _rest_costs(between)
    full = (1 << n) - 1
    here = sum(1 << j for j in range(n) if standing is not None and standing[j])
    unmoved = _unmoved_costs(first, rest, here)

    def cost(left: int, j: int, at: int) -> tuple[float, float]:
        """(leg, rest of the tour) for going to j next with `left` still to visit, from
        landmark `at` (-1: the robot has not moved yet)."""
        others = left ^ (1 << j)
        if at >= 0:
            return float(between[at, j]), float(rest[others, j])
        if here >> j & 1:
            return 0.0, unmoved[others]
        return float(first[j]), float(rest[others, j])

    best = unmoved[full]
    if not np.isfinite(best):
        return None
    slack = _TIE * max(1.0, best)
    order: list[int] = []
    left, spent, at = full, 0.0, -1
    while left:
        for j in range(n):
            if not left >> j & 1:
                continue
            leg, after = cost(left, j, at)
            if spent + leg + after <= best + slack:
                order.append(j)
                spent += leg
                left ^= 1 << j
                if at >= 0 or not here >> j & 1:
                    at = j
                break
        else:  # unreachable: the minimum above is achieved by some j at every step
            raise AssertionError("no landmark completes the shortest order")
    return order, best


def _unmoved_costs(first: FloatArray, rest: FloatArray, here: int) -> dict[int, float]:
    """unmoved[S]: the shortest tour of the set S (a bit mask) from the robot before it has
    moved, for every S that is all landmarks but some of those on its node (`here`). Each
    depends on sets with one more of them removed, so larger removals come first: the
    submasks of `here` in decreasing order."""
    n = len(first)
    full = (1 << n) - 1
    unmoved: dict[int, float] = {}
    removed = here
    while True:
        left = full ^ removed
        best = 0.0 if left == 0 else np.inf
        for j in range(n):
            if not left >> j & 1:
                continue
            if here >> j & 1:
                total = unmoved[left ^ (1 << j)]
            else:
                total = float(first[j]) + float(rest[left ^ (1 << j), j])
            best = min(best, total)
        unmoved[left] = float(best)
        if removed == 0:
            return unmoved
        removed = (removed - 1) & here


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
