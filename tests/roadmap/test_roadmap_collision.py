"""The collision check: exact supercover, inflation, unknown cells, and edges through walls."""

from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from navlang.roadmap.build import build_from_arrays
from navlang.roadmap.collision import (
    cells_touched,
    grid_coordinates,
    obstacles,
    segments_blocked,
)
from navlang.world.model import OccupancyMap
from navlang.world.settings import RoadmapParams


def occupancy(grid: np.ndarray, resolution: float = 1.0, origin=(0.0, 0.0, 0.0)) -> OccupancyMap:
    return OccupancyMap(Path("map.yaml"), Path("map.pgm"), resolution, origin, grid.astype(np.int8))


def touches(p: tuple[Fraction, Fraction], q: tuple[Fraction, Fraction], r: int, c: int) -> bool:
    """Exact: does the closed segment p–q meet the closed square [c, c+1] x [r, r+1]?
    Liang–Barsky clipping in rationals."""
    t0, t1 = Fraction(0), Fraction(1)
    for start, delta, lo, hi in ((p[0], q[0] - p[0], c, c + 1), (p[1], q[1] - p[1], r, r + 1)):
        if delta == 0:
            if not lo <= start <= hi:
                return False
            continue
        a, b = (lo - start) / delta, (hi - start) / delta
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
    return t0 <= t1


def reference_cells(p, q) -> set[tuple[int, int]]:
    fp, fq = (Fraction(p[0]), Fraction(p[1])), (Fraction(q[0]), Fraction(q[1]))
    cols = range(math.floor(min(p[0], q[0])) - 1, math.floor(max(p[0], q[0])) + 2)
    rows = range(math.floor(min(p[1], q[1])) - 1, math.floor(max(p[1], q[1])) + 2)
    return {(r, c) for r in rows for c in cols if touches(fp, fq, r, c)}


quarter = st.integers(-12, 52).map(lambda i: i / 4)


@settings(max_examples=300, deadline=None)
@given(p=st.tuples(quarter, quarter), q=st.tuples(quarter, quarter))
def test_supercover_matches_exact_reference(p, q) -> None:
    obs = obstacles(occupancy(np.zeros((10, 10))), RoadmapParams())
    assert cells_touched(obs, np.array(p), np.array(q)) == reference_cells(p, q)


def test_diagonal_through_a_corner_touches_all_four_cells() -> None:
    obs = obstacles(occupancy(np.zeros((4, 4))), RoadmapParams())
    cells = cells_touched(obs, np.array([0.5, 0.5]), np.array([1.5, 1.5]))
    assert cells == {(0, 0), (0, 1), (1, 0), (1, 1)}


@settings(max_examples=100, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    unknown_is_obstacle=st.booleans(),
    segments=st.lists(st.tuples(quarter, quarter, quarter, quarter), min_size=1, max_size=20),
)
def test_blocked_matches_reference(seed, unknown_is_obstacle, segments) -> None:
    rng = np.random.default_rng(seed)
    grid = rng.choice(np.array([0, 0, 0, 0, 100, -1]), size=(10, 8))
    obs = obstacles(occupancy(grid), RoadmapParams(unknown_is_obstacle=unknown_is_obstacle))
    a = np.array([s[:2] for s in segments])
    b = np.array([s[2:] for s in segments])
    got = segments_blocked(obs, a, b)

    def blocked(r: int, c: int) -> bool:
        if not (0 <= r < 10 and 0 <= c < 8):
            return unknown_is_obstacle
        return grid[r, c] == 100 or (unknown_is_obstacle and grid[r, c] == -1)

    expected = [any(blocked(r, c) for r, c in reference_cells(s[:2], s[2:])) for s in segments]
    assert got.tolist() == expected


def test_grid_coordinates_with_offset_and_yaw() -> None:
    plain = occupancy(np.zeros((4, 4)), 0.5, (-1.0, 2.0, 0.0))
    assert grid_coordinates(plain, np.array([[0.0, 3.0]])).tolist() == [[2.0, 2.0]]
    turned = occupancy(np.zeros((4, 4)), 0.5, (1.0, 2.0, math.pi / 2))
    u, v = grid_coordinates(turned, np.array([[0.25, 2.25]]))[0]
    assert math.isclose(u, 0.5) and math.isclose(v, 1.5)


@settings(max_examples=50, deadline=None)
@given(
    origin=st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-math.pi, math.pi)),
    resolution=st.sampled_from([0.05, 0.1, 0.5]),
    seed=st.integers(0, 2**32 - 1),
)
def test_same_cells_as_the_world_transform(origin, resolution, seed) -> None:
    from navlang.world.occupancy import world_to_cell

    grid_map = occupancy(np.zeros((4, 4)), resolution, origin)
    xy = np.random.default_rng(seed).uniform(-10, 10, (50, 2))
    uv = grid_coordinates(grid_map, xy)
    cells = world_to_cell(grid_map, xy)
    # Away from cell borders (where rounding may differ) the cells agree.
    clear = (np.abs(uv - np.round(uv)) > 1e-9).all(axis=1)
    assert np.array_equal(np.floor(uv[clear][:, ::-1]).astype(np.int64), cells[clear])


