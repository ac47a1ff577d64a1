"""The executor on a hand-built plus-shaped roadmap: semantics and every diagnostic."""

from __future__ import annotations

from compile_fixtures import (
    avoid,
    go,
    left,
    loop,
    lower,
    make_roadmap,
    make_world,
    right,
    start,
    stop,
)

from navlang.compile.execute import StartFrom, execute
from navlang.diagnostics import Diagnostic
from navlang.lang.motion import Edge, Kind, MotionGraph, Node
from navlang.source import Span

# A corridor door(0,0) .. exit(10,0), crossed at corner(5,0) by a north-south corridor to
# north(5,5) and south(5,-5); an island far away. Ids are 100 + index.
POSITIONS = [(float(x), 0.0, 0.0) for x in range(11)]
POSITIONS += [(5.0, float(y), 0.0) for y in (1, 2, 3, 4, 5, -1, -2, -3, -4, -5)]
POSITIONS += [(50.0, 50.0, 0.0), (51.0, 50.0, 0.0)]
EDGES = [(i, i + 1) for i in range(10)]
EDGES += [(5, 11), (11, 12), (12, 13), (13, 14), (14, 15)]
EDGES += [(5, 16), (16, 17), (17, 18), (18, 19), (19, 20)]
EDGES += [(21, 22)]
IDS = [100 + i for i in range(len(POSITIONS))]
LANDMARKS = {"door": 100, "exit": 110, "corner": 105, "north": 115, "south": 120, "island": 121}

ROADMAP = make_roadmap(POSITIONS, EDGES, IDS)
WORLD = make_world(LANDMARKS)


def run(stmts, **kw):  # type: ignore[no-untyped-def]
    return execute(lower(stmts), WORLD, ROADMAP, **kw)


def codes(result) -> list[str]:  # type: ignore[no-untyped-def]
    return [d.code for d in result.diagnostics]


def only(result, code: str) -> Diagnostic:  # type: ignore[no-untyped-def]
    found = [d for d in result.diagnostics if d.code == code]
    assert len(found) == 1, result.diagnostics
    return found[0]


def test_searches_append_shortest_paths_without_repeating_the_current_node() -> None:
    result = run([start("door"), go("corner"), stop("north")])
    assert result.diagnostics == []
    path = result.path
    assert path is not None
    assert [w.node for w in path.waypoints] == [
        100,
        101,
        102,
        103,
        104,
        105,
        111,
        112,
        113,
        114,
        115,
    ]
    assert [(s.command, s.start, s.end, s.length) for s in path.segments] == [
        ("start at door", 0, 0, 0.0),
        ("go to corner", 0, 5, 5.0),
        ("stop at north", 5, 10, 5.0),
    ]
    assert path.waypoints[5].landmark == "corner" and path.waypoints[4].landmark is None
    assert path.length == 10.0


def test_stop_ends_the_program() -> None:
    result = run([start("door"), stop("corner"), go("exit")])
    assert result.path is not None and result.path.waypoints[-1].node == 105


def test_left_and_right_pick_the_exit_relative_to_the_heading() -> None:
    # Arriving at corner heading +x: left is north (+y), right is south (-y).
    result = run([start("door"), go("corner"), left("corner"), stop("north")])
    assert result.path is not None and result.path.length == 10.0
    result = run([start("door"), go("corner"), right("corner"), stop("south")])
    assert result.path is not None
    assert [w.node for w in result.path.waypoints][6] == 116
    assert result.path.length == 10.0
    # Only the north arm is left open, and it is a dead end: the turn cut the way east.
    result = run([start("door"), go("corner"), left("corner"), go("exit")])
    d = only(result, "E502")
    assert "`left at corner` at 3:1 cuts every route" in d.message


def test_turn_blocks_only_for_the_next_search() -> None:
    result = run([start("door"), go("corner"), right("corner"), go("south"), go("north")])
    assert result.path is not None
    assert result.path.segments[-1].length == 10.0


def test_left_at_uses_the_up_vector() -> None:
    # Upside down: counter-clockwise about -z is clockwise seen from above.
    world = make_world(LANDMARKS, up=(0.0, 0.0, -1.0))
    result = execute(
        lower([start("door"), go("corner"), left("corner"), stop("south")]), world, ROADMAP
    )
    assert result.path is not None and result.path.length == 10.0


def test_avoid_blocks_the_next_search_only() -> None:
    # Avoiding corner cuts door from exit: the error names the avoid.
    result = run([start("door"), avoid("corner"), go("exit")])
    assert codes(result) == ["E502"]
    d = only(result, "E502")
    assert "`avoid corner` at 2:1 cuts every route" in d.message
    assert [label.span.line for label in d.secondary] == [2]
    assert result.path is None
    result = run([start("door"), avoid("north"), go("exit"), go("north")])
    assert result.diagnostics == [] and result.path is not None


