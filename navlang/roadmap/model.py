"""The roadmap R as arrays: node positions and a symmetric CSR adjacency with edge kinds.

Row i of the CSR lists the neighbours of node index i; `ids[i]` is the pose graph's vertex
id of that node. Indices are internal: everything user-facing speaks in vertex ids.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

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

    def entries(self, index: int) -> npt.NDArray[np.int64]:
        """CSR entry positions of row `index` (its outgoing direction of every edge)."""
        return np.arange(self.indptr[index], self.indptr[index + 1], dtype=np.int64)

    @cached_property
    def rows(self) -> npt.NDArray[np.int64]:
        """Row (source node index) of every CSR entry."""
        return np.repeat(np.arange(self.node_count, dtype=np.int64), np.diff(self.indptr))

    @cached_property
    def longest_edge(self) -> float:
        return float(self.weights.max()) if self.weights.size else 0.0

    @cached_property
    def entry_keys(self) -> npt.NDArray[np.int64]:
        """`row * n + column` of every entry: ascending, because rows are sorted and each
        row's columns are sorted, so `searchsorted` finds an entry from its two nodes."""
        return self.rows * np.int64(max(self.node_count, 1)) + self.indices

    def entry_key(
        self, a: npt.NDArray[np.int64], b: npt.NDArray[np.int64]
    ) -> npt.NDArray[np.int64]:
        return np.asarray(a, dtype=np.int64) * np.int64(max(self.node_count, 1)) + b

    @cached_property
    def mates(self) -> npt.NDArray[np.int64]:
        """`mates[e]` is the CSR position of the reverse direction of entry `e`."""
        reverse = self.entry_key(self.indices, self.rows)
        return np.searchsorted(self.entry_keys, reverse).astype(np.int64)

    @cached_property
    def csgraph(self) -> Any:
        """A scipy CSR matrix over a private copy of the weights, for the search: it may set
        entries to inf for one search and restores them (`navlang.roadmap.search`). Explicit
        zeros are kept, and scipy's csgraph treats them as zero-length edges."""
        from scipy.sparse import csr_matrix

        n = self.node_count
        return csr_matrix(
            (self.weights.copy(), self.indices.astype(np.int32), self.indptr.astype(np.int32)),
            shape=(n, n),
        )

    def edge_arrays(
        self,
    ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.uint8]]:
        """Each undirected edge once as (a, b, kind) index arrays with a < b, sorted by (a, b)."""
        upper = self.rows < self.indices
        return self.rows[upper], self.indices[upper], self.kinds[upper]
