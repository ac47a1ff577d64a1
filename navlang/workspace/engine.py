"""The workspace engine: the open documents, the worlds they belong to, and what is true of each
document's text now. The language server and the studio are thin faces over it; it runs the same
stages as `navlang check` and `navlang compile` and never prints, exits or knows a protocol.

Threads: a face may call any method from any thread. One lock guards the engine's own state
(documents, worlds, the last analysis of each document); the stages run outside it, so an edit
is taken while an analysis runs, and the running analysis notices at its next checkpoint that
its version is stale. Compiles run one at a time (a search blocks roadmap edges in place).
"""

from __future__ import annotations

import bisect
import threading
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from navlang.diagnostics import Diagnostic, DiagnosticError, Sink
from navlang.files import read_regular
from navlang.lang.reader import MAX_BYTES
from navlang.source import SourceFile, Span
from navlang.workspace.routes import RouteCache
from navlang.workspace.worlds import WorldRegistry, WorldState
from navlang.world.discover import FILENAME, find_world

if TYPE_CHECKING:
    from navlang.cachedir import CacheFolder
    from navlang.compile.path import CompiledPath
    from navlang.lang.ast import Program
    from navlang.lang.motion import MotionGraph

BUDGET = 100_000


class Superseded(Exception):
    """Raised inside an analysis whose document changed (or closed) since it started."""


@dataclass(frozen=True)
class Document:
    """An open program: its text as the editor has it, and the editor's version number."""

    path: Path
    text: str
    version: int


@dataclass(frozen=True)
class Analysis:
    """What is true of one version of a document. `diagnostics` are sorted; those of the
    program name it by `str(path)` (spans are 1-based, in code points). `program` is None after
    syntax errors, `graph` after any front-end error, `compiled` unless the compile succeeded.
    `comments` are the spans of the text's comments, also after syntax errors (None when the
    text was not parsed: not UTF-8 text, a NUL byte, over the size limit).
    A `superseded` analysis was abandoned for a newer version and holds nothing else."""

    path: Path
    version: int
    source: SourceFile | None = None
    diagnostics: tuple[Diagnostic, ...] = ()
    program: Program | None = None
    graph: MotionGraph | None = None
    compiled: CompiledPath | None = None
    world: WorldState | None = None
    comments: tuple[Span, ...] | None = None
    superseded: bool = False


@dataclass
class _Entry:
    document: Document
    analysis: Analysis | None = None
    # The world stamp the analysis was made against: a changed world makes it stale.
    against: tuple[object, ...] = field(default_factory=tuple)