def test_scoped_avoid_applies_to_every_search_in_its_body() -> None:
    result = run([start("door"), avoid("south", 0.5, [go("exit"), go("corner")]), go("south")])
    assert result.diagnostics == []
    result = run([start("door"), avoid("corner", None, [go("north")])])
    assert codes(result) == ["E502"]


def test_avoid_within_radius_uses_3d_distance() -> None:
    result = run([start("door"), avoid("exit", 2.0), go("exit")])
    d = only(result, "E507")
    assert "`exit` is inside the area avoided by `avoid exit within 2 m`" in d.message


def test_loops_repeat_their_body_and_errors_name_the_iteration() -> None:
    result = run([start("door"), loop(3, [go("exit"), go("door")])])
    assert result.path is not None
    assert [s.iterations for s in result.path.segments] == [(), (1,), (1,), (2,), (2,), (3,), (3,)]
    assert result.path.length == 60.0
    result = run([start("door"), loop(2, [loop(3, [go("exit"), left("exit"), go("door")])])])
    d = only(result, "E503")
    assert d.notes[0] == "in iteration 1 of `loop 3` at 3:3, iteration 1 of `loop 2` at 2:1"


def test_no_path_between_components_gives_their_sizes() -> None:
    result = run([start("door"), go("island")])
    d = only(result, "E501")
    assert (
        d.message == "no path from `door` to `island`: they are in different parts of the roadmap"
    )
    assert "in a part of 21 nodes" in d.notes[0] and "in one of 2 nodes" in d.notes[0]
    assert "the roadmap has 2 separate parts" in d.notes[0]


def test_turn_errors() -> None:
    result = run([start("door"), go("exit"), left("exit")])
    d = only(result, "E503")
    assert d.message == "cannot turn left at `exit`"
    assert d.notes == (
        "exits at `exit`, angles counter-clockwise from the heading: node 109 at 180.0° (behind)",
    )
    result = run([start("door"), left("corner")])
    d = only(result, "E504")
    assert d.help == "add `go to corner` before it"
    result = run([start("corner"), left("corner")])
    assert codes(result) == ["E505"]
    result = run([start("door"), go("corner"), go("corner"), left("corner")])
    assert codes(result) == ["W501"] and result.path is not None  # heading survives


def test_turn_impossible_suggests_the_other_side() -> None:
    bend = make_roadmap([(0, 0, 0), (1, 0, 0), (1, 1, 0), (1, 0, 0)], [(0, 1), (1, 2), (1, 3)])
    world = make_world({"a": 0, "b": 1})
    result = execute(lower([start("a"), go("b"), right("b")]), world, bend)
    d = only(result, "E503")
    assert d.notes == (
        "exits at `b`, angles counter-clockwise from the heading: node 0 at 180.0° (behind), "
        "node 2 at 90.0° (left), node 3 (same position)",
    )
    assert d.help == "`left at b` is possible"


def test_avoid_where_the_robot_stands() -> None:
    result = run([start("door"), avoid("door"), go("exit")])
    assert codes(result) == ["E506"]
    result = run([start("door"), avoid("door", 0.5, [go("exit")])])
    assert codes(result) == ["E506"]


def test_already_there_is_a_zero_length_segment_and_a_warning() -> None:
    result = run([start("door"), go("door")])
    assert codes(result) == ["W501"]
    assert result.path is not None
    assert result.path.segments[-1].start == result.path.segments[-1].end == 0


def test_errors_do_not_stop_the_checking_of_later_statements() -> None:
    # After a failed search the robot is taken to be at its target, heading unknown.
    result = run([start("door"), go("island"), go("door"), go("corner"), left("north")])
    assert codes(result) == ["E501", "E501", "E504"]
    result = run([start("door"), go("island"), left("island"), go("exit")])
    assert codes(result) == ["E501", "E501"]


def test_start_from_searches_to_the_start_landmark() -> None:
    result = run([start("corner"), stop("exit")], start_from=StartFrom(0, "`door`", "door"))
    assert result.path is not None
    assert result.path.segments[0].length == 5.0 and result.path.waypoints[0].landmark == "door"
    assert result.path.length == 10.0


def _node(nid: int, kind: Kind, text: str, line: int, **kw) -> Node:  # type: ignore[no-untyped-def]
    return Node(nid, kind, Span("g.nav", line, 1, line, 1 + len(text)), text, **kw)


