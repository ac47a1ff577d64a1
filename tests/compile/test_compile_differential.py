"""Differential property: the compiler and the networkx reference agree on random roadmaps and
random programs that use every statement (round 2's `wait`, `do` and `visit` included), on the
path, its length, its duration and the order each `visit` chose."""

from __future__ import annotations

import itertools
import math

import numpy as np
import nx_reference as ref
from compile_fixtures import (
    S,
    avoid,
    do,
    go,
    left,
    lower,
    make_roadmap,
    make_world,
    right,
    source_text,
    start,
    stop,
    visit,
    wait,
)
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from navlang.compile.execute import StartFrom, execute
from navlang.compile.explain import visit_orders
from navlang.compile.turns import turn_angle
from navlang.lang.pipeline import front_end
from navlang.source import SourceFile
from navlang.world.settings import TurnParams

NAMES = ("a", "b", "c", "d")
ACTIONS = {"photo": 3.0, "beep": 0.25}
name = st.sampled_from(NAMES)
radius = st.sampled_from([None, 0.0, 0.5, 1.5, 3.0])


def _turn_after_go() -> st.SearchStrategy[list[S]]:
    return st.tuples(name, st.booleans()).map(
        lambda t: [go(t[0]), left(t[0]) if t[1] else right(t[0])]
    )


# Weighted towards programs that compile, with every error still reachable.
simple = st.one_of(
    name.map(lambda n: [go(n)]),
    name.map(lambda n: [go(n)]),
    st.tuples(name, radius).map(lambda t: [avoid(t[0], t[1])]),
    _turn_after_go(),
    _turn_after_go(),
    name.map(lambda n: [left(n)]),
    name.map(lambda n: [right(n)]),
    st.sampled_from([0.0, 1.5, 60.0]).map(lambda t: [wait(t)]),
    st.sampled_from(sorted(ACTIONS)).map(lambda a: [do(a)]),
    st.lists(name, min_size=1, max_size=4, unique=True).map(lambda ns: [visit(*ns)]),
)


def _blocks(children: st.SearchStrategy[list[S]]) -> st.SearchStrategy[list[S]]:
    body = st.lists(children, min_size=0, max_size=3).map(lambda xs: [s for x in xs for s in x])
    return st.one_of(
        st.tuples(st.integers(1, 3), body).map(lambda t: [S("loop", count=t[0], body=tuple(t[1]))]),
        st.tuples(name, radius, body).map(lambda t: [avoid(t[0], t[1], t[2])]),
    )


statements = st.recursive(simple, _blocks, max_leaves=8)
programs = st.tuples(name, st.lists(statements, max_size=5), st.one_of(st.none(), name)).map(
    lambda t: [start(t[0]), *(s for x in t[1] for s in x), *([stop(t[2])] if t[2] else [])]
)


@st.composite
def worlds(draw: st.DrawFn) -> tuple[object, ...]:
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    n = draw(st.integers(5, 24))
    split = draw(st.booleans()) and n >= 8
    pos = rng.uniform(0.0, 10.0, (n, 3)) * np.array([1.0, 1.0, 0.3])
    if split:
        pos[n // 2 :, 0] += 100.0
    k = draw(st.integers(2, 4))
    edges = set()
    for i in range(n):
        d = np.linalg.norm(pos - pos[i], axis=1)
        for j in np.argsort(d, kind="stable")[1 : k + 1].tolist():
            edges.add((min(i, j), max(i, j)))
    ids = (rng.permutation(1000)[:n] + 1).tolist()
    picks = rng.integers(0, n, len(NAMES)).tolist()
    landmarks = {nm: ids[p] for nm, p in zip(NAMES, picks, strict=True)}
    up = draw(st.sampled_from([(0.0, 0.0, 1.0), (0.0, 0.0, 2.0), (0.3, -0.2, 1.0)]))
    return pos, sorted(edges), ids, landmarks, up


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(worlds(), programs, st.booleans(), st.booleans())
def test_compiler_matches_networkx_reference(world_data, program, use_from, front) -> None:
    pos, edges, ids, landmarks, up = world_data
    roadmap = make_roadmap(pos, edges, ids)
    turns = TurnParams(30.0, 150.0)
    world = make_world(landmarks, up=up, turns=turns, actions=ACTIONS)
    # The program lowered by the real front end from its text, or by the fixtures' lowering.
    graph = front_end(SourceFile("p.nav", source_text(program))).graph if front else lower(program)
    assert graph is not None
    start_from = None
    ref_from = None
    if use_from:
        start_from = StartFrom(0, f"node {ids[0]}")
        ref_from = ids[0]
    got = execute(graph, world, roadmap, start_from=start_from, max_steps=10_000)
    g = ref.roadmap_graph(ids, pos.tolist(), [(ids[a], ids[b]) for a, b in edges])
    want = ref.run(
        graph, g, landmarks, up=up, start_from=ref_from, max_steps=10_000, actions=ACTIONS
    )

    event(f"outcome: {want.error or 'path'}")
    errors = [d.code for d in got.diagnostics if d.severity.value == "error"]
    assert (errors[0] if errors else None) == want.error, (errors, want.error)
    if want.error is not None:
        assert got.path is None
        return
    path = got.path
    assert path is not None
    assert math.isclose(path.length, want.length, rel_tol=1e-9, abs_tol=1e-12)
    assert math.isclose(path.duration, want.duration, rel_tol=1e-9, abs_tol=1e-9)
    assert len(path.segments) == len(want.segments)
    assert [list(v.order) for v in visit_orders(path)] == want.visits
    assert [(a.waypoint, a.duration) for a in path.actions] == want.actions
    edge_set = {frozenset((ids[a], ids[b])) for a, b in edges}
    nodes = [w.node for w in path.waypoints]
    for a, b in itertools.pairwise(nodes):
        assert frozenset((a, b)) in edge_set, (a, b)
    for seg, ref_seg in zip(path.segments, want.segments, strict=True):
        used = {frozenset(p) for p in itertools.pairwise(nodes[seg.start : seg.end + 1])}
        assert not used & ref_seg.blocked
    unit = np.asarray(up) / np.linalg.norm(up)
    positions = {w.node: np.asarray(w.position) for w in path.waypoints}
    for turn in want.turns:
        k = turn.at
        if turn.segment >= len(path.segments) or path.segments[turn.segment].end == k:
            continue  # the program ended, or the next search did not move
        assert path.segments[turn.segment].start == k
        flat = [
            _flat(positions[b] - positions[a], unit) for a, b in itertools.pairwise(nodes[: k + 1])
        ]
        heading = next(v for v in reversed(flat) if np.linalg.norm(v) > 1e-9)
        angle = turn_angle(
            heading, _flat(positions[nodes[k + 1]] - positions[nodes[k]], unit), unit
        )
        assert angle is not None
        if turn.side == "left":
            assert turns.min_angle <= angle <= turns.max_angle
        else:
            assert -turns.max_angle <= angle <= -turns.min_angle


def _flat(v: np.ndarray, up: np.ndarray) -> np.ndarray:
    return v - np.dot(v, up) * up
