"""Fixed colours of every picture (RGB). Path segments use the Okabe-Ito colours without
yellow (too faint on white), then two of Paul Tol's, all distinguishable with the common
colour-vision deficiencies; segments of the ninth command on reuse the list in order."""

from __future__ import annotations

from navlang.render.scene import RGB

SEGMENTS: tuple[RGB, ...] = (
    (0, 114, 178),  # blue
    (213, 94, 0),  # vermillion
    (0, 158, 115),  # bluish green
    (204, 121, 167),  # reddish purple
    (230, 159, 0),  # orange
    (86, 180, 233),  # sky blue
    (136, 34, 85),  # wine
    (153, 153, 51),  # olive
)

BACKGROUND: RGB = (255, 255, 255)
FREE: RGB = (255, 255, 255)
OCCUPIED: RGB = (70, 70, 70)
UNKNOWN: RGB = (228, 228, 228)
GRID: RGB = (214, 222, 232)
POSE_GRAPH_EDGE: RGB = (120, 120, 120)
ADDED_EDGE: RGB = (165, 165, 165)
NODE: RGB = (120, 120, 120)
LANDMARK: RGB = (40, 40, 40)
AVOIDED: RGB = (200, 30, 30)
# Path steps over a pose-graph edge that crosses an obstacle: black dashes over the path's
# colour, readable on every segment colour and in grey scale.
THROUGH_OBSTACLE: RGB = (0, 0, 0)
TEXT: RGB = (20, 20, 20)
MUTED_TEXT: RGB = (90, 90, 90)
PANEL: RGB = (250, 250, 250)
PANEL_EDGE: RGB = (200, 200, 200)


def segment_colour(index: int) -> RGB:
    return SEGMENTS[index % len(SEGMENTS)]
