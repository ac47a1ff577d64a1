"""The map panel's data: the occupancy map as an image and the roadmap, keyposes and landmarks
in the picture plane, with the colours of `navlang render` (the same palette and plane)."""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from navlang.lang.ast import quote
from navlang.render import palette
from navlang.render.project import Plane, map_raster
from navlang.render.scene import RGB
from navlang.roadmap.model import POSE_GRAPH, Roadmap
from navlang.world.model import World

# A scale (pixels per metre) at which map_raster merges no cells: the image keeps one pixel
# per cell and the browser zooms it itself.
FULL_RESOLUTION = 1e9


def colour(rgb: RGB) -> str:
    return "#{:02x}{:02x}{:02x}".format(*rgb)


def colours() -> dict[str, Any]:
    """The palette as CSS colours, so the page draws what `navlang render` draws."""
    return {
        "segments": [colour(c) for c in palette.SEGMENTS],
        "occupied": colour(palette.OCCUPIED),
        "unknown": colour(palette.UNKNOWN),
        "grid": colour(palette.GRID),
        "pose_graph_edge": colour(palette.POSE_GRAPH_EDGE),
        "added_edge": colour(palette.ADDED_EDGE),
        "node": colour(palette.NODE),
        "landmark": colour(palette.LANDMARK),
        "avoided": colour(palette.AVOIDED),
        "text": colour(palette.TEXT),
        "muted_text": colour(palette.MUTED_TEXT),
        "background": colour(palette.BACKGROUND),
    }


def plane_of(world: World) -> Plane:
    return Plane.facing(world.up)


@lru_cache(maxsize=4)
def plane_nodes(roadmap: Roadmap, up: tuple[float, float, float]) -> Any:
    """Every roadmap node in the picture plane (n, 2), once per roadmap (a roadmap is hashed by
    identity): projecting 1e5 nodes on every request would cost more than a compile."""
    return Plane.facing(up).project(roadmap.positions)


def _rounded(values: Any) -> list[float]:
    """Millimetres are plenty on screen, and keep a 1e5-node answer a few megabytes."""
    return [float(v) for v in np.round(np.asarray(values, dtype=np.float64).ravel(), 3)]


def map_payload(world: World, roadmap: Roadmap, with_images: set[int]) -> dict[str, Any]:
    """Flat arrays, not objects per node: JSON for 1e5 nodes stays small and fast to read.
    `nodes` are (u, v) plane metres in roadmap order; `edges` index pairs into them."""
    points = plane_nodes(roadmap, world.up)
    a, b, kinds = roadmap.edge_arrays()
    landmarks = []
    for mark in world.landmarks.values():
        if not roadmap.has_node(mark.node):
            continue
        index = roadmap.index(mark.node)
        landmarks.append(
            {
                "name": mark.name,
                "written": quote(mark.name),
                "label": mark.label,
                "node": mark.node,
                "keyframe": mark.keyframe,
                "at": _rounded(points[index]),
                "thumbnail": mark.thumbnail is not None,
            }
        )
    image = None
    if world.map is not None:
        raster = map_raster(world.map, plane_of(world), FULL_RESOLUTION)
        rows = int(raster.classes.shape[0])
        (a00, a01, a02), (a10, a11, a12) = raster.affine
        # The PNG's row 0 is the map's top row: flip the raster's row axis into the affine.
        image = {
            "width": int(raster.classes.shape[1]),
            "height": rows,
            "affine": [
                [a00, -a01, a01 * (rows - 1) + a02],
                [a10, -a11, a11 * (rows - 1) + a12],
            ],
        }
    return {
        "ids": [int(i) for i in roadmap.ids],
        "nodes": _rounded(points),
        "edges": [int(i) for i in np.column_stack([a, b]).ravel()],
        "pose_graph": [int(k == POSE_GRAPH) for k in kinds],
        "landmarks": landmarks,
        "keyframes": sorted(i for i in with_images if roadmap.has_node(i)),
        "map": image,
        "colours": colours(),
    }


def map_png(world: World) -> bytes | None:
    """The occupancy map as an RGBA PNG, top row first: obstacles and unknown cells in the
    palette's colours, free cells transparent (the page's grid shows through)."""
    if world.map is None:
        return None
    import cv2

    raster = map_raster(world.map, plane_of(world), FULL_RESOLUTION)
    classes = np.flipud(np.asarray(raster.classes))
    rgba = np.zeros((*classes.shape, 4), dtype=np.uint8)
    for index, rgb in enumerate(raster.colours):
        if rgb is not None:
            # OpenCV writes BGR(A).
            rgba[classes == index] = (rgb[2], rgb[1], rgb[0], 255)
    ok, data = cv2.imencode(".png", rgba)
    if not ok:  # pragma: no cover - OpenCV encodes any 8-bit image
        raise ValueError("cannot encode the map")
    return bytes(data.tobytes())
