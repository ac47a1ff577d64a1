"""A cache folder shared by processes, pytest-xdist workers and CI jobs (`--cache-dir`).

It holds `<kind>-<key>.bin` entries (the pose graphs of `navlang.world.graph_cache` and the
roadmaps of `navlang.roadmap.store`), each keyed by the content of its inputs and navlang's code,
so an entry is never stale. Concurrent writers are safe: an entry is written to a temporary file
in the folder and renamed over its name, so a reader sees a whole entry or none, and readers
check each entry's own digest, so even a file damaged another way is only a miss. The rename
replaces the name itself: a symlink that another job sharing the folder placed at an entry's
name is never written through, so it cannot point a store at a file outside the folder. The
folder is bounded: after each store, least-recently-used entries (a hit refreshes an entry's
modification time) are removed until the entries fit `max_bytes`. Best effort throughout: a
folder that cannot be read or written only means the work is done again. Stdlib only.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

from navlang.files import ReadError, WriteError, read_regular, write_atomic

DEFAULT_MAX_MB = 1024
SUFFIX = ".bin"
# Entries of earlier navlang versions: never read again, so every eviction removes them.
OLD_SUFFIXES = (".npz",)
# An entry is a few arrays per node and edge; past this it cannot be one of ours.
ENTRY_LIMIT = 2**31

T = TypeVar("T")


@dataclass(frozen=True)
class CacheFolder:
    """A cache folder and the most its entries may take."""

    folder: Path
    max_bytes: int = DEFAULT_MAX_MB * 1024 * 1024

    def entry(self, kind: str, key: str) -> Path:
        return self.folder / f"{kind}-{key}{SUFFIX}"


def unusable(folder: Path) -> str | None:
    """Why `folder` cannot be a cache folder, or None when it can; a missing one is created.
    Asked once per run, so that a mistyped `--cache-dir` is said, not only slow."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        return "it is not a folder"
    except OSError as exc:
        return (exc.strerror or str(exc)).lower()
    if not folder.is_dir():
        return "it is not a folder"
    if not os.access(folder, os.W_OK | os.X_OK):
        return "it cannot be written"
    return None


def refusal(folder: Path) -> str | None:
    """The warning every face gives for a cache folder that `unusable` refuses, else None."""
    why = unusable(folder)
    return (
        None
        if why is None
        else f"cache folder {folder} cannot be used ({why}); running without the cache"
    )


def through(
    cache: CacheFolder,
    kind: str,
    key: str,
    decode: Callable[[bytes], T | None],
    make: Callable[[], T],
    encode: Callable[[T], bytes | None],
) -> T:
    """The value of the entry `kind`-`key` (`decode` gives None for one that is not sound), else
    `make()`, stored with `encode` (None: not worth keeping)."""
    entry = cache.entry(kind, key)
    data = _read(entry)
    found = decode(data) if data is not None else None
    if found is not None:
        # The modification time is the entry's last use, which eviction goes by.
        with contextlib.suppress(OSError):
            os.utime(entry)
        return found
    made = make()
    payload = encode(made)
    if payload is not None:
        with contextlib.suppress(WriteError):
            # The folder is ours to make: library callers need not ask `unusable` first.
            write_atomic(entry, payload, parents=True, follow_symlinks=False)
            evict(cache.folder, cache.max_bytes, keep=entry)
    return made


def _read(path: Path) -> bytes | None:
    # Regular files only: a FIFO or device placed at the name must not hang the run.
    try:
        return read_regular(path, ENTRY_LIMIT)
    except ReadError:
        return None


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
        if not _is_entry(path.name) or path == keep:
            continue
        if path.name.endswith(OLD_SUFFIXES):
            with contextlib.suppress(OSError):
                path.unlink()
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


def _is_entry(name: str) -> bool:
    kind, dash, rest = name.partition("-")
    suffix = next((s for s in (SUFFIX, *OLD_SUFFIXES) if name.endswith(s)), None)
    return bool(dash) and kind.isalpha() and suffix is not None and len(rest) > len(suffix)
