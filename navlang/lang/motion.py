"""The motion-command graph M (paper Sec. III-B): the contract between front end and compiler.

Nodes are commands with source spans. Edges carry an optional condition on a node's visit
count (visits since that node's last reset) and a list of nodes whose counters are reset when
the edge is taken. Loops are lowered to a `loop` head node: the head is visited once per
iteration plus once on exit, so `visits(head) <= count` selects the body and `> count` the exit
edge, which resets the head (nested loops then behave as nested for-loops).

Scoped avoids are lowered to a `avoid_begin` / `avoid_end` pair around their body.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from functools import cached_property

from navlang.source import Span

# `visit` orders its landmarks exactly (Held-Karp: 2^n n^2 steps, 2^n n numbers), so n stays
# small: the front end (E124), the graph reader and the executor all hold to this.
MAX_VISIT = 12


class Kind(StrEnum):
    START = "start at"
    GOTO = "go to"
    STOP = "stop at"
    AVOID = "avoid"
    LEFT = "left at"
    RIGHT = "right at"
    LOOP = "loop"
    AVOID_BEGIN = "avoid_begin"
    AVOID_END = "avoid_end"
    WAIT = "wait"
    DO = "do"
    VISIT = "visit"
    BUDGET = "budget"

    @property
    def is_search(self) -> bool:
        return self in (Kind.START, Kind.GOTO, Kind.STOP)

    @property
    def is_edit(self) -> bool:
        return self in (Kind.AVOID, Kind.LEFT, Kind.RIGHT)

    @property
    def is_move(self) -> bool:
        """A command that consumes the pending edits by moving the robot."""
        return self in (Kind.GOTO, Kind.STOP, Kind.VISIT)

    @property
    def is_timed(self) -> bool:
        """A command that only takes time where the robot stands."""
        return self in (Kind.WAIT, Kind.DO)

    @property
    def counts_as_step(self) -> bool:
        """Counted against `--max-steps` (a `budget` is a declaration, not a step)."""
        return self.is_search or self.is_edit or self.is_timed or self is Kind.VISIT


class Op(StrEnum):
    LT = "<"
    LE = "<="
    EQ = "=="
    GE = ">="
    GT = ">"

    def holds(self, left: int, right: int) -> bool:
        if self is Op.LT:
            return left < right
        if self is Op.LE:
            return left <= right
        if self is Op.EQ:
            return left == right
        if self is Op.GE:
            return left >= right
        return left > right


@dataclass(frozen=True, slots=True)
class Condition:
    """True when the visit count of `node` compares with `value` by `op`."""

    node: int
    op: Op
    value: int


@dataclass(frozen=True, slots=True)
class Node:
    """One command. `landmark` for search/edit/avoid_begin; `radius` for avoids (metres);
    `count` for loop heads; `scope` on avoid_end is the id of its avoid_begin. `loops` are the
    ids of the enclosing loop heads, outermost first (for "in iteration 2 of `loop 3`").
    `duration` (seconds) for `wait` and `budget`; `action` for `do`; `targets` for `visit`."""

    id: int
    kind: Kind
    span: Span
    text: str
    landmark: str | None = None
    radius: float | None = None
    count: int | None = None
    scope: int | None = None
    loops: tuple[int, ...] = ()
    duration: float | None = None
    action: str | None = None
    targets: tuple[str, ...] = ()


@dataclass(frozen=True, slots=True)
class Edge:
    source: int
    target: int
    condition: Condition | None = None
    resets: tuple[int, ...] = ()


@dataclass(frozen=True)
class MotionGraph:
    """`entry` is the first node (None for an empty program); a node with no true out-edge
    ends execution. `program` is the display path of the source."""

    program: str
    entry: int | None
    nodes: tuple[Node, ...]
    edges: tuple[Edge, ...]

    def node(self, node_id: int) -> Node:
        return self._by_id[node_id]

    def out_edges(self, node_id: int) -> tuple[Edge, ...]:
        return self._out.get(node_id, ())

    @cached_property
    def _by_id(self) -> dict[int, Node]:
        return {n.id: n for n in self.nodes}

    @cached_property
    def _out(self) -> dict[int, tuple[Edge, ...]]:
        out: dict[int, list[Edge]] = {}
        for edge in self.edges:
            out.setdefault(edge.source, []).append(edge)
        return {k: tuple(v) for k, v in out.items()}
