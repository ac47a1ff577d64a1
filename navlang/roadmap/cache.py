"""A built roadmap as bytes for an on-disk cache, keyed so that a stale entry cannot be used.

The key is a SHA-256 over everything the roadmap depends on, by content: the pose graph as
loaded (vertex ids, frame positions, edges — so any change of a file, of `map_from_world` or
of the reader shows), the `[roadmap]` parameters, the map's grid, resolution and origin, the
source code of the roadmap build, navlang's version and the numpy and scipy versions. Equal
keys mean equal inputs to a deterministic build, so a cached roadmap is the one a fresh build
would give.
The entry repeats its key and carries a digest of its arrays; anything that does not match
(another key, a damaged or truncated file, arrays that do not form a valid roadmap) is a
miss, never an error (`navlang.cache_entry`). The folder of entries is `navlang.cachedir`.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

from navlang.cache_entry import add_array, navlang_version, pack, unpack
from navlang.roadmap.model import Roadmap
from navlang.world.model import World

FORMAT = "navlang.roadmap-cache/3"
# The modules whose code decides the roadmap's arrays, relative to the navlang package.
_CODE = (
    "roadmap/blocks.py",
    "roadmap/build.py",
    "roadmap/collision.py",
    "roadmap/knn.py",
    "roadmap/model.py",
    "world/ids.py",
)
_ARRAYS = ("indptr", "indices", "weights", "kinds")


def _code_digest() -> bytes:
    folder = Path(__file__).resolve().parent.parent
    digest = hashlib.sha256()
    for name in _CODE:
        digest.update(name.encode())
        digest.update((folder / name).read_bytes())
    return digest.digest()


def cache_key(world: World) -> str:
    import scipy

    digest = hashlib.sha256()
    digest.update(FORMAT.encode())
    digest.update(_code_digest())
    digest.update(f"navlang {navlang_version()}".encode())
    digest.update(f"numpy {np.__version__} scipy {scipy.__version__}".encode())
    params = dataclasses.asdict(world.config.roadmap)
    digest.update(json.dumps({k: repr(v) for k, v in sorted(params.items())}).encode())
    graph = world.posegraph
    add_array(digest, np.asarray(graph.ids, dtype=np.int64))
    add_array(digest, np.asarray(graph.positions, dtype=np.float64))
    add_array(digest, np.asarray(graph.edges, dtype=np.int64).reshape(-1, 2))
    grid_map = world.map
    if grid_map is None:
        digest.update(b"no map")
    else:
        digest.update(repr((grid_map.resolution, tuple(grid_map.origin))).encode())
        add_array(digest, grid_map.grid)
    return digest.hexdigest()


def encode(roadmap: Roadmap, key: str) -> bytes:
    arrays = {name: getattr(roadmap, name) for name in _ARRAYS}
    return pack(FORMAT, key, json.dumps(roadmap.stats, sort_keys=True), arrays)


def decode(data: bytes, world: World, key: str) -> Roadmap | None:
    """The cached roadmap, or None when `data` is not a sound entry for `key`."""
    found = unpack(data, FORMAT, key, _ARRAYS)
    if found is None:
        return None
    stats_text, arrays = found
    try:
        stats = json.loads(stats_text)
    except ValueError:
        return None
    ids = np.ascontiguousarray(world.posegraph.ids, dtype=np.int64).reshape(-1)
    positions = np.ascontiguousarray(world.posegraph.positions, dtype=np.float64)
    if not _sound(ids.shape[0], arrays) or not isinstance(stats, dict):
        return None
    return Roadmap(
        ids,
        positions,
        arrays["indptr"],
        arrays["indices"],
        arrays["weights"],
        arrays["kinds"],
        {str(k): int(v) for k, v in stats.items()},
    )


def _sound(n: int, arrays: dict[str, Any]) -> bool:
    indptr, indices, weights, kinds = (arrays[name] for name in _ARRAYS)
    expected = (np.int64, np.int64, np.float64, np.uint8)
    if any(a.ndim != 1 or a.dtype != t for a, t in zip(arrays.values(), expected, strict=True)):
        return False
    m = indices.shape[0]
    return bool(
        indptr.shape[0] == n + 1
        and indptr[0] == 0
        and indptr[-1] == m
        and weights.shape[0] == m
        and kinds.shape[0] == m
        and (np.diff(indptr) >= 0).all()
        and (m == 0 or (indices.min() >= 0 and indices.max() < n))
    )
