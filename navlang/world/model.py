"""Typed data of a loaded world. Readers fill these; the roadmap, compiler and tools read them.

Node ids are the pose graph's own vertex ids everywhere (DECISIONS: Positions, spans, ids).
Array fields are numpy arrays, typed loosely here so this module stays cheap to import.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from navlang.diagnostics import Diagnostic
from navlang.world.seen_from import SeenFrom
from navlang.world.settings import WorldConfig


@dataclass(frozen=True)
class PoseGraph:
    """`ids` (n,) int64 vertex ids in file order (sorted for an edges-only g2o file);
    `positions` (n, 3) float64 (world coordinates as read; `World.posegraph` holds them in
    frame coordinates); `edges` (m, 2) int64 pairs of vertex ids as the file lists them (may
    hold self-loops and duplicates; the roadmap cleans them). `skipped` counts ignored g2o
    tags; `format` is the format that was read; `warnings` the non-fatal findings.

    `orientations` (n, 4) float64 unit quaternions (qx, qy, qz, qw), finite, one per row of
    `ids`: the rotation taking the keypose's body frame (x forward, along camera 0's optical
    axis; y left; z up) into world coordinates as read, into frame coordinates in
    `World.posegraph`. None when they are unknown: not every keypose of a JSON file gives
    one, or `map_from_world` is no rotation (with scale).
    `navlang/world/posegraph.py` has the conventions of each format and the helpers."""

    source: Path
    ids: Any
    positions: Any
    edges: Any
    orientations: Any = None
    skipped: dict[str, int] = field(default_factory=dict)
    indefinite_information: int = 0
    format: str = ""
    warnings: tuple[Diagnostic, ...] = ()

    def index(self) -> dict[int, int]:
        """Vertex id -> row, for look-ups of a few ids (landmarks)."""
        return {int(i): row for row, i in enumerate(self.ids.tolist())}


@dataclass(frozen=True)
class OccupancyMap:
    """A ROS map_server map. `grid` is (rows, cols) int8 with row 0 the *bottom* row of the
    image (cell (0, 0) is the lower-left pixel): 100 occupied, 0 free, -1 unknown (`scale`
    and `raw` modes also give values in between). `origin` is (x, y, yaw) of the lower-left
    corner of cell (0, 0) in frame coordinates; `navlang.world.occupancy` has the
    world <-> cell transforms."""

    source: Path
    image: Path
    resolution: float
    origin: tuple[float, float, float]
    grid: Any
    negate: bool = False
    occupied_thresh: float = 0.65
    free_thresh: float = 0.196
    mode: str = "trinary"
    warnings: tuple[Diagnostic, ...] = ()
    # (size, mtime in ns) of `image` just before it was read: the map YAML names the image, so
    # whoever keeps a loaded map checks this to notice an edited image.
    image_stamp: tuple[int, int] | None = None


@dataclass(frozen=True)
class Landmark:
    """One entry of the landmark file. `node` is the roadmap node (defaults to the keyframe's
    node); `line` is its line in the landmark file, for diagnostics."""

    name: str
    node: int
    line: int
    keyframe: int | None = None
    label: str | None = None
    camera: int | None = None
    bbox: tuple[float, float, float, float] | None = None
    thumbnail: str | None = None
    seen_from: tuple[SeenFrom, ...] = ()  # where `landmark find --save` found it


@dataclass(frozen=True)
class Camera:
    """One camera of the rig (`navlang/world/rig.py`). `K` is (fx, fy, cx, cy) in pixels with
    pixel centres at integer coordinates; `R` (3, 3), `t` (3,) take reference-camera (camera 0)
    coordinates into this camera's; `dist` is OpenCV's (k1, k2, p1, p2[, k3[, k4, k5, k6]]);
    `line` is the camera's line in the rig file, for diagnostics."""

    name: str
    width: int
    height: int
    K: tuple[float, float, float, float]
    R: Any
    t: Any
    dist: tuple[float, ...] = ()
    line: int = 0


@dataclass(frozen=True)
class Rig:
    """`sphere_radius` is the paper's r: the distance (metres) at which the cameras' images
    are stitched, so objects at that distance line up exactly between cameras."""

    source: Path
    cameras: tuple[Camera, ...]
    sphere_radius: float = 5.0


@dataclass(frozen=True)
class World:
    """A loaded world. `posegraph.positions` are in frame coordinates (after
    `map_from_world`), and so are `posegraph.orientations` (turned by its rotation); `up` is
    the unit up vector in frame coordinates; `warnings` holds the non-fatal findings of
    loading (e.g. indefinite information matrices)."""

    config: WorldConfig
    posegraph: PoseGraph
    landmarks: dict[str, Landmark]
    map: OccupancyMap | None = None
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    warnings: list[Diagnostic] = field(default_factory=list)
