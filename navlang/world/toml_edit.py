"""Editing `world.toml` in place, for the tools that create a world's files: tomlkit keeps the
user's comments, key order and layout (tomllib only reads)."""

from __future__ import annotations


def with_world_key(text: str, key: str, value: str) -> str:
    """`text` with `key = "value"` set in the `[world]` table (appended when new)."""
    import tomlkit  # only when a file is created: no other command needs it

    document = tomlkit.parse(text)
    world = document.get("world")
    if world is None:
        world = tomlkit.table()
        document["world"] = world
    world[key] = value
    return tomlkit.dumps(document)
