"""AST -> the motion-command graph M (see `navlang.lang.motion` for its execution model)."""

from __future__ import annotations

from collections import deque

from navlang.lang.ast import (
    Avoid,
    AvoidBlock,
    Budget,
    Command,
    Do,
    Loop,
    Program,
    Statement,
    Visit,
    Wait,
    head_text,
    walk,
)
from navlang.lang.motion import Condition, Edge, Kind, MotionGraph, Node, Op


def lower(program: Program) -> MotionGraph:
    """Nodes in source order (a block's head before its body, an avoid's end after it); node
    text is the command as `navlang fmt` writes it. Expects a program without errors (loop
    counts whole and at least 1)."""
    ids: dict[int, int] = {}  # id(statement) -> node id of its entry
    ends: dict[int, int] = {}  # id(avoid block) -> node id of its avoid_end
    nodes: list[Node] = []
    heads: list[tuple[int, ...]] = [()]  # per open block: the enclosing loop heads inside it
    open_blocks: list[tuple[AvoidBlock | Loop, int]] = []  # (block, depth of its body)
    file = program.span.file

    def close_until(depth: int) -> None:
        while open_blocks and open_blocks[-1][1] > depth:
            block, _ = open_blocks.pop()
            heads.pop()
            if isinstance(block, AvoidBlock):
                begin = ids[id(block)]
                ends[id(block)] = len(nodes)
                end = Node(
                    len(nodes), Kind.AVOID_END, block.close, ">", scope=begin, loops=heads[-1]
                )
                nodes.append(end)

    for statement, depth in walk(program.statements):
        close_until(depth)
        node_id = len(nodes)
        ids[id(statement)] = node_id
        nodes.append(_node(node_id, statement, heads[-1]))
        if isinstance(statement, AvoidBlock | Loop):
            open_blocks.append((statement, depth + 1))
            heads.append(heads[-1] + (node_id,) if isinstance(statement, Loop) else heads[-1])
    close_until(0)

    edges: list[Edge] = []
    # Successor of each statement list's items: the next item, else the list's continuation.
    work: deque[tuple[tuple[Statement, ...], int | None]] = deque([(program.statements, None)])
    while work:
        items, after = work.popleft()
        for index, statement in enumerate(items):
            succ = ids[id(items[index + 1])] if index + 1 < len(items) else after
            here = ids[id(statement)]
            if isinstance(statement, Loop):
                count = int(statement.count.text)
                body = ids[id(statement.body[0])] if statement.body else here
                edges.append(Edge(here, body, Condition(here, Op.LE, count)))
                if succ is not None:
                    edges.append(Edge(here, succ, Condition(here, Op.GT, count), resets=(here,)))
                work.append((statement.body, here))
            elif isinstance(statement, AvoidBlock):
                end = ends[id(statement)]
                edges.append(Edge(here, ids[id(statement.body[0])] if statement.body else end))
                if succ is not None:
                    edges.append(Edge(end, succ))
                work.append((statement.body, end))
            elif succ is not None:
                edges.append(Edge(here, succ))
    edges.sort(key=lambda e: (e.source, e.target))
    return MotionGraph(file, 0 if nodes else None, tuple(nodes), tuple(edges))


def _node(node_id: int, statement: Statement, loops: tuple[int, ...]) -> Node:
    text = head_text(statement)
    if isinstance(statement, Command):
        landmark = statement.landmark.text
        return Node(node_id, statement.kind, statement.span, text, landmark, loops=loops)
    if isinstance(statement, Loop):
        count = int(statement.count.text)
        return Node(node_id, Kind.LOOP, statement.head, text, count=count, loops=loops)
    if isinstance(statement, Wait | Budget):
        kind = Kind.WAIT if isinstance(statement, Wait) else Kind.BUDGET
        seconds = statement.duration.seconds
        return Node(node_id, kind, statement.span, text, duration=seconds, loops=loops)
    if isinstance(statement, Do):
        action = statement.action.text
        return Node(node_id, Kind.DO, statement.span, text, action=action, loops=loops)
    if isinstance(statement, Visit):
        targets = tuple(n.text for n in statement.landmarks)
        return Node(node_id, Kind.VISIT, statement.span, text, targets=targets, loops=loops)
    simple = isinstance(statement, Avoid)
    return Node(
        node_id,
        Kind.AVOID if simple else Kind.AVOID_BEGIN,
        statement.span if isinstance(statement, Avoid) else statement.head,
        text,
        statement.landmark.text,
        radius=statement.radius.value if statement.radius else None,
        loops=loops,
    )


def unused_edits(graph: MotionGraph) -> list[Node]:
    """Edit nodes from which no move (`go to`, `stop at`, `visit`) can be reached."""
    into: dict[int, list[int]] = {}
    for edge in graph.edges:
        into.setdefault(edge.target, []).append(edge.source)
    reaches = {n.id for n in graph.nodes if n.kind.is_move}
    frontier = list(reaches)
    while frontier:
        for source in into.get(frontier.pop(), ()):
            if source not in reaches:
                reaches.add(source)
                frontier.append(source)
    return [n for n in graph.nodes if n.kind.is_edit and n.id not in reaches]
