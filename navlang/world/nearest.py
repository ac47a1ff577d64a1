"""The keyposes nearest a point: for `landmark add --at` and `roadmap --near`, which help a user
whose landmarks are places they can give coordinates for, not camera images."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt


def nearest(
    ids: npt.NDArray[np.int64],
    positions: npt.NDArray[np.float64],
    point: Sequence[float],
    count: int,
) -> list[tuple[int, float]]:
    """Up to `count` (vertex id, distance) pairs, nearest first, ties broken by id. `point` is
    in frame coordinates; with two numbers the distance is taken in the frame's x-y plane (the
    map plane), ignoring height."""
    if not len(ids):
        return []
    target = np.asarray(point, dtype=np.float64)
    offsets = positions[:, : target.shape[0]] - target
    distances = np.sqrt(np.einsum("ij,ij->i", offsets, offsets))
    order = np.lexsort((ids, distances))[:count]
    return [(int(ids[i]), float(distances[i])) for i in order]
