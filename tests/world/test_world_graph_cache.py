"""Pose graphs in the shared cache folder: a hit is what reading gives, any change of the file
is a new entry, and a graph read with warnings is never kept."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import navlang.world.posegraph as posegraph_module
from navlang.cachedir import CacheFolder
from navlang.world.graph_cache import cached_posegraph
from navlang.world.posegraph import read_posegraph

G2O = "".join(f"VERTEX_SE2 {i} {i * 0.5} 0.0 0.0\n" for i in range(6)) + "".join(
    f"EDGE_SE2 {i} {i + 1} 0.5 0 0 1 0 0 1 0 1\n" for i in range(5)
)


def same(a, b) -> bool:  # type: ignore[no-untyped-def]
    arrays = ("ids", "positions", "edges")
    return all(np.array_equal(getattr(a, n), getattr(b, n)) for n in arrays) and (
        a.skipped,
        a.indefinite_information,
        a.format,
        a.source,
    ) == (b.skipped, b.indefinite_information, b.format, b.source)


def entries(cache: CacheFolder) -> list[str]:
    return sorted(p.name for p in cache.folder.iterdir() if p.name.startswith("posegraph-"))


def test_a_hit_is_what_reading_gives(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "poses.g2o"
    path.write_text(G2O)
    cache = CacheFolder(tmp_path / "cache")
    read = read_posegraph(path)
    assert same(cached_posegraph(path, "auto", cache, read_posegraph), read)
    assert len(entries(cache)) == 1

    def no_read(*args: object) -> None:
        raise AssertionError("the cache should have been used")

    monkeypatch.setattr(posegraph_module, "read_posegraph", no_read)
    assert same(cached_posegraph(path, "auto", cache, no_read), read)  # type: ignore[arg-type]


def test_any_change_of_the_file_is_a_new_entry(tmp_path: Path) -> None:
    path = tmp_path / "poses.g2o"
    path.write_text(G2O)
    cache = CacheFolder(tmp_path / "cache")
    cached_posegraph(path, "auto", cache, read_posegraph)
    path.write_text(G2O.replace("VERTEX_SE2 3 1.5", "VERTEX_SE2 3 1.25"))
    moved = cached_posegraph(path, "auto", cache, read_posegraph)
    assert moved.positions[3][0] == 1.25
    assert len(entries(cache)) == 2


def test_a_graph_with_warnings_is_not_kept(tmp_path: Path) -> None:
    path = tmp_path / "poses.g2o"
    path.write_text(G2O + "FIX 0\n")  # an unknown tag: skipped with a warning
    read = read_posegraph(path)
    assert read.warnings
    cache = CacheFolder(tmp_path / "cache")
    again = cached_posegraph(path, "auto", cache, read_posegraph)
    assert again.warnings == read.warnings and not cache.folder.exists()


def test_a_damaged_entry_is_a_miss(tmp_path: Path) -> None:
    path = tmp_path / "poses.g2o"
    path.write_text(G2O)
    cache = CacheFolder(tmp_path / "cache")
    cached_posegraph(path, "auto", cache, read_posegraph)
    (entry,) = cache.folder.iterdir()
    data = bytearray(entry.read_bytes())
    data[len(data) // 2] ^= 0xFF
    entry.write_bytes(bytes(data))
    assert same(cached_posegraph(path, "auto", cache, read_posegraph), read_posegraph(path))
