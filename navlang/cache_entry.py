"""One entry of a cache folder (`navlang.cachedir`, the feature cache) as bytes: a magic line,
a JSON header (the entry's format and key, a digest of the contents, where each array lies, a
JSON text of the entry's own) and the arrays back to back. `unpack` gives None for anything
that is not exactly such an entry (another key or format, a truncated or altered file), so a
damaged entry is a miss, never a wrong answer.

Not `.npz`: a warm feature search reads a thousand entries, and opening each as a zip archive
of `.npy` files cost more than the search's matching (about 1.3 ms an entry against 0.2).
"""

from __future__ import annotations

import hashlib
import json
from typing import Any

import numpy as np


def navlang_version() -> str:
    """navlang's version, part of every key (the code's own, also when run from a source
    tree that is not the installed one)."""
    from navlang import __version__

    return __version__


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


# Numbers only: an entry never holds objects (np.load would need pickle for them).
_KINDS = frozenset("biuf")


MAGIC = b"navlang cache entry 1\n"
_LENGTH = 8  # bytes of the header's length, little-endian


def pack(fmt: str, key: str, meta: str, arrays: dict[str, Any]) -> bytes:
    """The entry's bytes: the magic line, the header's length and the header, then every
    array's bytes in the order of `arrays`."""
    names = tuple(arrays)
    parts = [np.ascontiguousarray(arrays[name]) for name in names]
    layout, offset = [], 0
    for name, part in zip(names, parts, strict=True):
        layout.append([name, part.dtype.str, list(part.shape), offset])
        offset += part.nbytes
    header = {
        "format": fmt,
        "key": key,
        "digest": _contents_digest(meta, dict(zip(names, parts, strict=True)), names),
        "layout": layout,
        "meta": meta,
    }
    text = json.dumps(header, sort_keys=True).encode()
    return b"".join(
        [MAGIC, len(text).to_bytes(_LENGTH, "little"), text, *(part.tobytes() for part in parts)]
    )


def unpack(
    data: bytes, fmt: str, key: str, names: tuple[str, ...]
) -> tuple[str, dict[str, Any]] | None:
    """(meta text, arrays by name) of a sound entry of `fmt` for `key`, else None."""
    start = len(MAGIC) + _LENGTH
    if not data.startswith(MAGIC) or len(data) < start:
        return None
    end = start + int.from_bytes(data[len(MAGIC) : start], "little")
    try:
        header = json.loads(data[start:end])
        if not isinstance(header, dict) or header.get("format") != fmt or header.get("key") != key:
            return None
        meta = header["meta"]
        arrays = _arrays(header["layout"], np.frombuffer(data, np.uint8, offset=end), names)
    except (ValueError, KeyError, TypeError):
        return None
    if (
        arrays is None
        or not isinstance(meta, str)
        or set(header) != {"format", "key", "digest", "layout", "meta"}
        or header["digest"] != _contents_digest(meta, arrays, names)
    ):
        return None
    return meta, arrays


def _arrays(layout: Any, blob: Any, names: tuple[str, ...]) -> dict[str, Any] | None:
    """The arrays the layout places in `blob` (a writable copy each), exactly `names`, or
    None when the layout does not describe the blob."""
    if not isinstance(layout, list):
        return None
    arrays: dict[str, Any] = {}
    end = 0
    for name, dtype_text, shape, offset in layout:
        dtype = np.dtype(dtype_text)
        if dtype.kind not in _KINDS or offset != end or any(d < 0 for d in shape):
            return None
        size = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
        end = offset + size
        if end > blob.size:
            return None
        arrays[name] = blob[offset:end].view(dtype).reshape(shape).copy()
    if end != blob.size or tuple(arrays) != names:
        return None
    return arrays
