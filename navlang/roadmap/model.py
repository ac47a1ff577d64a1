"""The roadmap R as arrays: node positions and a symmetric CSR adjacency with edge kinds.

Row i of the CSR lists the neighbours of node index i; `ids[i]` is the pose graph's vertex
id of that node. Indices are internal: everything user-facing speaks in vertex ids.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import numpy.typing as npt

POSE_GRAPH = 0
ADDED = 1
EDGE_KINDS = {POSE_GRAPH: "pose-graph", ADDED: "added"}


@dataclass(frozen=True, eq=False)
class Roadmap:
    """`indptr` (n+1,), `indices` (2m,), `weights` (2m,) Euclidean lengths, `kinds` (2m,)
    uint8 of POSE_GRAPH/ADDED. Each undirected edge appears once in each direction, and
    rows are sorted by neighbour index (deterministic iteration)."""

    ids: npt.NDArray[np.int64]
    positions: npt.NDArray[np.float64]
    indptr: npt.NDArray[np.int64]
    indices: npt.NDArray[np.int64]
    weights: npt.NDArray[np.float64]
    kinds: npt.NDArray[np.uint8]
    stats: dict[str, int] = field(default_factory=dict)

    @property
    def node_count(self) -> int:
        return int(self.ids.shape[0])

    @property
    def edge_count(self) -> int:
        """Undirected edges."""
        return int(self.indices.shape[0] // 2)

    @cached_property
    def _index_of(self) -> dict[int, int]:
        return {int(v): i for i, v in enumerate(self.ids.tolist())}

    def index(self, node_id: int) -> int:
        """Array index of a vertex id (KeyError when the id is not a node)."""
        return self._index_of[node_id]

    def has_node(self, node_id: int) -> bool:
        return node_id in self._index_of

    def neighbours(self, index: int) -> npt.NDArray[np.int64]:
        return self.indices[self.indptr[index] : self.indptr[index + 1]]
