"""The roadmap cache: hits give the same roadmap, and no change of input can hit."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import numpy as np
import pytest
from test_roadmap_cli import make_world

import navlang.roadmap.build as build_module
from navlang.cachedir import CacheFolder, unusable
from navlang.cli import main
from navlang.roadmap.cache import cache_key, decode, encode
from navlang.roadmap.store import cached_roadmap
from navlang.world.load import load_world_file

ARRAYS = ("ids", "positions", "indptr", "indices", "weights", "kinds")


def same(a, b) -> bool:
    return all(np.array_equal(getattr(a, n), getattr(b, n)) for n in ARRAYS) and a.stats == b.stats


@pytest.fixture
def world(tmp_path):
    return load_world_file(make_world(tmp_path / "w"))


def test_round_trip_and_hit(world, tmp_path, monkeypatch) -> None:
    cache = CacheFolder(tmp_path / "cache")
    built = cached_roadmap(world, cache)
    assert len(list(cache.folder.iterdir())) == 1

    def no_build(*args, **kwargs):
        raise AssertionError("the cache should have been used")

    monkeypatch.setattr(build_module, "build_roadmap", no_build)
    assert same(cached_roadmap(world, cache), built)


def test_every_input_is_in_the_key(world) -> None:
    key = cache_key(world)
    config = world.config
    changed = [
        dataclasses.replace(
            world,
            config=dataclasses.replace(config, roadmap=dataclasses.replace(config.roadmap, k=4)),
        ),
        dataclasses.replace(
            world,
            config=dataclasses.replace(
                config, roadmap=dataclasses.replace(config.roadmap, robot_radius=0.1)
            ),
        ),
        dataclasses.replace(world, map=None),
        dataclasses.replace(world, map=dataclasses.replace(world.map, origin=(0.0, 0.01, 0.0))),
        dataclasses.replace(
            world,
            posegraph=dataclasses.replace(
                world.posegraph, positions=world.posegraph.positions + 1e-12
            ),
        ),
        dataclasses.replace(
            world,
            posegraph=dataclasses.replace(world.posegraph, edges=world.posegraph.edges[:-1]),
        ),
    ]
    grid = world.map.grid.copy()
    grid[0, 0] = 100
    changed.append(dataclasses.replace(world, map=dataclasses.replace(world.map, grid=grid)))
    keys = {cache_key(w) for w in changed}
    assert key not in keys and len(keys) == len(changed)


def test_damaged_entries_are_misses(world) -> None:
    roadmap = build_module.build_roadmap(world)
    key = cache_key(world)
    data = encode(roadmap, key)
    assert same(decode(data, world, key), roadmap)
    assert decode(data, world, "0" * 64) is None  # another key
    assert decode(data[: len(data) // 2], world, key) is None  # truncated
    flipped = bytearray(data)
    flipped[-200] ^= 0xFF
    assert decode(bytes(flipped), world, key) is None  # digest mismatch or broken zip
    assert decode(b"not a cache", world, key) is None
    rng = np.random.default_rng(0)
    for at in rng.integers(0, len(data), 40).tolist():
        damaged = bytearray(data)
        damaged[at] ^= 0x5A
        found = decode(bytes(damaged), world, key)
        assert found is None or same(found, roadmap)  # a flip in zip padding changes nothing


def test_cli_cache_gives_the_same_report(tmp_path, capsys) -> None:
    world = make_world(tmp_path / "w")
    cache = tmp_path / "cache"
    assert main(["roadmap", "--world", str(world), "--cache-dir", str(cache)]) == 0
    first = capsys.readouterr().out
    assert main(["roadmap", "--world", str(world), "--cache-dir", str(cache)]) == 0
    assert capsys.readouterr().out == first
    # An edited pose graph is a new entry, not the old one.
    graph = world.parent / "posegraph.g2o"
    graph.write_text(graph.read_text().replace("VERTEX_SE2 20 9.0 9.0", "VERTEX_SE2 20 0.3 0.6"))
    assert main(["roadmap", "--world", str(world), "--cache-dir", str(cache)]) == 0
    assert capsys.readouterr().out != first
    names = sorted(p.name.split("-")[0] for p in cache.iterdir())
    assert names == ["posegraph", "posegraph", "roadmap", "roadmap"]


@pytest.mark.parametrize(
    ("name", "why"),
    [("a_file", "it is not a folder"), ("a_file/below", "not a directory")],
)
def test_an_unusable_cache_folder_is_said_once_and_the_run_goes_on(
    tmp_path, capsys, name: str, why: str
) -> None:
    world = make_world(tmp_path / "w")
    (tmp_path / "a_file").write_text("not a folder\n")
    cache = tmp_path / name
    assert main(["roadmap", "--world", str(world), "--cache-dir", str(cache)]) == 0
    shown = capsys.readouterr()
    assert shown.err.count("warning: cache folder") == 1
    assert f"cache folder {cache} cannot be used ({why}); running without the cache" in shown.err
    assert main(["roadmap", "--world", str(world)]) == 0
    assert capsys.readouterr().out == shown.out  # the same report as with no cache


def test_a_missing_cache_folder_is_made(tmp_path) -> None:
    folder = tmp_path / "new" / "cache"
    assert unusable(folder) is None and folder.is_dir()
    assert unusable(Path(os.devnull)) == "it is not a folder"
