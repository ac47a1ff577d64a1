"""What `world.toml` says: the world's files, its frame, the roadmap and turn parameters, the
robot's speeds and the actions it can perform.

Apart from the loaded world data (`navlang.world.model`) because `navlang check` reads
`world.toml` for the landmark file's name and needs nothing else of the world.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from navlang.source import Span


@dataclass(frozen=True)
class RoadmapParams:
    k: int = 5
    radius: float = 1.5
    collision_check: bool = True
    robot_radius: float = 0.0
    unknown_is_obstacle: bool = False
    # Pose-graph edges through obstacles are kept by default (the robot drove them).
    drop_pose_edges_through_obstacles: bool = False


@dataclass(frozen=True)
class TurnParams:
    min_angle: float = 30.0
    max_angle: float = 150.0


@dataclass(frozen=True)
class RobotParams:
    """`speed` in m/s along the path; `turn_rate` in degrees per second for each heading
    change at a waypoint (docs/language.md: Time)."""

    speed: float = 0.5
    turn_rate: float = 90.0


@dataclass(frozen=True)
class ActionSpec:
    """`[actions.NAME]`: `name` NFC-normalised as programs are compared with it, `written` as
    `world.toml` spells it (what outputs write, DECISIONS: Names); `duration` in seconds;
    `span` is where the action is declared (its table header or key)."""

    name: str
    duration: float
    rmf_category: str | None = None
    description: str | None = None
    span: Span | None = field(default=None, compare=False)
    written: str = field(kw_only=True)


@dataclass(frozen=True)
class WorldConfig:
    """`world.toml`, with every path resolved against the file's folder."""

    path: Path
    posegraph: Path
    posegraph_format: str = "auto"
    map: Path | None = None
    landmarks: Path | None = None
    rig: Path | None = None
    keyframes: Path | None = None
    keyframes_are_panoramas: bool = False
    up: str = "z"
    map_from_world: tuple[tuple[float, ...], ...] = (
        (1.0, 0.0, 0.0, 0.0),
        (0.0, 1.0, 0.0, 0.0),
        (0.0, 0.0, 1.0, 0.0),
        (0.0, 0.0, 0.0, 1.0),
    )
    frame: str = "map"
    roadmap: RoadmapParams = field(default_factory=RoadmapParams)
    turns: TurnParams = field(default_factory=TurnParams)
    robot: RobotParams = field(default_factory=RobotParams)
    actions: tuple[ActionSpec, ...] = ()

    def action(self, name: str) -> ActionSpec | None:
        """The action declared as `name` (NFC-normalised by the caller)."""
        return next((a for a in self.actions if a.name == name), None)

    def action_spans(self) -> dict[str, Span]:
        """Action name -> where `world.toml` declares it, for the front end's name checks."""
        whole = Span.whole_line(self.path.as_posix(), 1)
        return {a.name: a.span or whole for a in self.actions}

    @property
    def folder(self) -> Path:
        return self.path.parent
