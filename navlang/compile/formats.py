"""What a path format needs of its world before it is written (DECISIONS Round 2).

2-D formats drop a coordinate, so they are written in the map plane (`navlang.world.plane`);
the nav2-yaml waypoints file is read in `map` by the RViz panel whatever it says, so a world in
another frame gets a warning. 3-D formats (`json`, `csv`) need nothing.
"""

from __future__ import annotations

from navlang.diagnostics import Diagnostic, warning
from navlang.world.config import value_span
from navlang.world.model import World
from navlang.world.plane import map_plane_problem

# The path formats whose coordinates are (x, y) in the map plane.
PLANAR_FORMATS = frozenset({"geojson", "nav2-yaml", "ros-path", "rmf-task"})
# The frame every pose of a nav2-yaml waypoints file is read in by the RViz Nav2 panel.
RVIZ_FRAME = "map"


def format_diagnostics(world: World, path_format: str) -> list[Diagnostic]:
    """E340 when a 2-D format has no map plane in `world`; W520 when nav2-yaml's frame is
    not `map`."""
    found: list[Diagnostic] = []
    if path_format in PLANAR_FORMATS:
        problem = map_plane_problem(world, f"`--format {path_format}`")
        if problem is not None:
            found.append(problem)
    if path_format == "nav2-yaml" and world.config.frame != RVIZ_FRAME:
        found.append(_frame_warning(world))
    return found


def _frame_warning(world: World) -> Diagnostic:
    config = world.config
    message = (
        f"the waypoints file is in the frame `{config.frame}`, but the RViz Nav2 panel reads "
        f"every pose in `{RVIZ_FRAME}`"
    )
    help = (
        f"the file is written; drive it only where `{config.frame}` and `{RVIZ_FRAME}` "
        f'coincide, or set `frame = "{RVIZ_FRAME}"` with a `map_from_world` into the map frame'
    )
    where = value_span(config.path, "world", "frame")
    if where is None:
        return warning("W520", message, help=help, file=config.path.as_posix())
    return warning("W520", message, where, "not the map frame", help=help)
