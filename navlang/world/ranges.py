"""The range of every coordinate of a world, in metres (positions in frame coordinates, a map's
origin) and of the entries of `map_from_world`: a million million metres, far beyond any place a
robot maps, and far enough from float64's limit that distances, their squares and grid
coordinates stay finite. A map cell is at least `MIN_RESOLUTION` metres wide.

A module of its own, without the world model's classes: `world.toml`'s reader checks
`map_from_world` with it on `navlang check`'s start-up.
"""

MAX_COORDINATE = 1e12
MIN_RESOLUTION = 1e-6
