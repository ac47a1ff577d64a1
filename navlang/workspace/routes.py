"""The searches of one world's roadmap kept between checks: an editor compiles a program again at
every edit, and most of its searches (same start, target and blocked edges) are those of the
version before. Bounded, least recently used first out."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Iterator, MutableMapping
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from navlang.compile.execute import RouteKey
    from navlang.roadmap.search import Route

SIZE = 512


class RouteCache(MutableMapping["RouteKey", "Route | None"]):
    def __init__(self, size: int = SIZE) -> None:
        self.size = size
        self._items: OrderedDict[RouteKey, Route | None] = OrderedDict()

    def __getitem__(self, key: RouteKey) -> Route | None:
        found = self._items[key]
        self._items.move_to_end(key)
        return found

    def __setitem__(self, key: RouteKey, value: Route | None) -> None:
        self._items[key] = value
        self._items.move_to_end(key)
        while len(self._items) > self.size:
            self._items.popitem(last=False)

    def __delitem__(self, key: RouteKey) -> None:
        del self._items[key]

    def __iter__(self) -> Iterator[RouteKey]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)
