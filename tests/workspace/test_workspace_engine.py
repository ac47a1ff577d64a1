"""The workspace engine: documents, worlds loaded once and again after a change on disk, the
same stages as the CLI, and stale runs abandoned."""

from __future__ import annotations

import os
import shutil
import threading
import time
from pathlib import Path

from workspace_worlds import opened, write_world

from navlang.cli.compile import Session
from navlang.workspace.engine import Workspace

ROOT = Path(__file__).resolve().parents[2]
OFFICE = ROOT / "programs" / "office"
PROGRAM = 'start at dock\ngo to "café"\ngo to "🚀 pad"\ngo to "倉庫"\nstop at gate\n'


def test_office_program_compiles_as_the_cli_compiles_it() -> None:
    program = OFFICE / "mcs2.nav"
    workspace = Workspace()
    workspace.open(program, program.read_text(encoding="utf-8"), 1)
    analysis = workspace.analyse(program)
    assert analysis is not None and analysis.compiled is not None
    assert analysis.diagnostics == ()
    outcome = Session(None, None, 100_000, 100_000).compile(program, str(program.resolve()))
    assert outcome.path is not None
    assert analysis.compiled.waypoints == outcome.path.waypoints
    assert analysis.compiled.segments == outcome.path.segments
    assert analysis.world is not None and analysis.world.path == OFFICE / "world.toml"
    assert analysis.world.landmark_file == OFFICE / "landmarks.yaml"


def test_front_end_errors_come_without_a_compile(tmp_path: Path) -> None:
    workspace, program = opened(tmp_path, "start at dock\ngo to cafe\n", 3)
    analysis = workspace.analyse(program)
    assert analysis is not None and analysis.version == 3
    assert [d.code for d in analysis.diagnostics] == ["E201"]
    assert analysis.diagnostics[0].help == "did you mean `café`?"
    assert analysis.program is not None and analysis.compiled is None


def test_unicode_names_compile_and_versions_replace_each_other(tmp_path: Path) -> None:
    workspace, program = opened(tmp_path, PROGRAM, 1)
    first = workspace.analyse(program)
    assert first is not None and first.compiled is not None, first
    assert [s.landmark for s in first.compiled.segments] == [
        "dock",
        "café",
        "🚀 pad",
        "倉庫",
        "gate",
    ]
    workspace.change(program, PROGRAM.replace("gate", "nowhere"), 2)
    second = workspace.analyse(program)
    assert second is not None and second.version == 2 and second.compiled is None
    assert workspace.analyse(program) is second  # kept until something changes
    workspace.close(program)
    assert workspace.analyse(program) is None


def test_world_override_and_no_world(tmp_path: Path) -> None:
    world = write_world(tmp_path / "w")
    elsewhere = tmp_path / "elsewhere" / "a.nav"
    elsewhere.parent.mkdir()
    plain = Workspace()
    plain.open(elsewhere, PROGRAM, 1)
    alone = plain.analyse(elsewhere)
    assert alone is not None and alone.world is None and alone.diagnostics == ()
    assert alone.compiled is None
    given = Workspace(world=world.parent)
    given.open(elsewhere, PROGRAM, 1)
    found = given.analyse(elsewhere)
    assert found is not None and found.compiled is not None
    assert given.world_of(elsewhere) is found.world


