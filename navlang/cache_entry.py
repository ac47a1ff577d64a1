"""One entry of a cache folder (`navlang.cachedir`, the feature cache) as bytes: named arrays
and a JSON text in one `.npz`, under a header that repeats the entry's format and key and
carries a digest of the contents. `unpack` gives None for anything that is not exactly such an
entry (another key or format, a truncated or altered file), so a damaged entry is a miss,
never a wrong answer."""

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


# Numbers only: an entry never holds objects (np.load would need pickle for them).
_KINDS = frozenset("biuf")


def pack(fmt: str, key: str, meta: str, arrays: dict[str, Any]) -> bytes:
    """The entry's bytes: a `.npz` of the header, `meta` and one byte array holding every
    array back to back (the header says where), so reading it parses three `.npy` headers
    however many arrays there are (a warm feature search reads a thousand entries)."""
    names = tuple(arrays)
    parts = [np.ascontiguousarray(arrays[name]) for name in names]
    layout, offset = [], 0
    for name, part in zip(names, parts, strict=True):
        layout.append([name, part.dtype.str, list(part.shape), offset])
        offset += part.nbytes
    blob = np.frombuffer(b"".join(part.tobytes() for part in parts), np.uint8)
    header = {
        "format": fmt,
        "key": key,
        "digest": _contents_digest(meta, dict(zip(names, parts, strict=True)), names),
        "layout": layout,
    }
    buffer = io.BytesIO()
    np.savez(buffer, header=np.array(json.dumps(header)), meta=np.array(meta), data=blob)
    return buffer.getvalue()


def unpack(
    data: bytes, fmt: str, key: str, names: tuple[str, ...]
) -> tuple[str, dict[str, Any]] | None:
    """(meta text, arrays by name) of a sound entry of `fmt` for `key`, else None."""
    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as archive:
            header = json.loads(str(archive["header"]))
            meta = str(archive["meta"])
            blob = archive["data"]
        arrays = _arrays(header["layout"], blob, names)
    except (OSError, ValueError, KeyError, EOFError, TypeError, zipfile.BadZipFile):
        return None
    if arrays is None or header != {
        "format": fmt,
        "key": key,
        "digest": _contents_digest(meta, arrays, names),
        "layout": header["layout"],
    }:
        return None
    return meta, arrays


def _arrays(layout: Any, blob: Any, names: tuple[str, ...]) -> dict[str, Any] | None:
    """The arrays the layout places in `blob` (a writable copy each), exactly `names`, or
    None when the layout does not describe the blob."""
    if not isinstance(layout, list) or blob.dtype != np.uint8 or blob.ndim != 1:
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
