"""The parser cache: keyed file in the cache folder, rebuilt when corrupt, optional."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from navlang.lang import grammar
from navlang.lang.parser import parse
from navlang.source import SourceFile


@pytest.fixture
def fresh(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Iterator[Path]:
    monkeypatch.setenv("NAVLANG_CACHE_DIR", str(tmp_path / "cache"))
    grammar.parser.cache_clear()
    yield tmp_path / "cache"
    grammar.parser.cache_clear()


def _works() -> None:
    assert parse(SourceFile("p.nav", "start at door\ngo to loop\n")).program is not None


def test_the_grammar_ships_as_a_package_resource() -> None:
    assert grammar.grammar_text().startswith("// navlang v1")


def test_cache_is_written_once_and_reused(fresh: Path) -> None:
    grammar.parser()
    [cached] = list(fresh.iterdir())
    assert cached.name.startswith("grammar-") and cached.suffix == ".bin"
    stamp = cached.stat().st_mtime_ns
    grammar.parser.cache_clear()
    _works()
    assert cached.stat().st_mtime_ns == stamp and list(fresh.iterdir()) == [cached]


@pytest.mark.parametrize("damage", [b"", b"garbage", None])
def test_corrupt_cache_is_rebuilt(fresh: Path, damage: bytes | None) -> None:
    grammar.parser()
    [cached] = list(fresh.iterdir())
    data = cached.read_bytes()
    # A truncated file, another file, or a payload that no longer matches its checksum.
    cached.write_bytes(damage if damage is not None else data[:-50] + b"x" * 50)
    grammar.parser.cache_clear()
    _works()
    assert grammar._load(cached) is not None  # rewritten, and valid again


def test_unwritable_or_disabled_cache_still_parses(
    fresh: Path, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("NAVLANG_CACHE_DIR", str(blocker / "cache"))
    _works()
    grammar.parser.cache_clear()
    monkeypatch.setenv("NAVLANG_CACHE_DIR", "")
    assert grammar.cache_dir() is None
    _works()
    assert not any(name.startswith(".grammar-") for name in os.listdir(tmp_path))
