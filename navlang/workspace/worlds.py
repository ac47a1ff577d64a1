"""One world as the compile commands and the interactive faces hold it: `world.toml` read, the
landmark names of its landmark file, and (only once a program of the world is compiled) the
loaded world and its roadmap. The CLI's `Session` and the workspace engine both keep their
worlds in a `WorldRegistry` here, so a world means the same thing to `navlang compile` and to the
editor, and a run over a fleet of big maps keeps its loaded worlds within a memory budget."""

from __future__ import annotations

import dataclasses
import threading
from collections import OrderedDict
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from navlang.diagnostics import Diagnostic, DiagnosticError
from navlang.sizes import approximate_bytes

if TYPE_CHECKING:
    from navlang.cachedir import CacheFolder
    from navlang.lang.names import LandmarkTable
    from navlang.roadmap.model import Roadmap
    from navlang.world.model import World
    from navlang.world.settings import WorldConfig

# The memory the loaded parts of a process's worlds may take together, about (`loaded_bytes`).
# Small worlds all stay loaded, so a run in any order loads each once (a world of 1e4 nodes
# takes about 5 MB); of big ones, those compiled in longest ago are dropped first.
KEEP_LOADED_MB = 512

# (resolved path, size, mtime in ns) of each file a world was read from; None for a missing file.
Stamp = tuple[tuple[str, int, int] | tuple[str, None, None], ...]


@dataclass
class WorldState:
    """`path` is the `world.toml`. `config` and `table` are None when they could not be read
    (the reasons are in `diagnostics`); `world` and `roadmap` stay None until `load_parts`
    and after it when loading failed. `stamp` tells whether the files changed since."""

    path: Path
    config: WorldConfig | None = None
    table: LandmarkTable | None = None
    world: World | None = None
    roadmap: Roadmap | None = None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    loaded: bool = False
    stamp: Stamp = ()
    # What the faces work out from the loaded world once (landmark facts, crops), by name.
    memo: dict[str, object] = field(default_factory=dict)

    @property
    def landmark_file(self) -> Path | None:
        return self.config.landmarks if self.config is not None else None

    @property
    def folder(self) -> Path:
        return self.path.parent

    def files(self) -> list[Path]:
        """`world.toml`, every file it names (folders such as `keyframes` excluded) and, once
        the world is loaded, the map's image, which the map YAML names."""
        found = world_files(self.path, self.config)
        if self.world is not None and self.world.map is not None:
            found.append(self.world.map.image)
        return found

    def is_current(self) -> bool:
        return self.stamp == stamp(self.files())


def world_files(path: Path, config: WorldConfig | None) -> list[Path]:
    found = [path]
    if config is not None:
        for item in dataclasses.fields(config):
            value = getattr(config, item.name)
            if isinstance(value, Path) and item.name not in ("path", "keyframes"):
                found.append(value)
    return found


def stamp(paths: list[Path]) -> Stamp:
    from navlang.world.files import file_stamp

    return tuple(_entry(path, file_stamp(path)) for path in paths)


def _entry(
    path: Path, known: tuple[int, int] | None
) -> tuple[str, int, int] | tuple[str, None, None]:
    return (str(path), *known) if known else (str(path), None, None)


def read_world(path: Path) -> WorldState:
    """`world.toml` and the landmark names; never raises for a bad world (see `diagnostics`)."""
    from navlang.world.config import load_config

    state = WorldState(path)
    try:
        state.config = load_config(path)
        if state.config.landmarks is not None:
            state.table = landmark_table(state.config.landmarks)
    except DiagnosticError as exc:
        state.diagnostics.extend(exc.diagnostics)
    state.stamp = stamp(state.files())
    return state


