"""Thumbnail file names: `thumbnails/NAME.png` with NAME made safe for every file system."""

from __future__ import annotations

import hashlib
import re

UNSAFE = re.compile(r"[^A-Za-z0-9_-]")


# File systems allow 255 bytes per name; a long landmark name is cut well inside that.
MAX_STEM = 64


def thumbnail_name(name: str, taken: str | None = None) -> str:
    """`NAME.png` when the name is plain letters, digits, `_` and `-` (at most MAX_STEM of
    them); otherwise the unsafe characters become `_`, the stem is cut to MAX_STEM, and a short
    hash of the name keeps two names (`a b`, `a/b`) from sharing a file.

    `taken` is the file name the landmark's current entry uses: a replacement crop gets the
    other of two names (`NAME.png`, `NAME.1.png`), so that it is written beside the old one and
    the landmark file can switch from one to the other in a single write."""
    safe = UNSAFE.sub("_", name)
    if safe == name and name and len(name) <= MAX_STEM:
        stem = name
    else:
        stem = f"{safe[:MAX_STEM]}-{hashlib.sha1(name.encode('utf-8')).hexdigest()[:8]}"
    return f"{stem}.1.png" if taken == f"{stem}.png" else f"{stem}.png"
