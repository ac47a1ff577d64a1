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

from navlang.files import ReadError, read_regular
from navlang.source import Span
from navlang.world.files import TEXT_LIMIT, display_name, read_text

FORMAT = "navlang.landmark-names/1"
# The modules whose code decides the names and spans of a clean read (paths from this folder).
_CODE = ("landmarks.py", "files.py", "../names.py")


def landmark_names(path: Path) -> tuple[str, dict[str, Span]]:
    """(display name, name -> span of the name) in file order; raises `DiagnosticError`."""
    display = display_name(path)
    text = read_text(path, display)
    entry, key = _entry(path, text)
    cached = _load(entry, key, display) if entry else None
    if cached is not None:
        return display, cached
    from navlang.world.landmarks import parse_landmark_file

    spans = parse_landmark_file(path, display, text).spans
    if entry:
        _save(entry, key, spans)
    return display, spans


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


def _load(entry: Path, key: dict[str, str], display: str) -> dict[str, Span] | None:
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
        return spans
    except (ReadError, ValueError, TypeError, KeyError, RecursionError):  # missing or damaged
        return None


def _save(entry: Path, key: dict[str, str], spans: dict[str, Span]) -> None:
    import tempfile

    names: list[list[Any]] = [
        [name, s.line, s.column, s.end_line, s.end_column, s.start, s.end]
        for name, s in spans.items()
    ]
    try:
        entry.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{entry.name}.", dir=entry.parent)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                json.dump({**key, "names": names}, handle)
            os.replace(tmp, entry)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError:
        return  # a read-only or full cache folder only costs start-up time
