"""The roadmap cache folder shared by processes: bounded by least-recently-used eviction, and
safe when many processes build, store, read and evict at once."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from test_roadmap_cli import make_world

from navlang.cachedir import CacheFolder, evict
from navlang.roadmap.build import build_roadmap
from navlang.roadmap.cache import cache_key, encode
from navlang.roadmap.store import cached_roadmap
from navlang.world.load import load_world_file


def entries(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.name.startswith("roadmap-"))


def test_eviction_removes_the_least_recently_used(tmp_path: Path) -> None:
    folder = tmp_path / "cache"
    folder.mkdir()
    now = time.time()
    for age, name in enumerate(["c", "b", "a"]):  # a is the oldest use
        entry = folder / f"roadmap-{name}.bin"
        entry.write_bytes(b"x" * 100)
        os.utime(entry, (now - 100 * age, now - 100 * age))
    (folder / "other.txt").write_bytes(b"y" * 1000)  # not an entry: never counted or removed
    evict(folder, 250)
    assert [p.name for p in entries(folder)] == ["roadmap-b.bin", "roadmap-c.bin"]
    evict(folder, 100, keep=folder / "roadmap-b.bin")
    assert [p.name for p in entries(folder)] == ["roadmap-b.bin"]
    assert (folder / "other.txt").exists()


def test_a_hit_is_a_use(tmp_path: Path) -> None:
    world = load_world_file(make_world(tmp_path / "w"))
    cache = CacheFolder(tmp_path / "cache")
    cached_roadmap(world, cache)
    (entry,) = entries(cache.folder)
    os.utime(entry, (0, 0))
    cached_roadmap(world, cache)
    assert entry.stat().st_mtime > 1e9


def test_the_bound_holds_after_a_store_and_old_entries_go(tmp_path: Path) -> None:
    cache = CacheFolder(tmp_path / "cache", max_bytes=1024 * 1024)
    cache.folder.mkdir()
    stale = cache.folder / "roadmap-old.bin"
    stale.write_bytes(b"x" * (1024 * 1024))
    os.utime(stale, (0, 0))
    # An entry of an earlier version goes whatever the room: it is never read again.
    (cache.folder / "roadmap-earlier.npz").write_bytes(b"x")
    world = load_world_file(make_world(tmp_path / "w"))
    cached_roadmap(world, cache)
    assert [p.name for p in entries(cache.folder)] == [f"roadmap-{cache_key(world)}.bin"]


def test_a_symlink_at_an_entry_name_is_replaced_not_written_through(tmp_path: Path) -> None:
    # Another job sharing the folder (CI caches keep symlinks) may plant a link at the name.
    world = load_world_file(make_world(tmp_path / "w"))
    cache = CacheFolder(tmp_path / "cache")
    cache.folder.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_bytes(b"not yours\n")
    entry = cache.entry("roadmap", cache_key(world))
    entry.symlink_to(victim)
    roadmap = cached_roadmap(world, cache)
    assert victim.read_bytes() == b"not yours\n"
    assert not entry.is_symlink() and entry.is_file()
    assert cached_roadmap(world, cache).edge_count == roadmap.edge_count


RACER = """
import sys
from pathlib import Path
from navlang.cachedir import CacheFolder
from navlang.roadmap.store import cached_roadmap
from navlang.world.load import load_world_file
worlds = [load_world_file(Path(p)) for p in sys.argv[3:]]
cache = CacheFolder(Path(sys.argv[1]), max_bytes=int(sys.argv[2]))
out = []
for round in range(6):
    for world in worlds:
        roadmap = cached_roadmap(world, cache)
        out.append(f"{roadmap.node_count} {roadmap.edge_count} {float(roadmap.weights.sum())!r}")
print("\\n".join(out))
"""


def test_eight_processes_race_on_one_cache_folder(tmp_path: Path) -> None:
    # Three worlds whose entries do not all fit: the processes store, read and evict each
    # other's entries all the time. Every roadmap they get must be the one a build gives.
    worlds = []
    for i in range(3):
        path = make_world(tmp_path / f"w{i}")
        graph = path.parent / "posegraph.g2o"
        moved = graph.read_text().replace("VERTEX_SE2 20 9.0 9.0", f"VERTEX_SE2 20 {i}.5 0.5")
        graph.write_text(moved)
        worlds.append(path)
    built = []
    sizes = []
    for path in worlds:
        world = load_world_file(path)
        roadmap = build_roadmap(world)
        built.append(f"{roadmap.node_count} {roadmap.edge_count} {float(roadmap.weights.sum())!r}")
        sizes.append(len(encode(roadmap, cache_key(world))))
    assert len(set(built)) == 3
    folder = tmp_path / "cache"
    size = max(sizes) * 3 // 2  # room for one entry and a half: every store evicts
    racers = [
        subprocess.Popen(
            [sys.executable, "-c", RACER, str(folder), str(size), *map(str, worlds)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for _ in range(8)
    ]
    for racer in racers:
        out, err = racer.communicate(timeout=300)
        assert racer.returncode == 0, err
        assert err == ""
        assert out.split("\n")[:-1] == built * 6
    assert not [p for p in folder.iterdir() if p.name.endswith(".tmp")]
