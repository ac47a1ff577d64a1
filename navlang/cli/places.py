"""Places given by coordinates on the command line (`--at X,Y[,Z]`, `--near X,Y[,Z]`): the
argument type and how a point and a distance are printed, shared by `landmark add` and
`roadmap`."""

from __future__ import annotations

import argparse
import math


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
    return values


def shown(values: tuple[float, ...]) -> str:
    return "(" + ", ".join(f"{v:g}" for v in values) + ")"


def metres(distance: float) -> str:
    return f"{distance:.2f} m"
