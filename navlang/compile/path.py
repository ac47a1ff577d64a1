"""The compiled path: the waypoints a robot drives and the command that produced each stretch.

Plain Python data (no numpy) so writers and tests can read it without the roadmap.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from navlang.source import Span


@dataclass(frozen=True, slots=True)
class Waypoint:
    """A roadmap node on the path: its vertex id, position in frame coordinates, and the
    landmark a command targeted there (None for nodes passed on the way)."""

    node: int
    position: tuple[float, float, float]
    landmark: str | None


@dataclass(frozen=True, slots=True)
class Segment:
    """One executed search-type command (`start at` included), or one leg of a `visit`.
    `start`/`end` index the waypoints (equal for a zero-length segment); `iterations` gives the
    iteration of each enclosing loop, outermost first; `duration` is seconds (the time model);
    `step` orders segments and actions as they ran."""

    command: str
    line: int
    column: int
    iterations: tuple[int, ...]
    landmark: str
    start: int
    end: int
    length: float
    duration: float = 0.0
    step: int = 0


@dataclass(frozen=True, slots=True)
class Action:
    """A `wait` (name None) or a `do` (the action's name) run at waypoint `waypoint`.
    `category` and `description` are the world's `rmf_category` and description of the
    action, for the RMF task (not written to path files)."""

    kind: str
    name: str | None
    command: str
    waypoint: int
    duration: float
    line: int
    column: int
    iterations: tuple[int, ...]
    step: int = 0
    span: Span | None = field(default=None, compare=False)
    category: str | None = None
    description: str | None = None


@dataclass(frozen=True)
class CompiledPath:
    """`program` is the display name of the source; `frame` the world's output frame; `up`
    the world's unit up vector in that frame (the axis headings turn about)."""

    program: str
    frame: str
    waypoints: tuple[Waypoint, ...]
    segments: tuple[Segment, ...]
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    actions: tuple[Action, ...] = ()

    @property
    def length(self) -> float:
        """Metres driven: the sum of the segment lengths in execution order."""
        return sum((s.length for s in self.segments), 0.0)

    @property
    def duration(self) -> float:
        """Estimated seconds: segments and actions, summed in execution order."""
        return sum((step.duration for step in self.steps()), 0.0)

    def steps(self) -> list[Segment | Action]:
        """Segments and actions in the order they ran."""
        return sorted([*self.segments, *self.actions], key=lambda s: s.step)

    def summary(self) -> str:
        """`23 waypoints, 4 segments, 31.4 m, 70.2 s`, for the command line."""
        w, s = len(self.waypoints), len(self.segments)
        return (
            f"{w} waypoint{'s' if w != 1 else ''}, {s} segment{'s' if s != 1 else ''}, "
            f"{self.length:.1f} m, {self.duration:.1f} s"
        )
