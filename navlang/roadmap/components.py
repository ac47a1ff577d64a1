"""Connected components of the roadmap, numbered deterministically."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from navlang.roadmap.model import Roadmap


def components(roadmap: Roadmap) -> tuple[npt.NDArray[np.int64], list[int]]:
    """(labels (n,), sizes): component numbers 0, 1, ... ordered by the smallest vertex id in
    each component, so the numbering does not depend on the node order of the file."""
    from scipy.sparse.csgraph import connected_components

    n = roadmap.node_count
    if n == 0:
        return np.zeros(0, dtype=np.int64), []
    count, raw = connected_components(roadmap.csgraph, directed=False)
    smallest = np.full(count, np.iinfo(np.int64).max, dtype=np.int64)
    np.minimum.at(smallest, raw, roadmap.ids)
    rank = np.empty(count, dtype=np.int64)
    rank[np.argsort(smallest, kind="stable")] = np.arange(count, dtype=np.int64)
    labels = rank[raw]
    sizes = np.bincount(labels, minlength=count)
    return labels, [int(s) for s in sizes.tolist()]
