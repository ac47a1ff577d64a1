"""How the outputs write numbers: rounded to 1e-6 (lengths, coordinates, seconds), so the bytes
do not depend on the last bits of a float sum."""

from __future__ import annotations


def num(x: float) -> float:
    """Rounded to 1e-6, without negative zero."""
    return round(float(x), 6) + 0.0


def plain(x: float) -> str:
    """`num(x)` as text with every digit kept and no trailing `.0`: `90`, `0.25`, `1234567`
    (not `1.23457e+06`)."""
    text = repr(num(x))
    return text.removesuffix(".0")
