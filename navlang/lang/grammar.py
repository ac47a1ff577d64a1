"""The lark LALR parser for `grammar/navlang.lark`, built once per process and cached on disk.

Building the LALR tables costs more than the rest of `navlang check`, so the built parser is
kept in the user's cache folder. The cache file is named by a hash of the grammar text, the
lark version and the Python version, carries a checksum of its payload, is written to a
temporary file and renamed into place, and is simply rebuilt when it is missing, corrupt or
cannot be written. `NAVLANG_CACHE_DIR` overrides the folder (an empty value turns caching off).
"""

from __future__ import annotations

import hashlib
import importlib.util
import io
import os
import sys
import tempfile
from functools import cache
from pathlib import Path

import lark

_OPTIONS = {"parser": "lalr", "lexer": "basic", "maybe_placeholders": False}
_MAGIC = b"navlang-parser-cache/1\n"


def grammar_text() -> str:
    # Beside the `navlang.grammar` package's __init__ (the top-level grammar/ folder in an
    # editable install, inside the package in a wheel). Not importlib.resources: it pulls in
    # zipfile, a few milliseconds of every `navlang check`.
    spec = importlib.util.find_spec("navlang.grammar")
    if spec is None or spec.origin is None:
        raise FileNotFoundError("the navlang.grammar package is not installed")
    return Path(spec.origin).with_name("navlang.lark").read_text(encoding="utf-8")


@cache
def parser() -> lark.Lark:
    text = grammar_text()
    key = hashlib.sha256(
        "\0".join(
            (text, lark.__version__, repr(sys.version_info[:2]), repr(sorted(_OPTIONS.items())))
        ).encode("utf-8")
    ).hexdigest()[:32]
    folder = cache_dir()
    path = folder / f"grammar-{key}.bin" if folder else None
    if path is not None:
        loaded = _load(path)
        if loaded is not None:
            return loaded
    built = lark.Lark(text, **_OPTIONS)
    if path is not None:
        _save(built, path)
    return built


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


def _load(path: Path) -> lark.Lark | None:
    try:
        data = path.read_bytes()
    except OSError:
        return None
    head = len(_MAGIC) + 65
    digest, payload = data[len(_MAGIC) : head - 1], data[head:]
    if not data.startswith(_MAGIC) or hashlib.sha256(payload).hexdigest().encode() != digest:
        return None
    try:
        return lark.Lark.load(io.BytesIO(payload))
    except Exception:  # a payload that passed the checksum but not lark: rebuild
        return None


def _save(built: lark.Lark, path: Path) -> None:
    buffer = io.BytesIO()
    built.save(buffer)
    payload = buffer.getvalue()
    data = _MAGIC + hashlib.sha256(payload).hexdigest().encode() + b"\n" + payload
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
        try:
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError:
        return  # a read-only or full cache folder only costs start-up time