def test_inflation_is_a_disc() -> None:
    grid = np.zeros((9, 9))
    grid[4, 4] = 100
    blocked = obstacles(occupancy(grid, 0.1), RoadmapParams(robot_radius=0.2)).blocked
    expected = np.array([[(r - 4) ** 2 + (c - 4) ** 2 <= 4 for c in range(9)] for r in range(9)])
    assert np.array_equal(blocked, expected)


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    robot_radius=st.sampled_from([0.05, 0.1, 0.15, 0.25, 0.3]),
    unknown_is_obstacle=st.booleans(),
)
def test_inflation_matches_brute_force(seed, robot_radius, unknown_is_obstacle) -> None:
    rng = np.random.default_rng(seed)
    grid = rng.choice(np.array([0] * 12 + [100, -1]), size=(7, 9))
    params = RoadmapParams(robot_radius=robot_radius, unknown_is_obstacle=unknown_is_obstacle)
    got = obstacles(occupancy(grid, 0.1), params).blocked
    reach = robot_radius / 0.1

    def source(r: int, c: int) -> bool:
        if not (0 <= r < 7 and 0 <= c < 9):
            return unknown_is_obstacle
        return grid[r, c] == 100 or (unknown_is_obstacle and grid[r, c] == -1)

    span = range(-4, 5)
    expected = np.array(
        [
            [
                any(
                    source(r + i, c + j)
                    for i in span
                    for j in span
                    if i * i + j * j <= reach**2 + 1e-9
                )
                for c in range(9)
            ]
            for r in range(7)
        ]
    )
    assert np.array_equal(got, expected)


def test_inflation_from_unknown_outside() -> None:
    blocked = obstacles(
        occupancy(np.zeros((5, 5)), 1.0), RoadmapParams(robot_radius=1.0, unknown_is_obstacle=True)
    ).blocked
    assert blocked[0].all() and blocked[:, 0].all() and not blocked[2, 2]


def wall_world(robot_radius: float = 0.0):
    """A 2 m x 2 m free map (0.1 m cells) with a wall at x in [1.0, 1.1], y in [0, 1.5]."""
    grid = np.zeros((20, 20))
    grid[0:15, 10] = 100
    ids = [0, 1, 2, 3, 4, 5]
    positions = [
        (0.55, 0.55, 0),
        (1.55, 0.55, 0),
        (0.55, 1.75, 0),
        (1.55, 1.75, 0),
        (0.55, 0.25, 0),
        (1.55, 0.25, 0),
    ]
    params = RoadmapParams(k=5, radius=1.02, robot_radius=robot_radius)
    return build_from_arrays(ids, positions, [(4, 5)], params, occupancy(grid, 0.1))


def edges_of(roadmap) -> set[tuple[int, int]]:
    a, b, _ = roadmap.edge_arrays()
    return {(int(roadmap.ids[i]), int(roadmap.ids[j])) for i, j in zip(a, b, strict=True)}


def test_edge_through_a_wall_is_dropped_and_one_beside_it_kept() -> None:
    roadmap = wall_world()
    edges = edges_of(roadmap)
    assert (0, 1) not in edges  # through the wall
    assert (2, 3) in edges  # above the end of the wall
    assert (4, 5) in edges  # a pose-graph edge through the wall stays ...
    assert roadmap.stats["pose_graph_edges_through_obstacles"] == 1  # ... and is counted
    assert roadmap.stats["dropped_by_collision_check"] == 1
    assert (0, 4) in edges and (1, 5) in edges


def test_robot_radius_drops_the_edge_beside_the_wall() -> None:
    # The wall's top cell centre is 0.3 m below the edge at y = 1.75.
    assert (2, 3) in edges_of(wall_world(robot_radius=0.25))
    assert (2, 3) not in edges_of(wall_world(robot_radius=0.35))


def test_no_check_without_the_flag() -> None:
    grid = np.zeros((20, 20))
    grid[:, 10] = 100
    params = RoadmapParams(k=5, radius=1.5, collision_check=False)
    roadmap = build_from_arrays(
        [0, 1], [(0.5, 0.5, 0), (1.5, 0.5, 0)], [], params, occupancy(grid, 0.1)
    )
    assert roadmap.edge_count == 1 and roadmap.stats["dropped_by_collision_check"] == 0


def test_segments_reaching_far_outside_the_map_are_clipped_not_walked() -> None:
    grid = np.zeros((10, 8), dtype=np.int8)
    grid[:, 4] = 100  # a wall across the map at column 4
    far = 1e7  # cells: walking every column out there would take gigabytes
    a = np.array([[1.5, 5.5], [1.5, 5.5], [-far, -far], [-far, 5.5]])
    b = np.array([[far, 5.5], [-far, 5.5], [-far, far], [far, 5.5]])
    for unknown_is_obstacle, expected in ((False, [True, False, False, True]), (True, [True] * 4)):
        obs = obstacles(occupancy(grid), RoadmapParams(unknown_is_obstacle=unknown_is_obstacle))
        assert segments_blocked(obs, a, b).tolist() == expected
    # Astronomical coordinates lose all precision on the way to the map, but give an answer.
    huge = segments_blocked(obs, a * 1e25, b * 1e25)
    assert huge.shape == (4,)


def test_a_radius_far_larger_than_the_map_blocks_everything_at_once() -> None:
    # A robot radius typed in millimetres (300 m on a 0.05 m grid): a dilation kernel of
    # 12001 x 12001 cells would take minutes; the distance transform does not care.
    grid = np.zeros((400, 300))
    grid[200, 150] = 100
    blocked = obstacles(occupancy(grid, 0.05), RoadmapParams(robot_radius=300.0)).blocked
    assert blocked.all()