def load_parts(state: WorldState, cache: CacheFolder | None = None) -> None:
    """Pose graph, map and roadmap, once: only when a program of this world is compiled. The
    pose graph and the roadmap come from `cache` when it holds this world's
    (`navlang.cachedir`)."""
    if state.loaded or state.config is None:
        return
    from navlang.roadmap.store import cached_roadmap
    from navlang.world.load import load_world

    state.loaded = True
    try:
        state.world = load_world(state.config, cache)
        grid_map = state.world.map
        if grid_map is not None:  # now one of `files()`: an edited image is a change
            state.stamp += (_entry(grid_map.image, grid_map.image_stamp),)
        state.diagnostics.extend(state.world.warnings)
        state.roadmap = cached_roadmap(state.world, cache)
    except DiagnosticError as exc:
        state.diagnostics.extend(exc.diagnostics)


class WorldRegistry:
    """The worlds of one process by resolved `world.toml` path, each read once (`state`).

    The loaded parts of a world are most of its memory: the pose graph, the map, the roadmap and
    what the searches build and keep on it. When `load` loads a world and the loaded parts of
    all of them take more than `budget_mb`, it forgets worlds, the least recently compiled in
    first, never the one just loaded nor those `pinned` names. The budget is `KEEP_LOADED_MB`
    unless given. A forgotten world is read and loaded again when next asked for (from the
    roadmap cache folder when one is given). Whoever still holds a forgotten state (an analysis
    in progress, a cached one) keeps it whole: states are dropped, never emptied."""

    def __init__(self, budget_mb: float | None = None) -> None:
        self.budget = int((KEEP_LOADED_MB if budget_mb is None else budget_mb) * (1 << 20))
        self._lock = threading.Lock()
        self._states: dict[Path, WorldState] = {}
        self._loaded: OrderedDict[Path, None] = OrderedDict()

    def state(self, path: Path, *, current: bool = False) -> WorldState:
        """The world of `path`: read on first use, and again when `current` and one of its
        files changed on disk. The state keeps `path` as given (diagnostics name it so)."""
        key = path.resolve()
        with self._lock:
            state = self._states.get(key)
        if state is not None and (not current or state.is_current()):
            return state
        fresh = read_world(path)
        with self._lock:
            self._states[key] = fresh
            self._loaded.pop(key, None)
        return fresh

    def load(
        self,
        state: WorldState,
        cache: CacheFolder | None = None,
        pinned: Callable[[], set[Path]] | None = None,
    ) -> None:
        """`load_parts`, then keep the loaded worlds within the budget (see the class)."""
        new = not state.loaded
        load_parts(state, cache)
        key = state.path.resolve()
        with self._lock:
            if self._states.get(key) is not state:
                return  # a state this registry already replaced: nothing of it to keep
            self._loaded[key] = None
            self._loaded.move_to_end(key)
            if not new or len(self._loaded) == 1:
                return
            sizes = {k: loaded_bytes(self._states[k]) for k in self._loaded}
        if sum(sizes.values()) <= self.budget:
            return
        keep = pinned() if pinned is not None else set()
        with self._lock:
            for old in list(self._loaded):
                if sum(sizes.values()) <= self.budget:
                    break
                if old != key and old not in keep:
                    del self._loaded[old]
                    self._states.pop(old, None)
                    sizes.pop(old, None)

    def forget(self, keys: set[Path]) -> None:
        with self._lock:
            for key in keys:
                self._states.pop(key, None)
                self._loaded.pop(key, None)

    def items(self) -> Iterator[tuple[Path, WorldState]]:
        """(resolved `world.toml`, state) of every world read and not forgotten."""
        with self._lock:
            return iter(list(self._states.items()))


def loaded_bytes(state: WorldState) -> int:
    """About the memory of a world's loaded parts: every array reachable from its world, its
    roadmap (with the search structures cached on it) and its memo (routes, image crops), and a
    word or so for each item of the containers on the way."""
    return sum(approximate_bytes(part, 4) for part in (state.world, state.roadmap, state.memo))


def landmark_table(path: Path) -> LandmarkTable:
    """The names of a landmark file with where each is defined (raises DiagnosticError)."""
    from navlang.lang.names import LandmarkTable
    from navlang.world.name_cache import landmark_names

    return LandmarkTable(*landmark_names(path))
