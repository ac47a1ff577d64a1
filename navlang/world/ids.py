"""Vertex ids to array rows, vectorised (node ids are the pose graph's own everywhere)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

Ints = npt.NDArray[np.int64]
Bools = npt.NDArray[np.bool_]


def rows_of(ids: Ints, values: Ints) -> tuple[Ints, Bools]:
    """The row of each of `values` in `ids` (same shape), and which of them `ids` holds (the
    row of an unknown value is meaningless). `ids` must not repeat."""
    n = ids.shape[0]
    if n and ids[0] == 0 and ids[-1] == n - 1 and increasing(ids):
        # Ids 0..n-1 in order, the common case: an id is its row.
        return values, (values >= 0) & (values < n)
    # Files usually list vertices by increasing id: then no sort is needed.
    order = None if increasing(ids) else np.argsort(ids, kind="stable")
    sorted_ids = ids if order is None else ids[order]
    where = np.searchsorted(sorted_ids, values)
    inside = where < n
    known = np.zeros(values.shape, dtype=bool)
    known[inside] = sorted_ids[where[inside]] == values[inside]
    rows = where if order is None else order[np.minimum(where, max(n - 1, 0))]
    return rows, known


def increasing(values: Ints) -> bool:
    return bool((values[1:] > values[:-1]).all())
