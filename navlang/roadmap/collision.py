"""Segments against the occupancy grid: the supercover test of roadmap edges.

Grid coordinates: with the map origin (ox, oy, yaw) and resolution s, a frame point p has
continuous grid coordinates (u, v) = R(-yaw) (p - (ox, oy)) / s; cell (row r, column c) is the
closed square [c, c+1] x [r, r+1] (row 0 is the bottom of the image, as in ROS). A segment
*touches* a cell when it meets that closed square, so a segment through a grid corner touches
all four cells there and one along a grid line touches both sides (DECISIONS: the supercover,
corners included). Cells within 1e-9 of a cell width of the segment count as touched, so
float rounding never lets a segment slip through a corner.

Blocked cells: occupied (value >= 100) cells, plus unknown ones (< 0) with
`unknown_is_obstacle`, then inflated by `robot_radius`: a cell is blocked when the centre of a
blocked cell is within `robot_radius` of its centre. Cells outside the map are unknown.

The test is vectorised by columns: a segment is walked along its longer grid axis, and for
each column it crosses, the span of rows it touches is checked against that column's runs of
blocked cells with one binary search, whatever the span's length.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from navlang.world.model import OccupancyMap
from navlang.world.settings import RoadmapParams

_EPS = 1e-9
_OCCUPIED = 100
# (segment, column) pairs handled at once, and grid cells scanned at once for runs: bound
# the temporary arrays.
_CHUNK = 1 << 21
_CELLS = 1 << 24

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True)
class Obstacles:
    """Blocked cells of one map, ready for segment queries."""

    occupancy: OccupancyMap
    blocked: BoolArray  # (rows, cols)
    outside_blocked: bool  # cells outside the map (unknown) block

    @property
    def shape(self) -> tuple[int, int]:
        rows, cols = self.blocked.shape
        return int(rows), int(cols)


def obstacles(occupancy: OccupancyMap, params: RoadmapParams) -> Obstacles:
    grid = np.asarray(occupancy.grid).astype(np.int16)
    blocked = grid >= _OCCUPIED
    if params.unknown_is_obstacle:
        blocked |= grid < 0
    reach = params.robot_radius / occupancy.resolution
    if reach > 0 and blocked.size:
        blocked = _inflate(blocked, reach, params.unknown_is_obstacle)
    return Obstacles(occupancy, blocked, params.unknown_is_obstacle)


def _inflate(blocked: BoolArray, reach: float, border_blocked: bool) -> BoolArray:
    """Cells whose centre is within `reach` cells of a blocked cell's centre (di² + dj² <=
    reach²), from the exact Euclidean distance transform: linear in the map's cells whatever
    the radius (a dilation kernel would grow with reach², and a radius typed in millimetres
    would take minutes). With a blocking outside, the nearest outside cell is straight across
    the nearest border."""
    from scipy.ndimage import distance_transform_edt

    rows, cols = blocked.shape
    limit = reach + _EPS
    if blocked.any():
        inflated: BoolArray = distance_transform_edt(~blocked) <= limit
    else:
        inflated = np.zeros_like(blocked)
    if border_blocked:
        r = np.arange(rows)
        c = np.arange(cols)
        to_row_border = np.minimum(r + 1, rows - r)[:, None]
        to_col_border = np.minimum(c + 1, cols - c)[None, :]
        inflated |= np.minimum(to_row_border, to_col_border) <= limit
    return inflated


def grid_coordinates(occupancy: OccupancyMap, xy: FloatArray) -> FloatArray:
    """(n, 2) frame x, y → (n, 2) continuous grid (u = column, v = row) coordinates."""
    ox, oy, yaw = occupancy.origin
    c, s = math.cos(yaw), math.sin(yaw)
    dx = xy[:, 0] - ox
    dy = xy[:, 1] - oy
    u = (c * dx + s * dy) / occupancy.resolution
    v = (-s * dx + c * dy) / occupancy.resolution
    return np.stack([u, v], axis=1)


def segments_blocked(obs: Obstacles, a: FloatArray, b: FloatArray) -> BoolArray:
    """Whether each frame segment a[i]–b[i] ((n, 2) or (n, 3); z is ignored) touches a
    blocked cell."""
    if a.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    ga = grid_coordinates(obs.occupancy, np.asarray(a, dtype=np.float64)[:, :2])
    gb = grid_coordinates(obs.occupancy, np.asarray(b, dtype=np.float64)[:, :2])
    rows, cols = obs.shape
    leaves, missed = _clip(ga, gb, rows, cols)
    # The walk visits every column a segment spans: past the map's margin only unknown cells
    # lie, so a segment's part out there decides nothing but `outside_blocked`.
    result = np.zeros(a.shape[0], dtype=bool)
    if obs.outside_blocked:
        result |= leaves
    walk = ~missed & ~result
    steep = np.abs(gb[:, 1] - ga[:, 1]) > np.abs(gb[:, 0] - ga[:, 0])
    flat = ~steep & walk
    steep &= walk
    if flat.any():
        result[flat] = _walk(_Runs(obs.blocked.T), obs.outside_blocked, ga[flat], gb[flat])
    if steep.any():
        # Walk steep segments by rows: swap the axes of the points and the grid.
        result[steep] = _walk(
            _Runs(obs.blocked), obs.outside_blocked, ga[steep][:, ::-1], gb[steep][:, ::-1]
        )
    return result


def _clip(ga: FloatArray, gb: FloatArray, rows: int, cols: int) -> tuple[BoolArray, BoolArray]:
    """Clip grid segments in place to the map plus a one-cell margin (Liang-Barsky).
    Returns which segments leave that box and which miss it entirely. Segments inside the
    box keep their exact endpoints."""
    low = np.array([-1.0, -1.0])
    high = np.array([cols + 1.0, rows + 1.0])
    d = gb - ga
    t0 = np.zeros(ga.shape[0])
    t1 = np.ones(ga.shape[0])
    missed = np.zeros(ga.shape[0], dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        for axis in (0, 1):
            for p, q in (
                (-d[:, axis], ga[:, axis] - low[axis]),
                (d[:, axis], high[axis] - ga[:, axis]),
            ):
                parallel = p == 0
                missed |= parallel & (q < 0)
                r = q / np.where(parallel, 1.0, p)
                t0 = np.where(~parallel & (p < 0), np.maximum(t0, r), t0)
                t1 = np.where(~parallel & (p > 0), np.minimum(t1, r), t1)
    missed |= t0 > t1
    leaves = missed | (t0 > 0) | (t1 < 1)
    start = ~missed & (t0 > 0)
    stop = ~missed & (t1 < 1)
    ga_new = ga + t0[:, None] * d
    gb_new = ga + t1[:, None] * d
    ga[start] = ga_new[start]
    gb[stop] = gb_new[stop]
    return leaves, missed


def cells_touched(
    obs: Obstacles, a: FloatArray, b: FloatArray, *, clip: bool = False
) -> set[tuple[int, int]]:
    """The (row, column) cells one segment touches, inside or outside the map: the same walk
    as `segments_blocked`, spelled out (used by the tests, the docs and the naming of edges
    through obstacles). With `clip`, only the part over the map and its one-cell margin is
    walked, so a segment to a vertex thousands of kilometres away costs no more than one
    across the map."""
    ga, gb = grid_coordinates(obs.occupancy, np.asarray([a[:2], b[:2]], dtype=np.float64))
    if clip:
        start, stop = ga[None, :].copy(), gb[None, :].copy()
        if _clip(start, stop, *obs.shape)[1][0]:
            return set()
        ga, gb = start[0], stop[0]
    steep = abs(gb[1] - ga[1]) > abs(gb[0] - ga[0])
    if steep:
        ga, gb = ga[::-1], gb[::-1]
    cols, lo, hi = _spans(ga[None, :], gb[None, :])[1:]
    cells = {(r, int(c)) for c, r0, r1 in zip(cols, lo, hi, strict=True) for r in range(r0, r1 + 1)}
    return {(c, r) for r, c in cells} if steep else cells


class _Runs:
    """The blocked cells of each line of a grid (`lines[l]` is line l, e.g. the transposed
    grid's lines are the map's columns) as maximal runs, sorted by (line, first cell): memory
    grows with the obstacles' outline, not with the map's area."""

    def __init__(self, lines: BoolArray) -> None:
        self.count, self.length = (int(x) for x in lines.shape)
        count = self.count
        keys, ends = [], []
        step = max(1, _CELLS // max(self.length, 1))
        for first in range(0, count, step):
            block = np.ascontiguousarray(lines[first : first + step]).astype(np.int8)
            edges = np.diff(block, axis=1, prepend=0, append=0)
            line, start = np.nonzero(edges == 1)
            stop = np.nonzero(edges == -1)[1]  # same order: one end per start
            keys.append((line + first).astype(np.int64) * self.length + start)
            ends.append(stop.astype(np.int64) - 1)
        self.keys = np.concatenate(keys) if keys else np.zeros(0, dtype=np.int64)
        self.ends = np.concatenate(ends) if ends else np.zeros(0, dtype=np.int64)

    def any_blocked(
        self, line: npt.NDArray[np.int64], lo: npt.NDArray[np.int64], hi: npt.NDArray[np.int64]
    ) -> BoolArray:
        """Whether cells lo..hi (inclusive, inside the line) of each line hold a blocked cell:
        the last run starting at or before hi must belong to the line and reach lo."""
        if self.keys.size == 0:
            return np.zeros(line.shape[0], dtype=bool)
        at = np.searchsorted(self.keys, line * self.length + hi, side="right") - 1
        run = np.maximum(at, 0)
        hit: BoolArray = (at >= 0) & (self.keys[run] >= line * self.length) & (self.ends[run] >= lo)
        return hit


def _spans(
    a: FloatArray, b: FloatArray
) -> tuple[
    npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.int64]
]:
    """For segments with |du| >= |dv|: (segment, column, first row, last row) of every column
    each touches."""
    u0 = np.minimum(a[:, 0], b[:, 0])
    u1 = np.maximum(a[:, 0], b[:, 0])
    first = np.ceil(u0 - _EPS).astype(np.int64) - 1
    last = np.floor(u1 + _EPS).astype(np.int64)
    counts = last - first + 1
    seg = np.repeat(np.arange(a.shape[0], dtype=np.int64), counts)
    offsets = np.arange(seg.shape[0], dtype=np.int64) - np.repeat(
        np.cumsum(counts) - counts, counts
    )
    col = first[seg] + offsets
    du = b[:, 0] - a[:, 0]
    slope = np.divide(b[:, 1] - a[:, 1], du, out=np.zeros_like(du), where=du != 0)
    ua = np.maximum(col, u0[seg])
    ub = np.minimum(col + 1, u1[seg])
    va = a[seg, 1] + (ua - a[seg, 0]) * slope[seg]
    vb = a[seg, 1] + (ub - a[seg, 0]) * slope[seg]
    lo = np.ceil(np.minimum(va, vb) - _EPS).astype(np.int64) - 1
    hi = np.floor(np.maximum(va, vb) + _EPS).astype(np.int64)
    return seg, col, lo, hi


def _walk(runs: _Runs, outside_blocked: bool, a: FloatArray, b: FloatArray) -> BoolArray:
    """Segments (|du| >= |dv|) against the runs of the grid's columns."""
    rows, cols = runs.length, runs.count
    result = np.zeros(a.shape[0], dtype=bool)
    per_segment = np.floor(np.abs(b[:, 0] - a[:, 0])).astype(np.int64) + 3
    bounds = np.searchsorted(np.cumsum(per_segment), np.arange(0, per_segment.sum(), _CHUNK))
    starts = [*bounds.tolist(), a.shape[0]]
    for start, stop in itertools.pairwise(starts):
        if start == stop:
            continue
        seg, col, lo, hi = _spans(a[start:stop], b[start:stop])
        inside = (col >= 0) & (col < cols)
        some = inside & (hi >= 0) & (lo < rows)  # the span reaches into the map
        hits = np.zeros(seg.shape[0], dtype=bool)
        hits[some] = runs.any_blocked(
            col[some], np.maximum(lo[some], 0), np.minimum(hi[some], rows - 1)
        )
        if outside_blocked:
            hits |= ~inside | (lo < 0) | (hi >= rows)
        result[start:stop] = np.bincount(seg[hits], minlength=stop - start) > 0
    return result