def test_ambiguous_transitions_are_an_invalid_motion_command_sequence() -> None:
    nodes = (
        _node(0, Kind.START, "start at door", 1, landmark="door"),
        _node(1, Kind.GOTO, "go to exit", 2, landmark="exit"),
        _node(2, Kind.GOTO, "go to north", 3, landmark="north"),
    )
    graph = MotionGraph("g.nav", 0, nodes, (Edge(0, 1), Edge(0, 2)))
    result = execute(graph, WORLD, ROADMAP)
    d = only(result, "E509")
    assert d.message.startswith(
        "invalid motion command sequence: 2 transitions out of `start at door`"
    )
    assert result.path is None


def test_cycles_hit_the_step_budget() -> None:
    nodes = (
        _node(0, Kind.START, "start at door", 1, landmark="door"),
        _node(1, Kind.GOTO, "go to exit", 2, landmark="exit"),
        _node(2, Kind.GOTO, "go to door", 3, landmark="door"),
    )
    graph = MotionGraph("g.nav", 0, nodes, (Edge(0, 1), Edge(1, 2), Edge(2, 1)))
    result = execute(graph, WORLD, ROADMAP, max_steps=50)
    assert codes(result) == ["E508"]
    assert "more than 50 steps" in result.diagnostics[0].message
    empty_cycle = MotionGraph(
        "g.nav", 0, (nodes[0], _node(1, Kind.LOOP, "loop 3", 2, count=3)), (Edge(0, 1), Edge(1, 1))
    )
    assert codes(execute(empty_cycle, WORLD, ROADMAP, max_steps=50)) == ["E508"]


def test_waypoint_budget_stops_at_the_search_that_passes_it() -> None:
    # door -> exit and back are 10 waypoints each after the first: 1 + 20 per lap.
    program = [start("door"), loop(5, [go("exit"), go("door")])]
    assert len(run(program, max_waypoints=101).path.waypoints) == 101
    result = run(program, max_waypoints=100)
    assert result.path is None and codes(result) == ["E515"]
    found = only(result, "E515")
    assert found.message == "the path would have more than 100 waypoints"
    assert found.primary is not None and found.primary.message == "this search passes the limit"
    assert found.notes == (
        "in iteration 5 of `loop 5` at 2:1",
        "the path has 91 waypoints before this search",
    )


def test_graph_only_errors() -> None:
    unknown = (_node(0, Kind.START, "start at dor", 1, landmark="dor"),)
    result = execute(MotionGraph("g.nav", 0, unknown, ()), WORLD, ROADMAP)
    assert codes(result) == ["E510"] and result.diagnostics[0].help == "did you mean `door`?"
    before = (
        _node(0, Kind.GOTO, "go to door", 1, landmark="door"),
        _node(1, Kind.START, "start at exit", 2, landmark="exit"),
    )
    result = execute(MotionGraph("g.nav", 0, before, (Edge(0, 1),)), WORLD, ROADMAP)
    assert codes(result) == ["E511"]
    nothing = (_node(0, Kind.AVOID, "avoid door", 1, landmark="door"),)
    assert codes(execute(MotionGraph("g.nav", 0, nothing, ()), WORLD, ROADMAP)) == ["E512"]
    assert codes(execute(MotionGraph("g.nav", None, (), ()), WORLD, ROADMAP)) == ["E512"]
    broken = MotionGraph("g.nav", 0, unknown, (Edge(0, 7),))
    assert codes(execute(broken, WORLD, ROADMAP)) == ["E513"]
    end = (
        _node(0, Kind.START, "start at door", 1, landmark="door"),
        _node(1, Kind.AVOID_END, ">", 2, scope=5),
    )
    assert codes(execute(MotionGraph("g.nav", 0, end, (Edge(0, 1),)), WORLD, ROADMAP)) == ["E513"]
    # A cycle back into an open avoid block (fuzz finding: each lap stacked the avoid again).
    reentered = (
        _node(0, Kind.START, "start at door", 1, landmark="door"),
        _node(1, Kind.AVOID_BEGIN, "avoid north <", 2, landmark="north", radius=0.0),
        _node(2, Kind.GOTO, "go to exit", 3, landmark="exit"),
    )
    cycle = MotionGraph("g.nav", 0, reentered, (Edge(0, 1), Edge(1, 2), Edge(2, 1)))
    result = execute(cycle, WORLD, ROADMAP)
    assert codes(result) == ["E513"] and "opens again" in result.diagnostics[0].message


def test_a_failed_start_does_not_cascade() -> None:
    nodes = (
        _node(0, Kind.START, "start at dor", 1, landmark="dor"),
        _node(1, Kind.GOTO, "go to exit", 2, landmark="exit"),
        _node(2, Kind.LEFT, "left at exit", 3, landmark="exit"),
    )
    graph = MotionGraph("g.nav", 0, nodes, (Edge(0, 1), Edge(1, 2)))
    assert codes(execute(graph, WORLD, ROADMAP)) == ["E510"]
