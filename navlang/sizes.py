"""About how much memory a loaded object takes, for the budgets that decide what stays loaded
(the workspace's worlds, `load_world`'s memo): the bytes of every array reachable from it, and
a word or so for each item of the containers on the way. Arrays are counted by their `nbytes`,
so this module needs no numpy."""

from __future__ import annotations

from itertools import islice

# Items of a container looked into; the others are taken to be like them.
SAMPLE = 64


def approximate_bytes(value: object, depth: int) -> int:
    """About the bytes of `value`, looking `depth` levels into its attributes and items."""
    nbytes = getattr(value, "nbytes", None)
    if isinstance(nbytes, int):
        return nbytes
    if isinstance(value, bytes | str):  # the studio's crops
        return len(value)
    if depth == 0:
        return 0
    if isinstance(value, dict):
        return 100 * len(value) + _sampled(list(islice(value.values(), SAMPLE)), len(value), depth)
    if isinstance(value, list | tuple):
        return 8 * len(value) + _sampled(list(value[:SAMPLE]), len(value), depth)
    if hasattr(value, "__dict__"):
        return sum(approximate_bytes(item, depth - 1) for item in vars(value).values())
    return 0


def _sampled(items: list[object], count: int, depth: int) -> int:
    """The bytes of `count` items from those of the first few: a roadmap's id index holds a
    value per node, and walking them all would cost more than loading a small world."""
    if not items:
        return 0
    return sum(approximate_bytes(item, depth - 1) for item in items) * count // len(items)
