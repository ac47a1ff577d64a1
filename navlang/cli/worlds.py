"""Which world a command works in (DECISIONS: World discovery), shared by every command.

`--world` names a `world.toml` or the folder holding it; without it, commands over programs
look from each program's folder upward and commands over a world from the current folder.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from navlang.cli.common import UsageError, existing_path
from navlang.workspace.worlds import landmark_table
from navlang.world.discover import FILENAME, find_world

__all__ = ["add_world_option", "landmark_table", "world_argument", "world_near"]


def add_world_option(parser: argparse.ArgumentParser, *, over_programs: bool = True) -> None:
    where = "each program's folder" if over_programs else "the current folder"
    parser.add_argument(
        "--world",
        metavar="PATH",
        help=f"world.toml or its folder (default: the nearest one from {where} upward)",
    )


def world_argument(text: str | Path) -> Path:
    """The `world.toml` that `--world TEXT` names (UsageError when there is none)."""
    path = existing_path(str(text))
    if path.is_dir():
        path = path / FILENAME
        if not path.is_file():
            raise UsageError(f"no {FILENAME} in {text}")
    elif path.suffix.lower() != ".toml":
        raise UsageError(f"--world {text}: give a world file (world.toml) or the folder holding it")
    return path


def world_near(given: str | Path | None, near: Path) -> Path | None:
    """`--world` when given, else the nearest `world.toml` from `near` upward (or None)."""
    if given is not None:
        return world_argument(given)
    return find_world(near)
