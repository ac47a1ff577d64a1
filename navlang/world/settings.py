"""What `world.toml` says: the world's files, its frame and the roadmap and turn parameters.

Apart from the loaded world data (`navlang.world.model`) because `navlang check` reads
`world.toml` for the landmark file's name and needs nothing else of the world.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class RoadmapParams:
    k: int = 5
    radius: float = 1.5
    collision_check: bool = True
    robot_radius: float = 0.0
    unknown_is_obstacle: bool = False


@dataclass(frozen=True)
class TurnParams:
    min_angle: float = 30.0
    max_angle: float = 150.0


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

    @property
    def folder(self) -> Path:
        return self.path.parent
