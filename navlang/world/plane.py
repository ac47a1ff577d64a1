"""The map plane: the one rule for every 2-D output (DECISIONS Round 2).

Route export, `geojson`, `nav2-yaml`, `ros-path` and the RMF nav graph and task drop a
coordinate. They are written in the map plane: the frame's (x, y) after `map_from_world`
when the world gives it, else the world frame itself when `up` is +z. A world whose frame up
is anything else has no plane to write in (x and the height would be taken for x and y,
nodes would collapse onto each other), so those outputs are refused with the exact
`map_from_world` line that fixes it.

Pure Python, no numpy: the path writers and the check of a world both call it.
"""

from __future__ import annotations

from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.source import Span
from navlang.world.model import World
from navlang.world.settings import WorldConfig

# For each `up` of world.toml, a rotation taking that axis to +z (rigid, determinant +1) and
# keeping as much of the world's axes as possible, written as the user would put it in
# `[world]`. The help of E340 quotes these.
MAP_FROM_WORLD_FOR_UP = {
    "z": "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]",
    "-z": "[[1,0,0,0],[0,-1,0,0],[0,0,-1,0],[0,0,0,1]]",
    "y": "[[1,0,0,0],[0,0,-1,0],[0,1,0,0],[0,0,0,1]]",
    "-y": "[[1,0,0,0],[0,0,1,0],[0,-1,0,0],[0,0,0,1]]",
    "x": "[[0,1,0,0],[0,0,1,0],[1,0,0,0],[0,0,0,1]]",
    "-x": "[[0,1,0,0],[0,0,-1,0],[-1,0,0,0],[0,0,0,1]]",
}
UP_TOLERANCE = 1e-6


def map_from_world_line(up: str) -> str:
    """The `world.toml` line that puts a world with this `up` into the map plane."""
    return f"map_from_world = {MAP_FROM_WORLD_FOR_UP[up]}"


def _written(config: WorldConfig, key: str) -> Span | None:
    from navlang.world.config import value_span

    return value_span(config.path, "world", key)


def frame_problem(config: WorldConfig, message: str, help: str) -> Diagnostic:
    """An E340 where `world.toml` says how the frame is oriented: `map_from_world`, else
    `up`, else the whole file when neither key is written."""
    return _problem(
        config, _written(config, "map_from_world") or _written(config, "up"), message, help
    )


def _problem(config: WorldConfig, where: Span | None, message: str, help: str) -> Diagnostic:
    if where is None:
        return error("E340", message, help=help, file=config.path.as_posix())
    return error("E340", message, where, help=help)


def in_map_plane(up: tuple[float, float, float]) -> bool:
    """True when the frame's up vector is +z, so (x, y) is the map plane."""
    x, y, z = up
    return abs(x) <= UP_TOLERANCE and abs(y) <= UP_TOLERANCE and abs(z - 1.0) <= UP_TOLERANCE


def map_plane_problem(world: World, output: str) -> Diagnostic | None:
    """None when `output` (a 2-D output's name, e.g. `geojson`, `the route export`) can be
    written in `world`'s map plane; else the E340 to report, its help the line to add."""
    if in_map_plane(world.up):
        return None
    config = world.config
    shown = ", ".join(f"{round(c, 6) + 0.0:g}" for c in world.up)
    given = _written(config, "map_from_world")
    cause = (
        f"its `map_from_world` takes the up axis `{config.up}` to ({shown}), not to +z"
        if given is not None
        else f'its `up` is "{config.up}", not "z", and it gives no `map_from_world`'
    )
    return _problem(
        config,
        given or _written(config, "up"),
        f"{output} is 2-D and needs the map plane, but the world has none: {cause}",
        f'add `{map_from_world_line(config.up)}` to `[world]` (for `up = "{config.up}"`: it '
        "turns the up axis onto +z, so x and y lie in the floor plane)",
    )


def require_map_plane(world: World, output: str) -> None:
    """Raise `DiagnosticError` with `map_plane_problem` when there is one. Every 2-D output
    calls this before writing: its coordinates are then the frame's (x, y)."""
    problem = map_plane_problem(world, output)
    if problem is not None:
        raise DiagnosticError([problem])


# The `crs` member every GeoJSON navlang writes carries, as Nav2's own sample route graphs do
# (nav2_route/graphs/sample_graph.geojson). Nav2 ignores it; GIS tools (GDAL, QGIS) need one to
# open the file at all, and a metric one keeps lengths in metres. The coordinates are the map
# plane's metres, not longitude and latitude, whatever this name says (docs/formats.md).
GEOJSON_CRS = {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::3857"}}
