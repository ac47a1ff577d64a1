"""Thumbnail file names: `thumbnails/NAME.png` with NAME made safe for every file system."""

from __future__ import annotations

import hashlib
import re

UNSAFE = re.compile(r"[^A-Za-z0-9_-]")


def thumbnail_name(name: str) -> str:
    """`NAME.png` when the name is plain letters, digits, `_` and `-`; otherwise the unsafe
    characters become `_` and a short hash of the name keeps two names (`a b`, `a/b`) from
    sharing a file."""
    safe = UNSAFE.sub("_", name)
    if safe == name and name:
        return f"{name}.png"
    digest = hashlib.sha1(name.encode("utf-8")).hexdigest()[:8]
    return f"{safe[:64]}-{digest}.png"
