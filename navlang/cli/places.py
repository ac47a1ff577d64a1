"""Places given by coordinates on the command line (`--at X,Y[,Z]`, `--near X,Y[,Z]`): the
argument type and how a point and a distance are printed, shared by `landmark add` and
`roadmap`."""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Sequence

# The options whose value is a `point`. argparse takes `-5,-10` after them for an option, since
# only a lone negative number looks like a value to it; real maps have negative coordinates.
POINT_OPTIONS = ("--at", "--near")
_NEGATIVE = re.compile(r"-[0-9.]")


def point(text: str) -> tuple[float, ...]:
    """`X,Y` or `X,Y,Z`: finite numbers in the world's frame coordinates (metres)."""
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        values = ()
    if len(values) not in (2, 3) or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(
            f"{text}: expected X,Y or X,Y,Z (numbers in metres, separated by commas)"
        )
    from navlang.world.ranges import MAX_COORDINATE

    if any(abs(v) > MAX_COORDINATE for v in values):
        raise argparse.ArgumentTypeError(
            f"{text}: a coordinate is over {MAX_COORDINATE:g} m from the origin, as no pose "
            "graph's may be"
        )
    return values


def glued(argv: Sequence[str]) -> list[str]:
    """`argv` with `--near -5,-10` written `--near=-5,-10`, which argparse reads as meant."""
    out: list[str] = []
    for word in argv:
        if out and out[-1] in POINT_OPTIONS and _NEGATIVE.match(word):
            out[-1] = f"{out[-1]}={word}"
        else:
            out.append(word)
    return out


def shown(values: tuple[float, ...]) -> str:
    return "(" + ", ".join(f"{v:g}" for v in values) + ")"


def metres(distance: float) -> str:
    return f"{distance:.2f} m"
