"""The roadmap cache folder, shared by processes, pytest-xdist workers and CI jobs.

Entries are `roadmap-<key>.npz` (`navlang.roadmap.cache`: the key covers every input and
navlang's code). Concurrent writers are safe: each entry is written to a temporary file in the
cache folder and renamed over the name, so a reader sees a whole entry or none, and a reader
still checks the entry's digest, so even a file damaged some other way is only a miss. The
folder is bounded: after a store, least-recently-used entries (a hit refreshes an entry's
modification time) are removed until the folder fits `max_bytes`. The cache is best effort: a
folder that cannot be read or written only means building.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from navlang.files import ReadError, WriteError, read_regular, write_atomic

if TYPE_CHECKING:  # the command line reads DEFAULT_MAX_MB without numpy
    from navlang.roadmap.model import Roadmap
    from navlang.world.model import World

DEFAULT_MAX_MB = 1024
PREFIX = "roadmap-"
SUFFIX = ".npz"
# An entry is a few arrays per node and edge; past this it cannot be one of ours.
ENTRY_LIMIT = 2**31


@dataclass(frozen=True)
class RoadmapCache:
    """A cache folder and the most its entries may take."""

    folder: Path
    max_bytes: int = DEFAULT_MAX_MB * 1024 * 1024


def cached_roadmap(
    world: World,
    cache: RoadmapCache | None,
    progress: Callable[[float], None] | None = None,
) -> Roadmap:
    """The world's roadmap: the cache folder's entry for exactly these inputs, else built (and
    then stored there). `cache=None` means no cache."""
    from navlang.roadmap.build import build_roadmap
    from navlang.roadmap.cache import cache_key, decode, encode

    if cache is None:
        return build_roadmap(world, progress=progress)
    key = cache_key(world)
    entry = cache.folder / f"{PREFIX}{key}{SUFFIX}"
    try:
        # A FIFO or device placed as an entry must not hang the run: only a regular file.
        cached = decode(read_regular(entry, ENTRY_LIMIT), world, key)
    except ReadError:
        cached = None
    if cached is not None:
        # The modification time is the entry's last use, which eviction goes by.
        with contextlib.suppress(OSError):
            os.utime(entry)
        return cached
    roadmap = build_roadmap(world, progress=progress)
    with contextlib.suppress(WriteError):
        write_atomic(entry, encode(roadmap, key))
        evict(cache.folder, cache.max_bytes, keep=entry)
    return roadmap


def evict(folder: Path, max_bytes: int, keep: Path | None = None) -> None:
    """Remove least-recently-used entries until the folder's entries fit `max_bytes`; `keep`,
    the entry just stored, stays. Other processes may remove the same files at the same time:
    a file already gone is no error. (Temporary files of writers that died are removed by
    `write_atomic`.)"""
    entries: list[tuple[int, str, int, Path]] = []
    try:
        names = list(folder.iterdir())
    except OSError:
        return
    for path in names:
        if not (path.name.startswith(PREFIX) and path.name.endswith(SUFFIX)) or path == keep:
            continue
        try:
            info = path.stat()
        except OSError:
            continue
        entries.append((info.st_mtime_ns, path.name, info.st_size, path))
    total = sum(size for _, _, size, _ in entries)
    if keep is not None:
        with contextlib.suppress(OSError):
            total += keep.stat().st_size
    for _, _, size, path in sorted(entries):
        if total <= max_bytes:
            break
        with contextlib.suppress(OSError):
            path.unlink()
        total -= size
