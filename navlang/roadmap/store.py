"""Roadmaps in the shared cache folder (`navlang.cachedir`): `roadmap-<key>.bin`, keyed and
checked by `navlang.roadmap.cache`, so a hit is the roadmap a fresh build would give."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from navlang.cachedir import CacheFolder, through

if TYPE_CHECKING:
    from navlang.roadmap.model import Roadmap
    from navlang.world.model import World

KIND = "roadmap"


def cached_roadmap(
    world: World,
    cache: CacheFolder | None,
    progress: Callable[[float], None] | None = None,
) -> Roadmap:
    """The world's roadmap: the cache folder's entry for exactly these inputs, else built (and
    then stored there). `cache=None` means no cache."""
    from navlang.roadmap.build import build_roadmap
    from navlang.roadmap.cache import cache_key, decode, encode

    if cache is None:
        return build_roadmap(world, progress=progress)
    key = cache_key(world)
    return through(
        cache,
        KIND,
        key,
        lambda data: decode(data, world, key),
        lambda: build_roadmap(world, progress=progress),
        lambda roadmap: encode(roadmap, key),
    )
