"""The landmark names of a landmark file, remembered between runs.

`navlang check` needs only the names and where each is defined, but reading them through
ruamel.yaml costs more than the rest of a check (its import and a parse, ~25 ms for a small
file). So after a clean read the names are kept in the user's cache folder together with the
file's exact text and the reader's code; a later run takes them from there when both are the same.
Anything else (an edited file or reader, an entry that is missing, damaged or of another format, a
folder that cannot be written) means reading the file with ruamel.yaml again, never an error. A
file with problems is not remembered, so they are reported on every run. `NAVLANG_CACHE_DIR`
overrides the folder; an empty value turns the cache off.
"""

from __future__ import annotations

import json
import os
import sys
import zlib
from pathlib import Path
from typing import Any

from navlang.diagnostics import Diagnostic
from navlang.files import ReadError, WriteError, read_regular, write_atomic
from navlang.source import SourceFile, Span
from navlang.world.files import TEXT_LIMIT, display_name, read_text

FORMAT = "navlang.landmark-names/2"
# The modules whose code decides the names and spans of a clean read (paths from this folder).
_CODE = ("landmarks.py", "files.py", "../names.py", "seen_from.py", "ambiguity.py")


def landmark_names(path: Path) -> tuple[str, dict[str, Span]]:
    """(display name, name -> span of the name) in file order; raises `DiagnosticError`."""
    display, spans, _ = landmark_names_and_warnings(path)
    return display, spans


def landmark_names_and_warnings(path: Path) -> tuple[str, dict[str, Span], list[Diagnostic]]:
    """`landmark_names` and the file's warnings: two names that its `seen_from` lists show
    to be one object (W370, `navlang.world.ambiguity`)."""
    display = display_name(path)
    text = read_text(path, display)
    entry, key = _entry(path, text)
    cached = _load(entry, key, display) if entry else None
    if cached is not None:
        spans, same = cached
    else:
        from navlang.world.ambiguity import same_objects
        from navlang.world.landmarks import parse_landmark_file

        entries = parse_landmark_file(path, display, text).entries
        spans = {name: e.span for name, e in entries.items()}
        same = [[f.found, f.declared, f.line] for f in same_objects(entries)]
        if entry:
            _save(entry, key, spans, same)
    return display, spans, _warnings(same, display, text, spans)


def _warnings(
    same: list[list[Any]], display: str, text: str, spans: dict[str, Span]
) -> list[Diagnostic]:
    if not same:
        return []  # the usual case: no import, no work
    from navlang.world.ambiguity import SameObject, same_object_warnings

    facts = [SameObject(str(a), str(b), int(line)) for a, b, line in same]
    return same_object_warnings(facts, SourceFile(display, text), spans)


def cache_dir() -> Path | None:
    override = os.environ.get("NAVLANG_CACHE_DIR")
    if override is not None:
        return Path(override) if override else None
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA")
        return Path(base, "navlang", "Cache") if base else None
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "navlang"
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base, "navlang")


def _entry(path: Path, text: str) -> tuple[Path | None, dict[str, str]]:
    """Where the names of `path` are kept, and what the entry must repeat to be used. No place
    when caching is off or the reader's code cannot be read (an install without sources)."""
    folder = cache_dir()
    if folder is None:
        return None, {}
    try:
        code = _code_digest()
    except OSError:
        return None, {}
    resolved = str(path.resolve())
    # A name per file, not a proof: the entry repeats the file's full path and text.
    entry = folder / f"landmarks-{zlib.crc32(resolved.encode()):08x}.json"
    return entry, {"format": FORMAT, "file": resolved, "code": code, "text": text}


def _code_digest() -> str:
    folder = Path(__file__).resolve().parent
    digest = 0
    for name in _CODE:
        digest = zlib.crc32((folder / name).read_bytes(), digest)
    return f"{digest:08x}"


def _load(
    entry: Path, key: dict[str, str], display: str
) -> tuple[dict[str, Span], list[list[Any]]] | None:
    try:
        # Only a regular file: a FIFO or device placed as an entry must not hang `check`.
        data = json.loads(read_regular(entry, TEXT_LIMIT).decode("utf-8"))
        if not isinstance(data, dict) or any(data.get(k) != v for k, v in key.items()):
            return None
        spans = {}
        for name, *where in data["names"]:
            if (
                not isinstance(name, str)
                or len(where) != 6
                or not all(type(n) is int for n in where)
            ):
                return None
            spans[name] = Span(display, *where)
        same = data["same"]
        if not isinstance(same, list) or not all(_fact(f, spans) for f in same):
            return None
        return spans, same
    except (ReadError, ValueError, TypeError, KeyError, RecursionError):  # missing or damaged
        return None


def _fact(fact: Any, spans: dict[str, Span]) -> bool:
    """A sound [found, declared, line] of two known names."""
    return (
        isinstance(fact, list)
        and len(fact) == 3
        and all(isinstance(n, str) and n in spans for n in fact[:2])
        and type(fact[2]) is int
    )


def _save(entry: Path, key: dict[str, str], spans: dict[str, Span], same: list[list[Any]]) -> None:
    names: list[list[Any]] = [
        [name, s.line, s.column, s.end_line, s.end_column, s.start, s.end]
        for name, s in spans.items()
    ]
    try:
        write_atomic(
            entry,
            json.dumps({**key, "names": names, "same": same}),
            parents=True,
            follow_symlinks=False,
        )
    except WriteError:
        return  # a read-only or full cache folder only costs start-up time