def test_a_world_is_read_once_and_again_after_a_change_on_disk(tmp_path: Path) -> None:
    world = write_world(tmp_path)
    workspace = Workspace()
    program = tmp_path / "a.nav"
    workspace.open(program, PROGRAM, 1)
    before = workspace.analyse(program)
    assert before is not None and before.compiled is not None
    assert workspace.world_of(program) is before.world
    landmarks = tmp_path / "landmarks.yaml"
    landmarks.write_text(landmarks.read_text(encoding="utf-8").replace("gate", "exit"), "utf-8")
    # Same size, so only the modification time tells: make sure it moves.
    stat = landmarks.stat()
    os.utime(landmarks, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    assert workspace.files_changed([landmarks]) == {program.resolve()}
    after = workspace.analyse(program)
    assert after is not None and after.world is not before.world
    assert [d.code for d in after.diagnostics] == ["E201"]
    assert workspace.files_changed([tmp_path / "unrelated.txt"]) == set()
    assert world in {w.path for w in [after.world] if w is not None}


def test_programs_of_a_world_are_the_open_ones_and_those_on_disk(tmp_path: Path) -> None:
    world = write_world(tmp_path)
    (tmp_path / "disk.nav").write_text("start at dock\n", encoding="utf-8")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "deep.nav").write_text("start at gate\n", encoding="utf-8")
    write_world(tmp_path / "other")
    (tmp_path / "other" / "theirs.nav").write_text("start at dock\n", encoding="utf-8")
    workspace = Workspace()
    workspace.open(tmp_path / "disk.nav", "start at café\n", 4)
    programs = dict(workspace.programs_of_world(world))
    assert sorted(programs) == [tmp_path / "disk.nav", tmp_path / "sub" / "deep.nav"]
    assert programs[tmp_path / "disk.nav"] == "start at café\n"
    assert [d.path for d in workspace.documents_of_world(world)] == [tmp_path / "disk.nav"]


def test_a_newer_version_supersedes_a_running_compile(tmp_path: Path) -> None:
    write_world(tmp_path)
    workspace = Workspace(max_steps=10**7)
    program = tmp_path / "a.nav"
    slow = "start at dock\nloop 200000 <\n  go to gate\n  go to dock\n>\n"
    workspace.open(program, slow, 1)
    assert workspace.loaded_world(program) is not None  # the world is loaded before timing
    results = []
    worker = threading.Thread(target=lambda: results.append(workspace.analyse(program)))
    started = time.perf_counter()
    worker.start()
    time.sleep(0.05)
    workspace.change(program, "start at dock\n", 2)
    worker.join()
    took = time.perf_counter() - started
    assert results[0] is not None and results[0].superseded and results[0].version == 1
    current = workspace.analyse(program)
    assert current is not None and current.version == 2 and current.compiled is not None
    # The whole run takes seconds (400000 searches); the stale one stopped at once.
    assert took < 1.0


def test_an_edited_map_image_is_a_change_of_its_world(tmp_path: Path) -> None:
    # The map YAML names the image, not world.toml: the image counts once the world is loaded.
    world = tmp_path / "office"
    shutil.copytree(OFFICE, world)
    program = world / "mcs1.nav"
    workspace = Workspace()
    workspace.open(program, program.read_text(encoding="utf-8"), 1)
    before = workspace.analyse(program)
    assert before is not None and before.compiled is not None
    assert not [d for d in before.diagnostics if d.code == "W521"]
    image = world / "map.pgm"
    header = b"P5\n388 239\n255\n"
    assert image.read_bytes().startswith(header)
    image.write_bytes(header + bytes(388 * 239))  # every cell occupied, the same size
    stat = image.stat()
    os.utime(image, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    assert workspace.files_changed([image]) == {program.resolve()}
    after = workspace.analyse(program)
    assert after is not None and after.world is not before.world
    assert [d for d in after.diagnostics if d.code == "W521"]  # the path now crosses walls
    # Without a notice from the editor the next analysis sees it too, and the same world again
    # (load_world's own memo) is no stale copy either.
    image.write_bytes(OFFICE.joinpath("map.pgm").read_bytes())
    os.utime(image, ns=(stat.st_atime_ns, stat.st_mtime_ns + 2 * 10**9))
    workspace.change(program, program.read_text(encoding="utf-8") + "\n", 2)
    again = workspace.analyse(program)
    assert again is not None and again.compiled is not None
    assert not [d for d in again.diagnostics if d.code == "W521"]
