"""Finding `world.toml` from a folder upward: kept apart from the config reader so that
`navlang check` on a program with no world imports neither tomllib nor the world model."""

from __future__ import annotations

import os
from pathlib import Path

FILENAME = "world.toml"


def find_world(start: Path) -> Path | None:
    """The nearest `world.toml` in `start` (a folder) or `start`'s folder, then its parents.
    A relative `start` gives a path relative to the current folder."""
    folder = start if start.is_dir() else start.parent
    here = folder.absolute()
    for candidate in (here, *here.parents):
        found = candidate / FILENAME
        if found.is_file():
            if start.is_absolute():
                return found
            return Path(os.path.relpath(found))
    return None
