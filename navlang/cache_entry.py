"""One entry of the cache folder (`navlang.cachedir`) as bytes: named arrays and a JSON text in
one `.npz`, under a header that repeats the entry's format and key and carries a digest of the
contents. `unpack` gives None for anything that is not exactly such an entry (another key or
format, a truncated or altered file), so a damaged entry is a miss, never a wrong answer."""

from __future__ import annotations

import hashlib
import io
import json
import zipfile
from typing import Any

import numpy as np


def navlang_version() -> str:
    """The installed navlang's version, part of every key."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("navlang")
    except PackageNotFoundError:  # run from a source tree that was never installed
        return "unknown"


def add_array(digest: Any, array: Any) -> None:
    """Feed an array to a hash: dtype, shape and bytes, so equal digests mean equal arrays."""
    data = np.ascontiguousarray(array)
    digest.update(f"{data.dtype.str}{data.shape}".encode())
    digest.update(data.tobytes())


def _contents_digest(meta: str, arrays: dict[str, Any], names: tuple[str, ...]) -> str:
    digest = hashlib.sha256(meta.encode())
    for name in names:
        add_array(digest, arrays[name])
    return digest.hexdigest()


def pack(fmt: str, key: str, meta: str, arrays: dict[str, Any]) -> bytes:
    names = tuple(arrays)
    header = {"format": fmt, "key": key, "digest": _contents_digest(meta, arrays, names)}
    buffer = io.BytesIO()
    np.savez(buffer, header=np.array(json.dumps(header)), meta=np.array(meta), **arrays)
    return buffer.getvalue()


def unpack(
    data: bytes, fmt: str, key: str, names: tuple[str, ...]
) -> tuple[str, dict[str, Any]] | None:
    """(meta text, arrays by name) of a sound entry of `fmt` for `key`, else None."""
    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as archive:
            header = json.loads(str(archive["header"]))
            meta = str(archive["meta"])
            arrays = {name: archive[name] for name in names}
    except (OSError, ValueError, KeyError, EOFError, TypeError, zipfile.BadZipFile):
        return None
    if header != {"format": fmt, "key": key, "digest": _contents_digest(meta, arrays, names)}:
        return None
    return meta, arrays
