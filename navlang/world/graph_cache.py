"""Pose graphs as read, kept in the shared cache folder (`navlang.cachedir`) as
`posegraph-<key>.bin`: reading a large g2o file is most of loading a world, so a warm cache
makes world loading several times faster for every pytest worker and CI job.

The key is a SHA-256 over the file's exact bytes, the format asked for, the source of every
module in `navlang/world/` (the readers and what they use), navlang's version and numpy's. Equal
keys mean the reader would return the same arrays. Only graphs read without warnings are kept
(warnings are diagnostics with spans, which an entry does not carry), so a hit is exactly what
reading gives. An entry repeats its key and a digest of its arrays; anything else is a miss.
Orientations are kept as an (n, 4) array, or (0, 4) with `"oriented": false` when the graph
has none (format 3: entries of format 2, which had no orientations, are misses).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from navlang.cache_entry import navlang_version, pack, unpack
from navlang.cachedir import CacheFolder, through
from navlang.files import ReadError, read_regular
from navlang.world.files import POSEGRAPH_LIMIT
from navlang.world.model import PoseGraph

FORMAT = "navlang.posegraph-cache/3"
KIND = "posegraph"
_ARRAYS = ("ids", "positions", "edges", "orientations")
_DTYPES = {"ids": np.int64, "positions": np.float64, "edges": np.int64, "orientations": np.float64}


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
    return through(
        cache,
        KIND,
        key,
        lambda entry: _decode(entry, key, path),
        lambda: read(path, fmt),
        lambda graph: None if graph.warnings else _encode(graph, key),
    )


def _code_digest() -> bytes:
    digest = hashlib.sha256()
    for module in sorted(Path(__file__).resolve().parent.glob("*.py")):
        digest.update(module.name.encode())
        digest.update(module.read_bytes())
    return digest.digest()


def _key(data: bytes, fmt: str) -> str:
    digest = hashlib.sha256(FORMAT.encode())
    digest.update(_code_digest())
    digest.update(f"navlang {navlang_version()} numpy {np.__version__} format {fmt}".encode())
    digest.update(data)
    return digest.hexdigest()


def _encode(graph: PoseGraph, key: str) -> bytes:
    oriented = graph.orientations is not None
    stored = {name: getattr(graph, name) for name in _ARRAYS}
    if not oriented:
        stored["orientations"] = np.zeros((0, 4))
    arrays = {name: np.asarray(stored[name], dtype=_DTYPES[name]) for name in _ARRAYS}
    meta = {
        "skipped": graph.skipped,
        "indefinite_information": graph.indefinite_information,
        "format": graph.format,
        "oriented": oriented,
    }
    return pack(FORMAT, key, json.dumps(meta, sort_keys=True), arrays)


def _decode(data: bytes, key: str, source: Path) -> PoseGraph | None:
    found = unpack(data, FORMAT, key, _ARRAYS)
    if found is None:
        return None
    meta_text, arrays = found
    ids, positions, edges, orientations = (arrays[name] for name in _ARRAYS)
    if any(arrays[name].dtype != _DTYPES[name] for name in _ARRAYS) or not (
        ids.ndim == 1 and positions.shape == (ids.shape[0], 3) and edges.ndim == 2
    ):
        return None
    try:
        meta = json.loads(meta_text)
        skipped = {str(k): int(v) for k, v in dict(meta["skipped"]).items()}
        indefinite, read_format = int(meta["indefinite_information"]), str(meta["format"])
        oriented = meta["oriented"]
    except (ValueError, KeyError, TypeError):
        return None
    kept = ids.shape[0] if oriented is True else 0
    if not isinstance(oriented, bool) or orientations.shape != (kept, 4):
        return None
    return PoseGraph(
        source=source,
        ids=ids,
        positions=positions,
        edges=edges,
        orientations=orientations if oriented else None,
        skipped=skipped,
        indefinite_information=indefinite,
        format=read_format,
    )
