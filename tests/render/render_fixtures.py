"""A small in-memory world for picture tests: a 12 m x 8 m loop corridor with a map whose
origin is shifted and rotated, so the tests see the map's transform honoured."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from navlang.compile.path import CompiledPath, Segment, Waypoint
from navlang.roadmap.build import build_from_arrays
from navlang.roadmap.model import Roadmap
from navlang.world.model import Landmark, OccupancyMap, PoseGraph, World
from navlang.world.occupancy import world_to_cell
from navlang.world.settings import RoadmapParams, WorldConfig

RESOLUTION = 0.1
YAW = 0.3
ORIGIN = (-3.0, -2.0, YAW)


def loop_positions() -> np.ndarray:
    points = [(float(i), 0.0) for i in range(12)]
    points += [(12.0, float(i)) for i in range(8)]
    points += [(12.0 - i, 8.0) for i in range(12)]
    points += [(0.0, 8.0 - i) for i in range(8)]
    return np.array([(x, y, 0.0) for x, y in points])


def occupancy(obstacles: list[tuple[float, float]]) -> OccupancyMap:
    grid = np.zeros((200, 220), dtype=np.int8)
    grid[:8, :] = -1  # a band of unknown cells along the bottom
    grid_map = OccupancyMap(Path("map.yaml"), Path("map.pgm"), RESOLUTION, ORIGIN, grid)
    for row, col in world_to_cell(grid_map, np.array(obstacles)):
        grid[row, col] = 100
    return grid_map


OBSTACLE = (6.0, 4.0)


def world(with_map: bool = True, up: tuple[float, float, float] = (0.0, 0.0, 1.0)) -> World:
    positions = loop_positions()
    ids = np.arange(len(positions), dtype=np.int64) + 100
    edges = np.column_stack([ids[:-1], ids[1:]])
    config = WorldConfig(path=Path("demo/world.toml"), posegraph=Path("demo/poses.g2o"))
    landmarks = {
        "door": Landmark("door", 100, 1),
        "pillar": Landmark("pillar", 115, 2),
        "sign": Landmark("sign", 126, 3),
        "exit": Landmark("exit", 135, 4),
    }
    occupancy_map = occupancy([OBSTACLE]) if with_map else None
    return World(
        config, PoseGraph(Path("poses.g2o"), ids, positions, edges), landmarks, occupancy_map, up=up
    )


def roadmap(w: World) -> Roadmap:
    return build_from_arrays(
        w.posegraph.ids,
        w.posegraph.positions,
        w.posegraph.edges,
        RoadmapParams(collision_check=False),
    )


def path(w: World) -> CompiledPath:
    """Door to pillar, on to sign, and back to pillar as a second loop iteration, driving
    the sign leg's edges again in the other direction."""
    positions = w.posegraph.positions
    order = list(range(0, 16)) + list(range(16, 27)) + list(range(25, 14, -1))
    waypoints = tuple(Waypoint(100 + i, tuple(float(v) for v in positions[i]), None) for i in order)
    segments = (
        Segment("start at door", 1, 1, (), "door", 0, 0, 0.0),
        Segment("go to pillar", 2, 10, (1,), "pillar", 0, 15, 15.0),
        Segment("go to sign", 2, 24, (1,), "sign", 15, 26, 11.0),
        Segment("go to pillar", 2, 10, (2,), "pillar", 26, 37, 11.0),
    )
    return CompiledPath("demo.nav", "map", waypoints, segments)
