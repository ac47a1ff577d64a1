"""Pose graphs as read, kept in the shared cache folder (`navlang.cachedir`) as
`posegraph-<key>.npz`: reading a large g2o file is most of loading a world, so a warm cache
makes world loading several times faster for every pytest worker and CI job.

The key is a SHA-256 over the file's exact bytes, the format asked for, the source of every
module in `navlang/world/` (the readers and what they use), navlang's version and numpy's. Equal
keys mean the reader would return the same arrays. Only graphs read without warnings are kept
(warnings are diagnostics with spans, which an entry does not carry), so a hit is exactly what
reading gives. An entry repeats its key and a digest of its arrays; anything else is a miss.
"""

from __future__ import annotations

import hashlib
import io
import json
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from navlang.cachedir import CacheFolder, mark_used, read_entry, store_entry
from navlang.files import ReadError, read_regular
from navlang.world.files import POSEGRAPH_LIMIT
from navlang.world.model import PoseGraph

FORMAT = "navlang.posegraph-cache/1"
KIND = "posegraph"
_ARRAYS = ("ids", "positions", "edges")
_DTYPES = {"ids": np.int64, "positions": np.float64, "edges": np.int64}


def cached_posegraph(
    path: Path, fmt: str, cache: CacheFolder, read: Callable[[Path, str], PoseGraph]
) -> PoseGraph:
    """`read(path, fmt)`, or the cache folder's entry for exactly these bytes and this reader.
    A file that cannot be read is left to `read`, which reports it."""
    try:
        data = read_regular(path, POSEGRAPH_LIMIT)
    except ReadError:
        return read(path, fmt)
    key = _key(data, fmt)
    entry = cache.entry(KIND, key)
    stored = read_entry(entry)
    cached = _decode(stored, key, path) if stored is not None else None
    if cached is not None:
        mark_used(entry)
        return cached
    graph = read(path, fmt)
    if not graph.warnings:
        store_entry(cache, entry, _encode(graph, key))
    return graph


def _code_digest() -> bytes:
    digest = hashlib.sha256()
    for module in sorted(Path(__file__).resolve().parent.glob("*.py")):
        digest.update(module.name.encode())
        digest.update(module.read_bytes())
    return digest.digest()


def _key(data: bytes, fmt: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        navlang = version("navlang")
    except PackageNotFoundError:  # a source tree that was never installed
        navlang = "unknown"
    digest = hashlib.sha256(FORMAT.encode())
    digest.update(_code_digest())
    digest.update(f"navlang {navlang} numpy {np.__version__} format {fmt}".encode())
    digest.update(data)
    return digest.hexdigest()


def _meta(graph: PoseGraph) -> str:
    return json.dumps(
        {
            "skipped": graph.skipped,
            "indefinite_information": graph.indefinite_information,
            "format": graph.format,
        },
        sort_keys=True,
    )


def _payload_digest(arrays: dict[str, Any], meta: str) -> str:
    digest = hashlib.sha256(meta.encode())
    for name in _ARRAYS:
        data = np.ascontiguousarray(arrays[name])
        digest.update(f"{data.dtype.str}{data.shape}".encode())
        digest.update(data.tobytes())
    return digest.hexdigest()


def _encode(graph: PoseGraph, key: str) -> bytes:
    arrays: dict[str, Any] = {
        name: np.asarray(getattr(graph, name), dtype=_DTYPES[name]) for name in _ARRAYS
    }
    meta = _meta(graph)
    header = json.dumps({"format": FORMAT, "key": key, "digest": _payload_digest(arrays, meta)})
    buffer = io.BytesIO()
    np.savez(buffer, header=np.array(header), meta=np.array(meta), **arrays)
    return buffer.getvalue()


def _decode(data: bytes, key: str, source: Path) -> PoseGraph | None:
    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as archive:
            header = json.loads(str(archive["header"]))
            meta_text = str(archive["meta"])
            arrays = {name: archive[name] for name in _ARRAYS}
        meta = json.loads(meta_text)
    except (OSError, ValueError, KeyError, EOFError, TypeError, zipfile.BadZipFile):
        return None
    if header != {"format": FORMAT, "key": key, "digest": _payload_digest(arrays, meta_text)}:
        return None
    ids, positions, edges = (arrays[name] for name in _ARRAYS)
    if any(arrays[name].dtype != _DTYPES[name] for name in _ARRAYS) or not (
        ids.ndim == 1 and positions.shape == (ids.shape[0], 3) and edges.ndim == 2
    ):
        return None
    return PoseGraph(
        source=source,
        ids=ids,
        positions=positions,
        edges=edges,
        skipped={str(k): int(v) for k, v in dict(meta["skipped"]).items()},
        indefinite_information=int(meta["indefinite_information"]),
        format=str(meta["format"]),
    )
