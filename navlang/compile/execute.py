"""Path generation (paper Algorithm 2): walk the motion-command graph M over the roadmap R.

The walk follows M's edges and visit-count conditions, not the source text. State: the current
node, the path so far, the pending edits (blocked CSR entries for the next search only) and a
stack of active scoped avoids (blocked for every search inside their body).

Errors do not stop the walk when later commands can still be checked: a failed search moves
the robot to its target anyway (so the rest of the program is checked from there) and forgets
the heading until the next successful move. Any error means no path is returned.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, MutableMapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import numpy.typing as npt

from navlang.compile.budget import over_budget
from navlang.compile.path import Action, CompiledPath, Segment, Waypoint
from navlang.compile.timing import segment_durations
from navlang.compile.turns import exits, heading, on_side, side, unit
from navlang.compile.visit_order import best_order
from navlang.diagnostics import Diagnostic, Label, Severity, error, suggestion_help, warning
from navlang.lang.motion import MAX_VISIT, Edge, Kind, MotionGraph, Node
from navlang.names import normal_name
from navlang.roadmap.components import components
from navlang.roadmap.model import Roadmap
from navlang.roadmap.search import (
    Route,
    distances_from,
    edge_entries,
    incident_entries,
    route_along,
    shortest_path,
    within,
)
from navlang.world.model import World
from navlang.world.settings import TurnParams

IntArray = npt.NDArray[np.int64]
# A search: (source index, target index, the blocked CSR entries as bytes).
RouteKey = tuple[int, int, bytes]


@dataclass(frozen=True)
class StartFrom:
    """Where `start at` searches from (`--from`): a roadmap node index and how to name it."""

    index: int
    name: str
    landmark: str | None = None


@dataclass(frozen=True)
class ExecResult:
    path: CompiledPath | None
    diagnostics: list[Diagnostic]


@dataclass(frozen=True)
class _Edit:
    """Edges one command blocks. `avoided` is the avoided node set (avoids only)."""

    command: Node
    entries: IntArray
    avoided: IntArray | None = None


@dataclass
class _State:
    current: int | None = None
    here: str = ""
    nodes: list[int] = field(default_factory=list)
    labels: list[str | None] = field(default_factory=list)
    segments: list[Segment] = field(default_factory=list)
    actions: list[Action] = field(default_factory=list)
    pending: list[_Edit] = field(default_factory=list)
    scopes: list[tuple[int, _Edit | None]] = field(default_factory=list)
    # False after a failed search: position known, heading not.
    heading_known: bool = True
    # A `start at` ran, even one that failed (then later commands are not checked against
    # an unknown position).
    started: bool = False


class _Stop(Exception):
    """The walk cannot go on (ambiguous transition, step or waypoint budget, malformed graph)."""


def execute(
    graph: MotionGraph,
    world: World,
    roadmap: Roadmap,
    *,
    start_from: StartFrom | None = None,
    max_steps: int = 100_000,
    max_waypoints: int = 100_000,
    checkpoint: Callable[[], None] | None = None,
    routes: MutableMapping[RouteKey, Route | None] | None = None,
) -> ExecResult:
    """Run Algorithm 2. The path is None when any error was found. `checkpoint` is called
    before every command; an interactive caller raises from it to abandon a stale run.
    `routes` keeps the searches of this roadmap between runs (an editor checks the program
    again at every edit, and most of its searches are the same); else each run keeps its own."""
    run = _Run(graph, world, roadmap, start_from, (max_steps, max_waypoints))
    run.checkpoint = checkpoint
    if routes is not None:
        run.routes = routes
    with contextlib.suppress(_Stop):
        run.walk()
    state = run.state
    if not run.has_errors and not state.nodes:
        run.report(
            error("E512", "nothing to drive: the program never runs `start at`", file=graph.program)
        )
    if run.has_errors:
        return ExecResult(None, run.diagnostics)
    nodes = np.asarray(state.nodes, dtype=np.int64)
    ids = roadmap.ids[nodes].tolist()
    positions = roadmap.positions[nodes].tolist()
    waypoints = tuple(
        Waypoint(int(i), (float(p[0]), float(p[1]), float(p[2])), label)
        for i, p, label in zip(ids, positions, state.labels, strict=True)
    )
    up = tuple(float(c) for c in run.up)
    spans = [(s.start, s.end, s.length) for s in state.segments]
    seconds = segment_durations(roadmap.positions[nodes], up, spans, world.config.robot)
    segments = tuple(replace(s, duration=d) for s, d in zip(state.segments, seconds, strict=True))
    path = CompiledPath(
        graph.program,
        world.config.frame,
        waypoints,
        segments,
        (up[0], up[1], up[2]),
        tuple(state.actions),
    )
    budget = next((n for n in graph.nodes if n.kind is Kind.BUDGET), None)
    problem = _endless_time(path, graph)
    if problem is None and budget is not None:
        problem = over_budget(path, budget)
    if problem is not None:
        return ExecResult(None, [*run.diagnostics, problem])
    return ExecResult(path, run.diagnostics)


def _endless_time(path: CompiledPath, graph: MotionGraph) -> Diagnostic | None:
    """E533 at the step whose seconds take the running total past the largest float: huge
    waits that are each a number add up to infinity, as does a tiny `[robot] speed`, and no
    output can hold that time."""
    total = 0.0
    for step in path.steps():
        total += step.duration
        if math.isfinite(total):
            continue
        where = (step.line, step.column)
        at = next((n.span for n in graph.nodes if (n.span.line, n.span.column) == where), None)
        return error(
            "E533",
            "the program's estimated duration is too large to be a number of seconds",
            at,
            "the time adds up past the largest number here",
            file=graph.program,
            help="shorten the waits or the loops, or check `[robot] speed` and `turn_rate`",
        )
    return None


class _Run:
    def __init__(
        self,
        graph: MotionGraph,
        world: World,
        roadmap: Roadmap,
        start_from: StartFrom | None,
        budgets: tuple[int, int],
    ) -> None:
        self.graph = graph
        self.world = world
        self.roadmap = roadmap
        self.start_from = start_from
        self.max_steps, self.max_waypoints = budgets
        self.up = unit(world.up)
        self.turns: TurnParams = world.config.turns
        self.visits: dict[int, int] = {}
        self.state = _State()
        self.diagnostics: list[Diagnostic] = []
        self.has_errors = False
        # One report per (code, command): a loop would otherwise repeat it every iteration.
        self._reported: set[tuple[str, int]] = set()
        # A loop repeats the same searches every lap: each distinct (source, target, blocked
        # edges) is searched once per run.
        self.routes: MutableMapping[RouteKey, Route | None] = {}
        self.checkpoint: Callable[[], None] | None = None

    # --- reporting -------------------------------------------------------------------------

    def report(self, diagnostic: Diagnostic, node: Node | None = None) -> None:
        if node is not None:
            key = (diagnostic.code, node.id)
            if key in self._reported:
                return
            self._reported.add(key)
            where = self.where(node)
            if where:
                diagnostic = replace(diagnostic, notes=(where, *diagnostic.notes))
        self.diagnostics.append(diagnostic)
        if diagnostic.severity is Severity.ERROR:
            self.has_errors = True

    def where(self, node: Node) -> str:
        """`in iteration 2 of `loop 3` at 4:1`, innermost loop first."""
        parts = []
        for head_id in reversed(node.loops):
            head = self.graph.node(head_id)
            parts.append(
                f"iteration {self.visits.get(head_id, 0)} of `loop {head.count}` "
                f"at {head.span.at()}"
            )
        return ("in " + ", ".join(parts)) if parts else ""

    def iterations(self, node: Node) -> tuple[int, ...]:
        return tuple(self.visits.get(h, 0) for h in node.loops)

    # --- the walk (Algorithm 2's outer loop) -----------------------------------------------

    def walk(self) -> None:
        self.check_graph()
        current = self.graph.entry
        commands = idle = 0
        while current is not None:
            if self.checkpoint is not None:
                self.checkpoint()
            node = self.graph.node(current)
            self.visits[current] = self.visits.get(current, 0) + 1
            if node.kind.counts_as_step:
                commands, idle = commands + 1, 0
            else:
                idle += 1
            if commands > self.max_steps or idle > self.max_steps:
                self.report(
                    error(
                        "E508",
                        f"the program runs more than {self.max_steps} steps",
                        node.span,
                        "still running here",
                        help="a program this long needs a larger `--max-steps`; a graph "
                        "that loops forever needs a condition on its cycle",
                    ),
                    node,
                )
                raise _Stop
            self.run_command(node)
            if node.kind is Kind.STOP:
                return
            current = self.next_node(node)

    def next_node(self, node: Node) -> int | None:
        taken = [e for e in self.graph.out_edges(node.id) if self.holds(e)]
        if len(taken) > 1:
            notes = [
                f"to `{self.graph.node(e.target).text}` at "
                f"{self.graph.node(e.target).span.at()}{self.describe(e)}"
                for e in taken
            ]
            self.report(
                error(
                    "E509",
                    f"invalid motion command sequence: {len(taken)} transitions out of "
                    f"`{node.text}` hold at once",
                    node.span,
                    "the next command is ambiguous",
                    secondary=[
                        Label(self.graph.node(e.target).span, "one candidate") for e in taken
                    ],
                    notes=notes,
                ),
                node,
            )
            raise _Stop
        if not taken:
            return None
        for reset in taken[0].resets:
            self.visits[reset] = 0
        return taken[0].target

    def holds(self, edge: Edge) -> bool:
        c = edge.condition
        return c is None or c.op.holds(self.visits.get(c.node, 0), c.value)

    def describe(self, edge: Edge) -> str:
        c = edge.condition
        if c is None:
            return " (unconditional)"
        return f" (visits of `{self.graph.node(c.node).text}` {c.op.value} {c.value})"

    def check_graph(self) -> None:
        known = {n.id for n in self.graph.nodes}
        bad: list[str] = []
        if self.graph.entry is not None and self.graph.entry not in known:
            bad.append(f"the entry node {self.graph.entry} does not exist")
        for e in self.graph.edges:
            refs = [e.source, e.target, *e.resets]
            if e.condition is not None:
                refs.append(e.condition.node)
            missing = sorted({r for r in refs if r not in known})
            if missing:
                bad.append(f"edge {e.source} -> {e.target} names missing node {missing[0]}")
        if bad:
            self.report(
                error(
                    "E513",
                    f"malformed motion-command graph: {bad[0]}",
                    notes=bad[1:4],
                    file=self.graph.program,
                )
            )
            raise _Stop

    # --- commands ---------------------------------------------------------------------------

    def run_command(self, node: Node) -> None:
        kind = node.kind
        if kind.is_search:
            self.search_command(node)
        elif kind is Kind.AVOID:
            self.avoid(node)
        elif kind in (Kind.LEFT, Kind.RIGHT):
            self.turn(node)
        elif kind is Kind.AVOID_BEGIN:
            self.avoid_begin(node)
        elif kind is Kind.AVOID_END:
            self.avoid_end(node)
        elif kind.is_timed:
            self.timed(node)
        elif kind is Kind.VISIT:
            self.visit(node)

    def landmark(self, node: Node, listed: str | None = None) -> int | None:
        """Roadmap index of the command's landmark, or of `listed` (one of a `visit`'s);
        reports E510 when there is none."""
        name = listed if listed is not None else node.landmark or ""
        entry = self.world.landmarks.get(normal_name(name))
        if entry is not None and self.roadmap.has_node(entry.node):
            return self.roadmap.index(entry.node)
        if entry is None:
            message = f"no landmark `{name}` in the world"
            label = "not in the landmark file"
            hint = suggestion_help(name, self.world.landmarks)
        else:
            message = f"landmark `{name}` is on node {entry.node}, which the roadmap lacks"
            label = "not on the roadmap"
            hint = None
        self.report(error("E510", message, node.span, label, help=hint), node)
        return None

    def spelling(self, name: str) -> str:
        """The name as the landmark file spells it (outputs write that), else as typed."""
        entry = self.world.landmarks.get(normal_name(name))
        return entry.name if entry is not None else name

    def search_command(self, node: Node) -> None:
        state = self.state
        target = self.landmark(node)
        name = self.spelling(node.landmark or "")
        if node.kind is Kind.START and state.current is None:
            state.started = True
        if state.current is None and node.kind is Kind.START and self.start_from is None:
            # Only sets the start; it still ends the pending edits' one search.
            state.pending = []
            if target is not None:
                self.begin_path(target, name)
                self.add_segment(node, 0, 0, 0.0)
            return
        if state.current is None and node.kind is Kind.START and self.start_from is not None:
            self.begin_path(self.start_from.index, self.start_from.landmark)
            state.here = self.start_from.name
        if not self.has_position(node):
            state.pending = []
            return
        edits = [*state.pending, *self.scoped()]
        state.pending = []
        if target is None:
            self.lose_track(None, name)
            return
        if self.ends_avoided(node, target, name, edits):
            self.lose_track(target, name)
            return
        source = state.current
        assert source is not None
        start = len(state.nodes) - 1
        if source == target:
            self.report(
                warning(
                    "W501",
                    f"the robot is already at `{name}`",
                    node.span,
                    "this segment has zero length",
                ),
                node,
            )
            state.labels[-1] = state.labels[-1] or name
            self.add_segment(node, start, start, 0.0)
            state.here = f"`{name}`"
            return
        self.drive(node, source, target, name, edits)

    def has_position(self, node: Node) -> bool:
        """The robot has a position for `node`; E511 when no `start at` ran before it."""
        if self.state.current is not None:
            return True
        if not self.state.started:
            self.report(
                error(
                    "E511",
                    f"`{node.text}` before `start at`: the robot has no position yet",
                    node.span,
                    "no start position",
                    help="begin the program with `start at LANDMARK`",
                ),
                node,
            )
        return False

    def scoped(self) -> list[_Edit]:
        return [e for _, e in self.state.scopes if e is not None]

    def ends_avoided(self, node: Node, target: int, name: str, edits: Sequence[_Edit]) -> bool:
        """E507 when `target` is inside an area one of `edits` avoids."""
        for edit in edits:
            if edit.avoided is not None and bool(np.any(edit.avoided == target)):
                self.report(
                    error(
                        "E507",
                        f"`{name}` is inside the area avoided by `{edit.command.text}`",
                        node.span,
                        "this search ends on an avoided node",
                        secondary=[Label(edit.command.span, "avoided here")],
                    ),
                    node,
                )
                return True
        return False

    def drive(self, node: Node, source: int, target: int, name: str, edits: list[_Edit]) -> None:
        """Search source -> target under `edits` and append the route as one segment."""
        route = self.route(source, target, _blocked(edits))
        if route is None:
            self.explain_no_path(node, source, target, edits, name)
            self.lose_track(target, name)
            return
        self.append(node, route, name)

    def append(self, node: Node, route: Route, name: str) -> None:
        """Drive `route` (from the current node) as one segment ending at landmark `name`."""
        state = self.state
        start = len(state.nodes) - 1
        if len(state.nodes) + len(route.nodes) - 1 > self.max_waypoints:
            self.report(
                error(
                    "E515",
                    f"the path would have more than {self.max_waypoints} waypoints",
                    node.span,
                    "this search passes the limit",
                    notes=(f"the path has {len(state.nodes)} waypoints before this search",),
                    help="raise `--max-waypoints` if the mission really is this long; "
                    "otherwise run the loop fewer times",
                ),
                node,
            )
            raise _Stop
        state.nodes.extend(route.nodes[1:])
        state.labels.extend([None] * (len(route.nodes) - 2))
        state.labels.append(name)
        state.current = route.nodes[-1]
        state.here = f"`{name}`"
        state.heading_known = True
        self.add_segment(node, start, len(state.nodes) - 1, float(route.length), name)

    def begin_path(self, index: int, label: str | None) -> None:
        state = self.state
        state.current = index
        state.nodes = [index]
        state.labels = [label]
        state.here = f"`{label}`" if label else f"node {int(self.roadmap.ids[index])}"
        state.heading_known = True

    def add_segment(
        self, node: Node, start: int, end: int, length: float, landmark: str | None = None
    ) -> None:
        state = self.state
        state.segments.append(
            Segment(
                node.text,
                node.span.line,
                node.span.column,
                self.iterations(node),
                landmark if landmark is not None else node.landmark or "",
                start,
                end,
                length,
                step=len(state.segments) + len(state.actions),
            )
        )

    # --- time: `wait` and `do` ---------------------------------------------------------------

    def timed(self, node: Node) -> None:
        """`wait D` and `do ACTION` take their time at the waypoint where the robot stands."""
        state = self.state
        name = category = description = None
        if node.kind is Kind.WAIT:
            seconds = float(node.duration or 0.0)
        else:
            spec = self.world.config.action(normal_name(node.action or ""))
            if spec is None:
                self.unknown_action(node)
                return
            name, seconds = spec.written, spec.duration
            category, description = spec.rmf_category or spec.written, spec.description
        if not self.has_position(node):
            return
        state.actions.append(
            Action(
                node.kind.value,
                name,
                node.text,
                len(state.nodes) - 1,
                seconds,
                node.span.line,
                node.span.column,
                self.iterations(node),
                step=len(state.segments) + len(state.actions),
                span=node.span,
                category=category,
                description=description,
            )
        )

    def unknown_action(self, node: Node) -> None:
        declared = {a.name: a for a in self.world.config.actions}
        name = node.action or ""
        self.report(
            error(
                "E530",
                f"no action `{name}` in the world",
                node.span,
                "not declared in `world.toml`",
                help=suggestion_help(normal_name(name), declared)
                or f"declare it: `[actions.{name}]` with `duration = SECONDS`",
            ),
            node,
        )

    # --- `visit`: every listed landmark, in the shortest order ------------------------------

    def visit(self, node: Node) -> None:
        state = self.state
        names = list(node.targets)
        if len(names) > MAX_VISIT:
            # The exact order needs 2^n n numbers; the front end and the graph reader refuse
            # longer lists, so only a graph built in code gets here.
            self.report(
                error(
                    "E513",
                    f"malformed motion-command graph: `visit` lists {len(names)} landmarks, "
                    f"more than {MAX_VISIT}",
                    node.span,
                    "too many to order exactly",
                ),
                node,
            )
            raise _Stop
        targets = [self.landmark(node, name) for name in names]
        if not self.has_position(node):
            state.pending = []
            return
        pending, scoped = state.pending, self.scoped()
        state.pending = []
        known = [t for t in targets if t is not None]
        if len(known) < len(targets):
            self.lose_track(None, "")
            return
        for target, name in zip(known, names, strict=True):
            if self.ends_avoided(node, target, name, scoped):
                self.lose_track(target, name)
                return
        source = state.current
        assert source is not None
        # One search from the robot (with the pending edits) and one from each landmark (the
        # scoped avoids only) give every leg's length and route. A listed landmark where the
        # robot stands is reached without moving, so the pending edits stay for the first leg
        # that moves (which leaves from the robot's node, along the first search's tree).
        first, first_tree = distances_from(self.roadmap, [source], _blocked([*pending, *scoped]))
        between, trees = distances_from(self.roadmap, known, _blocked(scoped))
        standing = [t == source for t in known]
        order = self.visit_order(
            node, known, names, first[0, known], between[:, known], pending, standing
        )
        if order is None:
            self.lose_track(known[-1], names[-1])
            return
        here, tree, moved = source, first_tree[0], False
        for j in order:
            if here == known[j]:
                start = len(state.nodes) - 1
                state.labels[-1] = state.labels[-1] or names[j]
                self.add_segment(node, start, start, 0.0, names[j])
                if not moved:
                    continue
            else:
                self.append(node, route_along(self.roadmap, tree, here, known[j]), names[j])
                moved = True
            here, tree = known[j], trees[j]
        if not moved:  # every landmark was where the robot stands: the edits wait for a move
            state.pending = pending

    def visit_order(
        self,
        node: Node,
        targets: list[int],
        names: list[str],
        first: npt.NDArray[np.float64],
        between: npt.NDArray[np.float64],
        pending: list[_Edit],
        standing: list[bool],
    ) -> list[int] | None:
        """The listed indices in visiting order, from the first legs' and the later legs'
        lengths (E532 when no order reaches them all); `standing[j]`: landmark j is where the
        robot stands."""
        first = first.copy()
        # The first leg may not end on a node that a pending avoid keeps clear.
        kept_clear: dict[int, _Edit] = {}
        for j, target in enumerate(targets):
            clear = [e for e in pending if e.avoided is not None and np.any(e.avoided == target)]
            if clear:
                first[j] = np.inf
                kept_clear[j] = clear[0]
        found = best_order(first, between, standing)
        if found is not None:
            return found[0]
        cut = [
            names[j]
            for j in range(len(targets))
            if not np.isfinite(first[j]) and j not in kept_clear
        ]
        apart = [
            f"`{names[i]}` → `{names[j]}`"
            for i in range(len(targets))
            for j in range(len(targets))
            if i != j and not np.isfinite(between[i, j])
        ]
        notes = [
            f"`{names[j]}` is inside the area `{edit.command.text}` at {edit.command.span.at()} "
            "keeps clear for the first leg"
            for j, edit in kept_clear.items()
        ]
        if cut:
            notes.append(
                f"from {self.state.here} no route reaches " + ", ".join(f"`{n}`" for n in cut)
            )
        if apart:
            notes.append(
                "no route for " + ", ".join(apart[:6]) + (" ..." if len(apart) > 6 else "")
            )
        self.report(
            error(
                "E532",
                f"no order of `{node.text}` reaches every landmark",
                node.span,
                "some listed landmark cannot be reached",
                notes=notes,
                help="check that the landmarks are in the robot's part of the roadmap and that "
                "the avoids in force leave a way through",
            ),
            node,
        )
        return None

    def lose_track(self, target: int | None, name: str) -> None:
        """After a failed search: continue from its target, heading unknown."""
        state = self.state
        state.heading_known = False
        if target is not None:
            state.current = target
            state.here = f"`{name}`"

    def route(self, source: int, target: int, blocked: IntArray | None) -> Route | None:
        key = (source, target, b"" if blocked is None else blocked.tobytes())
        if key not in self.routes:
            self.routes[key] = shortest_path(self.roadmap, source, target, blocked)
        return self.routes[key]

    def explain_no_path(
        self, node: Node, source: int, target: int, edits: Sequence[_Edit], name: str
    ) -> None:
        free = self.route(source, target, None) if edits else None
        if free is None:
            labels, sizes = components(self.roadmap)
            a, b = int(labels[source]), int(labels[target])
            ids = self.roadmap.ids
            self.report(
                error(
                    "E501",
                    f"no path from {self.state.here} to `{name}`: they are in different parts "
                    "of the roadmap",
                    node.span,
                    "no roadmap route reaches this landmark",
                    notes=[
                        f"{self.state.here} (node {int(ids[source])}) is in a part of "
                        f"{_nodes(sizes[a])}, `{name}` (node {int(ids[target])}) in one of "
                        f"{_nodes(sizes[b])}; the roadmap has {len(sizes)} separate parts",
                    ],
                    help="connect them: raise `[roadmap] k` or `radius` in `world.toml`, or "
                    "attach the landmark to a node of the robot's part",
                ),
                node,
            )
            return
        # The edits each of which alone, if dropped, lets a route through; else all of them.
        culprits = [
            edit
            for i, edit in enumerate(edits)
            if shortest_path(self.roadmap, source, target, _blocked([*edits[:i], *edits[i + 1 :]]))
            is not None
        ] or list(edits)
        named = ", ".join(f"`{e.command.text}` at {e.command.span.at()}" for e in culprits)
        self.report(
            error(
                "E502",
                f"no path from {self.state.here} to `{name}`: {named} "
                f"{'cuts' if len(culprits) == 1 else 'cut'} every route",
                node.span,
                "every route to this landmark is blocked",
                secondary=[Label(e.command.span, "blocks edges here") for e in culprits],
                notes=[f"without the edits the shortest route is {free.length:.2f} m"],
            ),
            node,
        )

    def avoid(self, node: Node) -> None:
        edit = self.avoid_edit(node)
        if edit is not None:
            self.state.pending.append(edit)

    def avoid_begin(self, node: Node) -> None:
        # A cycle back into an open block would stack the same avoid once per lap, each lap's
        # searches slower than the last; the front end never makes one.
        if any(scope == node.id for scope, _ in self.state.scopes):
            self.report(
                error(
                    "E513",
                    "malformed motion-command graph: an `avoid` block opens again before it ends",
                    node.span,
                    "this block is already open",
                ),
                node,
            )
            raise _Stop
        self.state.scopes.append((node.id, self.avoid_edit(node)))

    def avoid_end(self, node: Node) -> None:
        scopes = self.state.scopes
        if not scopes or scopes[-1][0] != node.scope:
            self.report(
                error(
                    "E513",
                    "malformed motion-command graph: an `avoid` block ends that is not open",
                    node.span,
                    "no matching `avoid ... <`",
                ),
                node,
            )
            raise _Stop
        scopes.pop()

    def avoid_edit(self, node: Node) -> _Edit | None:
        """The avoided set and its blocked edges; None (after reporting) when unusable."""
        state = self.state
        centre = self.landmark(node)
        if centre is None:
            return None
        avoided = np.sort(within(self.roadmap, centre, float(node.radius or 0.0)))
        if state.current is not None and bool(np.any(avoided == state.current)):
            self.report(
                error(
                    "E506",
                    f"the robot is at {state.here}, inside the area `{node.text}` avoids",
                    node.span,
                    "the robot could not leave its node",
                    help="move away first (`go to ...`), or shrink the `within` radius",
                ),
                node,
            )
            return None
        return _Edit(node, incident_entries(self.roadmap, avoided), avoided)

    def turn(self, node: Node) -> None:
        state = self.state
        name = node.landmark or ""
        at = self.landmark(node)
        if at is None:
            return
        if state.current is None:
            if state.started:
                return
            self.report(
                error(
                    "E505",
                    f"`{node.text}` before the robot has moved: no heading yet",
                    node.span,
                    "no heading",
                    help=f"add `go to ...` before `{node.text}`",
                ),
                node,
            )
            return
        if not state.heading_known:
            return
        if state.current != at:
            self.report(
                error(
                    "E504",
                    f"`{node.text}` while the robot is at {state.here}, not at `{name}`",
                    node.span,
                    f"the robot is not at `{name}`",
                    help=f"add `go to {name}` before it",
                ),
                node,
            )
            return
        direction = heading(self.roadmap, self.state.nodes, self.up)
        if direction is None:
            self.report(
                error(
                    "E505",
                    f"`{node.text}` before the robot has moved: no heading yet",
                    node.span,
                    "no heading",
                    notes=["a turn is relative to the robot's last non-zero move"],
                    help=f"approach `{name}` from somewhere else first",
                ),
                node,
            )
            return
        found = exits(self.roadmap, at, direction, self.up)
        lo, hi = self.turns.min_angle, self.turns.max_angle
        left = node.kind is Kind.LEFT
        keep = [n for n, a in found if a is not None and on_side(a, lo, hi, left=left)]
        if not keep:
            other = [n for n, a in found if a is not None and on_side(a, lo, hi, left=not left)]
            ids = self.roadmap.ids
            listed = (
                ", ".join(
                    f"node {int(ids[n])} "
                    + (f"at {a:.1f}° ({side(a, lo, hi)})" if a is not None else "(same position)")
                    for n, a in found
                )
                or "none"
            )
            flip = "right at" if left else "left at"
            self.report(
                error(
                    "E503",
                    f"cannot turn {'left' if left else 'right'} at `{name}`",
                    node.span,
                    f"no exit between {lo:g}° and {hi:g}° to the {'left' if left else 'right'}",
                    notes=[
                        f"exits at `{name}`, angles counter-clockwise from the heading: {listed}"
                    ],
                    help=f"`{flip} {name}` is possible" if other else None,
                ),
                node,
            )
            return
        others = np.array(sorted(n for n, _ in found if n not in keep), dtype=np.int64)
        if others.size:
            self.state.pending.append(_Edit(node, edge_entries(self.roadmap, at, others)))


def _blocked(edits: Sequence[_Edit]) -> IntArray | None:
    if not edits:
        return None
    return np.unique(np.concatenate([e.entries for e in edits]).astype(np.int64))


def _nodes(count: int) -> str:
    return f"{count} node{'s' if count != 1 else ''}"