class Workspace:
    """`world` (a `world.toml` or its folder) overrides discovery, as `--world` does."""

    def __init__(
        self,
        world: Path | None = None,
        *,
        max_steps: int = BUDGET,
        max_waypoints: int = BUDGET,
        roadmap_cache: CacheFolder | None = None,
        keep_loaded_mb: float | None = None,
    ) -> None:
        self.world_override = _world_file(world) if world is not None else None
        self.roadmap_cache = roadmap_cache
        self.max_steps = max_steps
        self.max_waypoints = max_waypoints
        self._lock = threading.RLock()
        self._compile_lock = threading.Lock()
        self._documents: dict[Path, _Entry] = {}
        self._worlds = WorldRegistry(keep_loaded_mb)

    # --- documents ----------------------------------------------------------------------------

    def open(self, path: Path, text: str, version: int) -> Document:
        document = Document(path.resolve(), text, version)
        with self._lock:
            self._documents[document.path] = _Entry(document)
        return document

    def change(self, path: Path, text: str, version: int) -> Document:
        """The new text of an open document (opens it when it is not open)."""
        return self.open(path, text, version)

    def close(self, path: Path) -> None:
        with self._lock:
            self._documents.pop(path.resolve(), None)

    def document(self, path: Path) -> Document | None:
        with self._lock:
            entry = self._documents.get(path.resolve())
            return entry.document if entry else None

    def documents(self) -> list[Document]:
        with self._lock:
            return sorted((e.document for e in self._documents.values()), key=lambda d: d.path)

    # --- worlds -------------------------------------------------------------------------------

    def world_path(self, program: Path) -> Path | None:
        """The `world.toml` a program belongs to: the override, else the nearest upward."""
        if self.world_override is not None:
            return self.world_override
        found = find_world(program.resolve())
        return found.resolve() if found is not None else None

    def world_of(self, program: Path) -> WorldState | None:
        """The world of a program, read once and read again when one of its files changed on
        disk (checked by size and modification time on every call)."""
        path = self.world_path(program)
        return self.world_at(path) if path is not None else None

    def world_at(self, path: Path) -> WorldState:
        """The world of a `world.toml` (see `world_of`)."""
        return self._worlds.state(path.resolve(), current=True)

    def loaded_world(self, program: Path) -> WorldState | None:
        """`world_of` with the pose graph, map and roadmap loaded (built once per world, kept
        within `keep_loaded_mb`, else `KEEP_LOADED_MB`, and while it has an open program)."""
        state = self.world_of(program)
        if state is not None and not state.loaded:
            with self._compile_lock:
                self._load(state)
        return state

    def _load(self, state: WorldState) -> None:
        self._worlds.load(state, self.roadmap_cache, self._pinned)

    def _pinned(self) -> set[Path]:
        """The worlds of the open documents: an editor's programs keep theirs loaded."""
        return {w for d in self.documents() if (w := self.world_path(d.path)) is not None}

    def files_changed(self, paths: list[Path]) -> set[Path]:
        """Forget the worlds any of `paths` belongs to (a `world.toml` anywhere may also move
        programs to another world); returns the open documents to analyse again."""
        changed = {p.resolve() for p in paths}
        with self._lock:
            dropped = {
                key
                for key, state in self._worlds.items()
                if changed & {f.resolve() for f in state.files()}
            }
            self._worlds.forget(dropped)
            moved = any(p.name == FILENAME for p in changed)
            affected: set[Path] = set()
            for path, entry in self._documents.items():
                if moved or self.world_path(path) in dropped:
                    entry.analysis = None
                    affected.add(path)
            return affected

    def documents_of_world(self, world: Path) -> list[Document]:
        """The open documents that belong to the `world.toml` `world`."""
        key = world.resolve()
        return [d for d in self.documents() if self.world_path(d.path) == key]

    def programs_of_world(self, world: Path) -> list[tuple[Path, str]]:
        """(path, text) of every program of a world: the open documents as the editor has them
        and the `.nav` files on disk under the world's folder that belong to it, sorted by path.
        Files that cannot be read are left out."""
        key = world.resolve()
        found = {d.path: d.text for d in self.documents_of_world(key)}
        for path in sorted(key.parent.rglob("*.nav")):
            resolved = path.resolve()
            if resolved in found or not path.is_file() or self.world_path(resolved) != key:
                continue
            try:
                # Under the program size limit, as the reader of a single program would.
                found[resolved] = read_regular(path, MAX_BYTES).decode("utf-8")
            except (OSError, UnicodeDecodeError):
                continue
        return sorted(found.items())

    # --- analysis -----------------------------------------------------------------------------

    def comment_at(self, path: Path, line: int, column: int) -> Span | None:
        """The comment that the 1-based code-point position `line`:`column` of the open
        document is in (after the comment's `#`, up to the end of its line), or None. From the
        kept analysis's comments when it has them; otherwise (no analysis of this version yet,
        text that was not parsed) that line alone is lexed, which finds the same. The text is
        read as the analysis reads it, without a byte order mark."""
        from navlang.lang.parser import line_comments

        with self._lock:
            entry = self._documents.get(path.resolve())
            if entry is None:
                return None
            document, analysis = entry.document, entry.analysis
        kept = analysis.comments if analysis is not None else None
        if kept is not None:
            first = bisect.bisect_left(kept, line, key=lambda c: c.line)
            found = kept[first : bisect.bisect_right(kept, line, key=lambda c: c.line)]
        else:
            text = document.text.removeprefix("\ufeff")
            found = line_comments(SourceFile(str(document.path), text), line)
        return next((c for c in found if c.column < column <= c.end_column), None)

    def is_current(self, path: Path, version: int) -> bool:
        document = self.document(path)
        return document is not None and document.version == version

    def analyse(self, path: Path) -> Analysis | None:
        """The analysis of the document's current version (None when it is not open). Results
        are kept until the text or its world changes; a run that a newer version overtakes
        returns a `superseded` analysis."""
        key = path.resolve()
        with self._lock:
            entry = self._documents.get(key)
            if entry is None:
                return None
            document = entry.document
        world = self.world_of(key)
        against = world.stamp if world is not None else ()
        with self._lock:
            if entry.analysis is not None and entry.against == against:
                return entry.analysis
        try:
            analysis = self._analyse(document, world)
        except Superseded:
            return Analysis(key, document.version, superseded=True)
        with self._lock:
            if self._documents.get(key) is entry and entry.document is document:
                entry.analysis, entry.against = analysis, against
        return analysis

    def _analyse(self, document: Document, world: WorldState | None) -> Analysis:
        from navlang.compile.run import compile_graph
        from navlang.lang.names import ActionTable
        from navlang.lang.pipeline import front_end
        from navlang.lang.reader import decode

        def checkpoint() -> None:
            if not self.is_current(document.path, document.version):
                raise Superseded

        display = str(document.path)
        base = Analysis(document.path, document.version, world=world)
        try:
            source = decode(document.text.encode("utf-8", "surrogatepass"), display)
        except DiagnosticError as exc:
            return _with(base, exc.diagnostics)
        table = world.table if world is not None else None
        actions = None
        if world is not None and world.config is not None:
            # The actions `do` may name, as `navlang check` reads them from world.toml.
            actions = ActionTable(world.config.path.as_posix(), world.config.action_spans())
        front = front_end(source, landmarks=table, actions=actions, max_steps=self.max_steps)
        checkpoint()
        base = replace(
            base,
            source=source,
            program=front.program,
            graph=front.graph,
            comments=front.comments,
        )
        if front.graph is None or world is None or world.config is None:
            return _with(base, [*front.diagnostics, *(world.diagnostics if world else [])])
        with self._compile_lock:
            checkpoint()
            self._load(world)
            if world.world is None or world.roadmap is None:
                return _with(base, [*front.diagnostics, *world.diagnostics])
            ran = compile_graph(
                front.graph,
                world.world,
                world.roadmap,
                max_steps=self.max_steps,
                max_waypoints=self.max_waypoints,
                checkpoint=checkpoint,
                routes=_routes(world),
            )
        found = [*front.diagnostics, *world.diagnostics, *ran.diagnostics]
        return _with(replace(base, compiled=ran.path), found)


def _routes(world: WorldState) -> RouteCache:
    """The world's searches, kept while its roadmap is (a reloaded world starts afresh)."""
    cache = world.memo.get("routes")
    if not isinstance(cache, RouteCache):
        cache = world.memo["routes"] = RouteCache()
    return cache


def _with(analysis: Analysis, diagnostics: Iterable[Diagnostic]) -> Analysis:
    """`analysis` with `diagnostics` sorted and deduplicated."""
    sink = Sink(limit=10**9)
    sink.extend(diagnostics)
    return replace(analysis, diagnostics=tuple(sink.sorted()))


def _world_file(path: Path) -> Path:
    """`--world` semantics: a folder means the `world.toml` in it."""
    resolved = path.resolve()
    return resolved / FILENAME if resolved.is_dir() else resolved
