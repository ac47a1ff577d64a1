"""Hand-built inputs for executor tests: roadmaps from edge lists, worlds from landmark maps,
motion graphs from statement trees (lowered as navlang/lang/motion.py's docstring says)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from navlang.lang.motion import Condition, Edge, Kind, MotionGraph, Node, Op
from navlang.roadmap.model import Roadmap
from navlang.source import Span
from navlang.world.model import Landmark, PoseGraph, World
from navlang.world.settings import ActionSpec, TurnParams, WorldConfig

PROGRAM = "prog.nav"


def make_roadmap(
    positions: Sequence[Sequence[float]],
    edges: Sequence[tuple[int, int]],
    ids: Sequence[int] | None = None,
) -> Roadmap:
    """A roadmap over node indices 0..n-1 (`edges` as index pairs, duplicates dropped)."""
    pos = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    n = pos.shape[0]
    vid = np.asarray(ids if ids is not None else range(n), dtype=np.int64)
    pairs = {(min(a, b), max(a, b)) for a, b in edges if a != b}
    directed = sorted({(a, b) for a, b in pairs} | {(b, a) for a, b in pairs})
    rows = np.array([a for a, _ in directed], dtype=np.int64)
    cols = np.array([b for _, b in directed], dtype=np.int64)
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.add.at(indptr, rows + 1, 1)
    indptr = np.cumsum(indptr)
    d = pos[rows] - pos[cols] if rows.size else np.zeros((0, 3))
    weights = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])
    return Roadmap(
        ids=vid,
        positions=pos,
        indptr=indptr,
        indices=cols,
        weights=weights.astype(np.float64),
        kinds=np.zeros(cols.shape[0], dtype=np.uint8),
    )


def make_world(
    landmarks: Mapping[str, int],
    *,
    up: tuple[float, float, float] = (0.0, 0.0, 1.0),
    turns: TurnParams | None = None,
    frame: str = "map",
    actions: Mapping[str, float] | None = None,
) -> World:
    """A world whose landmarks sit on the given vertex ids (no files behind it); `actions`
    maps action names to their durations in seconds."""
    config = WorldConfig(
        path=Path("world/world.toml"),
        posegraph=Path("world/poses.g2o"),
        frame=frame,
        turns=turns or TurnParams(),
        actions=tuple(ActionSpec(n, d, written=n) for n, d in (actions or {}).items()),
    )
    empty = np.zeros(0, dtype=np.int64)
    posegraph = PoseGraph(Path("world/poses.g2o"), empty, np.zeros((0, 3)), np.zeros((0, 2)))
    marks = {name: Landmark(name, node, i + 1) for i, (name, node) in enumerate(landmarks.items())}
    return World(config, posegraph, marks, up=up)


# --- statement trees -> MotionGraph ---------------------------------------------------------


@dataclass(frozen=True)
class S:
    """A statement: kind is a Kind (or "loop"/"scope"), with landmark/radius/count/body;
    `seconds` for `wait`, `landmark` is the action of `do`, `targets` the names of `visit`."""

    kind: str
    landmark: str | None = None
    radius: float | None = None
    count: int | None = None
    body: tuple[S, ...] = ()
    seconds: float | None = None
    targets: tuple[str, ...] = ()


def start(landmark: str) -> S:
    return S("start at", landmark)


def go(landmark: str) -> S:
    return S("go to", landmark)


def stop(landmark: str) -> S:
    return S("stop at", landmark)


def avoid(landmark: str, r: float | None = None, body: Sequence[S] | None = None) -> S:
    return S("scope" if body is not None else "avoid", landmark, radius=r, body=tuple(body or ()))


def left(landmark: str) -> S:
    return S("left at", landmark)


def right(landmark: str) -> S:
    return S("right at", landmark)


def loop(n: int, body: Sequence[S]) -> S:
    return S("loop", count=n, body=tuple(body))


def wait(seconds: float) -> S:
    return S("wait", seconds=seconds)


def do(action: str) -> S:
    return S("do", action)


def visit(*targets: str) -> S:
    return S("visit", targets=tuple(targets))


def source_text(stmts: Sequence[S], indent: str = "") -> str:
    """The program as navlang text, one statement per line (blocks open on their line)."""
    out = []
    for s in stmts:
        if s.kind == "loop":
            out.append(f"{indent}loop {s.count} <")
            out.append(source_text(s.body, indent + "  ").rstrip("\n"))
            out.append(f"{indent}>")
        elif s.kind == "scope":
            out.append(f"{indent}{_avoid_text(s)} <")
            out.append(source_text(s.body, indent + "  ").rstrip("\n"))
            out.append(f"{indent}>")
        else:
            out.append(indent + _text(s))
    return "\n".join(line for line in out if line) + "\n"


def _text(s: S) -> str:
    """A statement without a block as navlang writes it."""
    if s.kind == "avoid":
        return _avoid_text(s)
    if s.kind == "wait":
        return f"wait {s.seconds:g} s"
    if s.kind == "visit":
        return "visit " + ", ".join(s.targets)
    return f"{s.kind} {s.landmark}"


def _avoid_text(s: S) -> str:
    return f"avoid {s.landmark}" + (f" within {s.radius:g} m" if s.radius else "")


class _Lowering:
    def __init__(self) -> None:
        self.nodes: list[Node] = []
        self.edges: list[Edge] = []
        self.line = 0

    def node(self, kind: Kind, text: str, indent: int, loops: tuple[int, ...], **kw: object) -> int:
        self.line += 1
        span = Span(PROGRAM, self.line, indent + 1, self.line, indent + 1 + len(text))
        nid = len(self.nodes)
        self.nodes.append(Node(nid, kind, span, text, loops=loops, **kw))  # type: ignore[arg-type]
        return nid

    def block(
        self, stmts: Sequence[S], indent: int, loops: tuple[int, ...]
    ) -> tuple[int | None, list[tuple[int, Condition | None, tuple[int, ...]]]]:
        """Lower a statement list; returns its first node and its dangling exits."""
        first: int | None = None
        exits: list[tuple[int, Condition | None, tuple[int, ...]]] = []

        def enter(nid: int) -> None:
            nonlocal first, exits
            if first is None:
                first = nid
            for src, cond, resets in exits:
                self.edges.append(Edge(src, nid, cond, resets))
            exits = []

        for s in stmts:
            if s.kind == "loop":
                head = self.node(Kind.LOOP, f"loop {s.count}", indent, loops, count=s.count)
                enter(head)
                body_first, body_exits = self.block(s.body, indent + 2, (*loops, head))
                self.line += 1  # the closing `>`
                within = Condition(head, Op.LE, s.count or 0)
                self.edges.append(
                    Edge(head, body_first if body_first is not None else head, within)
                )
                for src, cond, resets in body_exits:
                    self.edges.append(Edge(src, head, cond, resets))
                exits = [(head, Condition(head, Op.GT, s.count or 0), (head,))]
            elif s.kind == "scope":
                text = _avoid_text(s)
                begin = self.node(
                    Kind.AVOID_BEGIN, text, indent, loops, landmark=s.landmark, radius=s.radius
                )
                enter(begin)
                body_first, body_exits = self.block(s.body, indent + 2, loops)
                end = self.node(Kind.AVOID_END, ">", indent, loops, scope=begin)
                if body_first is None:
                    self.edges.append(Edge(begin, end))
                else:
                    self.edges.append(Edge(begin, body_first))
                    for src, cond, resets in body_exits:
                        self.edges.append(Edge(src, end, cond, resets))
                exits = [(end, None, ())]
            else:
                kind = Kind(s.kind)
                fields: dict[str, object] = {"landmark": s.landmark, "radius": s.radius}
                if kind is Kind.WAIT:
                    fields = {"duration": s.seconds}
                elif kind is Kind.DO:
                    fields = {"action": s.landmark}
                elif kind is Kind.VISIT:
                    fields = {"targets": s.targets}
                nid = self.node(kind, _text(s), indent, loops, **fields)
                enter(nid)
                exits = [(nid, None, ())]
        return first, exits


def lower(stmts: Sequence[S], program: str = PROGRAM) -> MotionGraph:
    lowering = _Lowering()
    entry, _ = lowering.block(stmts, 0, ())
    return MotionGraph(program, entry, tuple(lowering.nodes), tuple(lowering.edges))
