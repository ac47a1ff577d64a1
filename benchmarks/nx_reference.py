"""An independent, obviously-correct reference of navlang's path semantics, on networkx.

It walks the motion-command graph with the same visit-count rules as Algorithm 2 but shares no
code with `navlang.compile`: the roadmap is an `nx.Graph` whose weights are recomputed from
positions, searches are `nx.dijkstra_path` with a weight function hiding the blocked edges,
avoided sets and turn angles are computed from scratch in plain Python. The differential test
compares it with the compiler; the benchmark uses it as the baseline.

It stops at the first error and returns its code (the compiler continues and reports more).

Round 2: `wait` and `do` record their seconds at the current waypoint; `visit` tries every
permutation of its names (so only small lists are practical) and takes the first shortest one
in the listed order; `duration` applies the time model to the whole waypoint list at once.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import networkx as nx

from navlang.lang.motion import Kind, MotionGraph

Edge = frozenset[int]
MIN_MOVE = 1e-9


@dataclass
class RefSegment:
    command: str
    start: int
    end: int
    length: float
    blocked: frozenset[Edge]


@dataclass
class RefTurn:
    """A turn applied at path index `at` towards `side` ("left"/"right"); it constrains the
    segment numbered `segment` (the next search)."""

    at: int
    side: str
    segment: int


@dataclass
class RefResult:
    nodes: list[int] = field(default_factory=list)
    segments: list[RefSegment] = field(default_factory=list)
    turns: list[RefTurn] = field(default_factory=list)
    # (waypoint index, seconds) of each `wait` and `do`, in the order they ran.
    actions: list[tuple[int, float]] = field(default_factory=list)
    # The order each `visit` chose, one list of names per execution.
    visits: list[list[str]] = field(default_factory=list)
    error: str | None = None
    # Seconds of the whole path under the time model (filled in by `run`).
    duration: float = 0.0

    @property
    def length(self) -> float:
        return sum(s.length for s in self.segments)


_ROUND_2 = (Kind.WAIT, Kind.DO, Kind.VISIT)


@dataclass(frozen=True)
class _Command:
    """What a search needs to know of the command it runs for."""

    text: str
    kind: Kind


class _Failed(Exception):
    def __init__(self, code: str) -> None:
        self.code = code


def roadmap_graph(
    ids: Sequence[int], positions: Sequence[Sequence[float]], edges: Sequence[tuple[int, int]]
) -> nx.Graph:
    """The roadmap with vertex ids as nodes, `pos` attributes and Euclidean `weight`s."""
    g = nx.Graph()
    for vid, p in zip(ids, positions, strict=True):
        g.add_node(int(vid), pos=tuple(float(c) for c in p))
    for a, b in edges:
        g.add_edge(int(a), int(b), weight=math.dist(g.nodes[a]["pos"], g.nodes[b]["pos"]))
    return g


def run(
    graph: MotionGraph,
    roadmap: nx.Graph,
    landmarks: Mapping[str, int],
    *,
    up: Sequence[float] = (0.0, 0.0, 1.0),
    min_angle: float = 30.0,
    max_angle: float = 150.0,
    start_from: int | None = None,
    max_steps: int = 100_000,
    actions: Mapping[str, float] | None = None,
    speed: float = 0.5,
    turn_rate: float = 90.0,
) -> RefResult:
    walker = _Walker(graph, roadmap, landmarks, up, min_angle, max_angle, start_from)
    walker.actions = dict(actions or {})
    try:
        walker.walk(max_steps)
        if not walker.result.nodes:
            raise _Failed("E512")
    except _Failed as failed:
        walker.result.error = failed.code
    result = walker.result
    result.duration = walker.driving_time(speed, turn_rate) + sum(t for _, t in result.actions)
    return result


class _Walker:
    def __init__(
        self,
        graph: MotionGraph,
        roadmap: nx.Graph,
        landmarks: Mapping[str, int],
        up: Sequence[float],
        min_angle: float,
        max_angle: float,
        start_from: int | None,
    ) -> None:
        self.m = graph
        self.g = roadmap
        self.landmarks = landmarks
        norm = math.sqrt(sum(c * c for c in up))
        self.up = tuple(c / norm for c in up)
        self.min_angle, self.max_angle = min_angle, max_angle
        self.start_from = start_from
        self.result = RefResult()
        self.current: int | None = None
        self.pending: set[Edge] = set()
        self.pending_avoided: list[set[int]] = []
        self.scopes: list[tuple[set[Edge], set[int]]] = []
        self.visits: dict[int, int] = {}
        self.actions: dict[str, float] = {}

    def walk(self, max_steps: int) -> None:
        by_id = {n.id: n for n in self.m.nodes}
        out: dict[int, list] = {}
        for e in self.m.edges:
            out.setdefault(e.source, []).append(e)
        now = self.m.entry
        commands = idle = 0
        while now is not None:
            node = by_id[now]
            self.visits[now] = self.visits.get(now, 0) + 1
            if node.kind.is_search or node.kind.is_edit or node.kind in _ROUND_2:
                commands, idle = commands + 1, 0
            else:
                idle += 1
            if commands > max_steps or idle > max_steps:
                raise _Failed("E508")
            self.command(node)
            if node.kind is Kind.STOP:
                return
            true = [
                e
                for e in out.get(now, [])
                if e.condition is None
                or e.condition.op.holds(self.visits.get(e.condition.node, 0), e.condition.value)
            ]
            if len(true) > 1:
                raise _Failed("E509")
            if not true:
                return
            for r in true[0].resets:
                self.visits[r] = 0
            now = true[0].target

    def node_of(self, name: str | None) -> int:
        if name not in self.landmarks:
            raise _Failed("E510")
        return self.landmarks[name]

    def command(self, node) -> None:  # type: ignore[no-untyped-def]
        kind = node.kind
        if kind.is_search:
            self.search(node)
        elif kind is Kind.AVOID:
            avoided = self.avoided(node)
            self.pending |= self.touching(avoided)
            self.pending_avoided.append(avoided)
        elif kind is Kind.AVOID_BEGIN:
            avoided = self.avoided(node)
            self.scopes.append((self.touching(avoided), avoided))
        elif kind is Kind.AVOID_END:
            self.scopes.pop()
        elif kind in (Kind.LEFT, Kind.RIGHT):
            self.turn(node, "left" if kind is Kind.LEFT else "right")
        elif kind in (Kind.WAIT, Kind.DO):
            seconds = node.duration if kind is Kind.WAIT else self.actions.get(node.action)
            if seconds is None:
                raise _Failed("E530")
            if self.current is None:
                raise _Failed("E511")
            self.result.actions.append((len(self.result.nodes) - 1, float(seconds)))
        elif kind is Kind.VISIT:
            self.visit(node)

    def visit(self, node) -> None:  # type: ignore[no-untyped-def]
        """Every permutation, lengths from plain Dijkstra runs; then the legs as searches.
        The pending edits are for the first leg that moves (docs/language.md): a listed
        landmark where the robot stands is reached without moving and leaves them in force."""
        targets = [self.node_of(name) for name in node.targets]
        if self.current is None:
            raise _Failed("E511")
        scoped_edges: set[Edge] = set()
        for edges, nodes in self.scopes:
            scoped_edges |= edges
            if any(t in nodes for t in targets):
                raise _Failed("E507")
        here = self.current

        def lengths(source: int, blocked: set[Edge]) -> dict[int, float]:
            def weight(a: int, b: int, data: dict[str, float]) -> float | None:
                return None if frozenset((a, b)) in blocked else data["weight"]

            return nx.single_source_dijkstra_path_length(self.g, source, weight=weight)

        first = lengths(here, self.pending | scoped_edges)
        later = {t: lengths(t, scoped_edges) for t in set(targets)}
        tours = []
        for order in itertools.permutations(range(len(targets))):
            total, at = 0.0, None
            for j in order:
                t = targets[j]
                if at is not None:
                    total += later[at].get(t, math.inf)
                elif t != here:  # the first leg that moves
                    if any(t in a for a in self.pending_avoided):
                        total = math.inf
                    total += first.get(t, math.inf)
                at = t if at is not None or t != here else None
            tours.append((total, order))
        best = min((total for total, _ in tours), default=math.inf)
        if not math.isfinite(best):
            raise _Failed("E532")
        limit = best + 1e-9 * max(1.0, best)
        chosen = next(order for total, order in tours if total <= limit)
        self.result.visits.append([node.targets[j] for j in chosen])
        for j in chosen:
            if targets[j] == self.current and self.pending:
                start = len(self.result.nodes) - 1
                self.result.segments.append(RefSegment(node.text, start, start, 0.0, frozenset()))
            else:
                self.go(node.text, targets[j])

    def avoided(self, node) -> set[int]:  # type: ignore[no-untyped-def]
        centre = self.node_of(node.landmark)
        radius = node.radius or 0.0
        c = self.g.nodes[centre]["pos"]
        avoided = {v for v, p in self.g.nodes(data="pos") if math.dist(p, c) <= radius}
        if self.current is not None and self.current in avoided:
            raise _Failed("E506")
        return avoided

    def touching(self, nodes: set[int]) -> set[Edge]:
        return {frozenset((a, b)) for a in nodes for b in self.g.neighbors(a)}

    def search(self, node) -> None:  # type: ignore[no-untyped-def]
        target = self.node_of(node.landmark)
        self.go(node.text, target, node.kind)

    def go(self, text: str, target: int, kind: Kind = Kind.VISIT) -> None:
        """One search from the current node to `target` under the edits in force."""
        node = _Command(text, kind)
        result = self.result
        if self.current is None and node.kind is Kind.START:
            if self.start_from is None:
                self.pending, self.pending_avoided = set(), []
                self.current = target
                result.nodes.append(target)
                result.segments.append(RefSegment(node.text, 0, 0, 0.0, frozenset()))
                return
            self.current = self.start_from
            result.nodes.append(self.start_from)
        if self.current is None:
            raise _Failed("E511")
        blocked = set(self.pending)
        avoided = [*self.pending_avoided]
        for edges, nodes in self.scopes:
            blocked |= edges
            avoided.append(nodes)
        self.pending, self.pending_avoided = set(), []
        if any(target in a for a in avoided):
            raise _Failed("E507")
        start = len(result.nodes) - 1
        if target == self.current:
            result.segments.append(RefSegment(node.text, start, start, 0.0, frozenset(blocked)))
            return

        # A weight function returning None hides an edge (networkx's own way to block edges).
        def weight(a: int, b: int, data: dict[str, float]) -> float | None:
            return None if frozenset((a, b)) in blocked else data["weight"]

        try:
            route = nx.dijkstra_path(
                self.g, self.current, target, weight=weight if blocked else "weight"
            )
        except nx.NetworkXNoPath:
            try:
                nx.dijkstra_path(self.g, self.current, target, weight="weight")
            except nx.NetworkXNoPath:
                raise _Failed("E501") from None
            raise _Failed("E502") from None
        length = 0.0
        for a, b in itertools.pairwise(route):
            length += self.g.edges[a, b]["weight"]
        result.nodes.extend(route[1:])
        result.segments.append(
            RefSegment(node.text, start, len(result.nodes) - 1, length, frozenset(blocked))
        )
        self.current = target

    def driving_time(self, speed: float, turn_rate: float) -> float:
        """Edge lengths over `speed`, plus |heading change| over `turn_rate` at each waypoint
        after the first move that has a direction."""
        pos = self.g.nodes
        seconds = 0.0
        heading = None
        for a, b in itertools.pairwise(self.result.nodes):
            seconds += self.g.edges[a, b]["weight"] / speed
            move = self.flat(pos[a]["pos"], pos[b]["pos"])
            if math.hypot(*move) <= MIN_MOVE:
                continue
            if heading is not None:
                seconds += abs(self.angle(heading, move)) / turn_rate
            heading = move
        return seconds

    def angle(self, h: Sequence[float], v: Sequence[float]) -> float:
        """Signed angle from h to v about `up`, in degrees."""
        u = self.up
        cross = (h[1] * v[2] - h[2] * v[1], h[2] * v[0] - h[0] * v[2], h[0] * v[1] - h[1] * v[0])
        sin = sum(cross[i] * u[i] for i in range(3))
        cos = sum(h[i] * v[i] for i in range(3))
        return math.degrees(math.atan2(sin, cos))

    def flat(self, a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float]:
        d = [b[i] - a[i] for i in range(3)]
        along = sum(d[i] * self.up[i] for i in range(3))
        return (d[0] - along * self.up[0], d[1] - along * self.up[1], d[2] - along * self.up[2])

    def turn(self, node, side: str) -> None:  # type: ignore[no-untyped-def]
        at = self.node_of(node.landmark)
        if self.current is None:
            raise _Failed("E505")
        if self.current != at:
            raise _Failed("E504")
        pos = self.g.nodes
        path = self.result.nodes
        heading = None
        for i in range(len(path) - 1, 0, -1):
            move = self.flat(pos[path[i - 1]]["pos"], pos[path[i]]["pos"])
            if math.hypot(*move) > MIN_MOVE:
                heading = move
                break
        if heading is None:
            raise _Failed("E505")
        keep, drop = [], []
        for n in self.g.neighbors(at):
            v = self.flat(pos[at]["pos"], pos[n]["pos"])
            angle = self.angle(heading, v) if math.hypot(*v) > MIN_MOVE else None
            ok = angle is not None and (
                self.min_angle <= angle <= self.max_angle
                if side == "left"
                else -self.max_angle <= angle <= -self.min_angle
            )
            (keep if ok else drop).append(n)
        if not keep:
            raise _Failed("E503")
        self.pending |= {frozenset((at, n)) for n in drop}
        self.result.turns.append(RefTurn(len(path) - 1, side, len(self.result.segments)))
