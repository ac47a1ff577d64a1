"""Image features kept on disk, so a second search of the same keyframes describes nothing.

An entry is named by a SHA-256 over the image file's bytes, the feature code and parameters
(`features.py` itself, so any change to what is computed shows) and the OpenCV version: equal
keys mean the same input to the same deterministic computation. The entry repeats its key and
carries a digest of its arrays; anything that does not match (another key, a truncated or
damaged file) is a miss and is computed again, never an error. Entries are written through
the one write path (temporary file and rename), so a reader never sees half an entry; the
entry's layout and naming are the cache folder's (`navlang.cache_entry`, `navlang.cachedir`),
and so is its bound: after each search, least-recently-used entries go until the rest fit.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from navlang.cache_entry import pack, unpack
from navlang.cachedir import DEFAULT_MAX_MB, CacheFolder, evict
from navlang.files import ReadError, WriteError, read_regular, write_atomic
from navlang.pano import features as fe
from navlang.pano.features import Features

FORMAT = "navlang.features/2"
FOLDER = "features"
KIND = "features"  # entries are `features-<key>.bin`, the cache folder's naming
_ARRAYS = ("points", "descriptors", "colours", "colour_map", "size")


def _code_digest() -> str:
    return hashlib.sha256(Path(fe.__file__).read_bytes()).hexdigest()


class FeatureCache:
    """Entries under `folder`, at most `max_bytes` of them after `trim` (least recently used
    go first, as in the cache folder); `hits` and `misses` count this run's look-ups."""

    def __init__(self, folder: Path, max_bytes: int = DEFAULT_MAX_MB * 1024 * 1024) -> None:
        self.folder = folder
        self.max_bytes = max_bytes
        self.hits = 0
        self.misses = 0
        params = {
            "version": fe.VERSION,
            "scale": fe.IMAGE_SCALE,
            "opencv": cv2.__version__,
            "code": _code_digest(),
        }
        self._salt = json.dumps(params, sort_keys=True).encode()

    def key(self, data: bytes) -> str:
        digest = hashlib.sha256(FORMAT.encode())
        digest.update(self._salt)
        digest.update(data)
        return digest.hexdigest()

    def _path(self, key: str) -> Path:
        return CacheFolder(self.folder).entry(KIND, key)

    def load(self, key: str) -> Features | None:
        try:
            # Only a regular file: a FIFO or device placed as an entry must not hang the run.
            data = read_regular(self._path(key), 2**30)
        except ReadError:
            self.misses += 1
            return None
        found = decode(data, key)
        if found is None:
            self.misses += 1
        else:
            self.hits += 1
            with contextlib.suppress(OSError):  # the entry's last use, which `trim` goes by
                os.utime(self._path(key))
        return found

    def save(self, key: str, features: Features) -> None:
        try:
            write_atomic(
                self._path(key), encode(features, key), parents=True, follow_symlinks=False
            )
        except WriteError:
            return  # a read-only or full cache folder only costs time

    def trim(self) -> None:
        """Remove least-recently-used entries beyond `max_bytes`: once per search, not per
        entry, since a search stores one entry per image and each trim lists the folder."""
        evict(self.folder, self.max_bytes)


def encode(features: Features, key: str) -> bytes:
    arrays: dict[str, Any] = {
        "points": features.points,
        # SIFT descriptors are whole numbers 0 … 255 in float32: a byte each loses nothing.
        "descriptors": features.descriptors.astype(np.uint8),
        "colours": features.colours,
        "colour_map": features.colour_map,
        "size": np.array(features.size, np.int64),
    }
    return pack(FORMAT, key, "", arrays)


def decode(data: bytes, key: str) -> Features | None:
    """The features of an entry, or None when `data` is not a sound entry for `key`."""
    found = unpack(data, FORMAT, key, _ARRAYS)
    if found is None:
        return None
    arrays = found[1]
    points, descriptors = arrays["points"], arrays["descriptors"]
    colours, colour_map, size = arrays["colours"], arrays["colour_map"], arrays["size"]
    n = points.shape[0] if points.ndim == 2 else -1
    sound = (
        points.dtype == np.float32
        and points.shape == (n, 2)
        and descriptors.dtype == np.uint8
        and descriptors.shape == (n, 128)
        and colours.dtype == np.int16
        and colours.shape == (n,)
        and colour_map.dtype == np.int16
        and colour_map.ndim == 2
        and size.dtype == np.int64
        and size.shape == (2,)
        and bool((size > 0).all())
    )
    if not sound:
        return None
    width, height = (int(v) for v in size)
    return Features(points, descriptors.astype(np.float32), colours, colour_map, (width, height))
