"""A run over many worlds keeps their loaded parts within a memory budget (`WorldRegistry`):
the worlds compiled in longest ago are forgotten and loaded again when a program needs them,
with the same results. An editor's open programs keep their worlds loaded, a forgotten world
stays whole for whoever still holds it, and small worlds all stay loaded by default.

The policy tests give every world the same size (`loaded_bytes` replaced) so that the budget
says how many stay; `loaded_bytes` itself is tested on a real world."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from workspace_worlds import write_world

from navlang.cachedir import CacheFolder
from navlang.cli import main
from navlang.workspace import worlds as registry_module
from navlang.workspace.engine import Analysis, Workspace
from navlang.workspace.worlds import WorldRegistry, WorldState, loaded_bytes

MB = 1 << 20


@pytest.fixture
def one_mb_each(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(registry_module, "loaded_bytes", lambda state: MB)


PROGRAM = 'start at dock\ngo to gate\ngo to "café"\n'


def _fleet(root: Path, count: int) -> list[Path]:
    """`count` worlds `wI` under `root`, each with the program `pI.nav`; their `world.toml`s."""
    worlds = [write_world(root / f"w{i}") for i in range(count)]
    for world in worlds:
        _program(world).write_text(PROGRAM, encoding="utf-8")
    return worlds


def _program(world: Path) -> Path:
    return world.parent / f"p{world.parent.name[1:]}.nav"


def _compiled(workspace: Workspace, program: Path, *, keep_open: bool = False) -> Analysis:
    workspace.open(program, program.read_text(encoding="utf-8"), 1)
    analysis = workspace.analyse(program)
    if not keep_open:
        workspace.close(program)
    assert analysis is not None and analysis.compiled is not None, analysis
    return analysis


@pytest.mark.usefixtures("one_mb_each")
def test_only_the_last_worlds_stay_loaded_and_a_forgotten_one_loads_again(
    tmp_path: Path,
) -> None:
    worlds = _fleet(tmp_path, 3)
    workspace = Workspace(keep_loaded_mb=2.5)
    first = [_compiled(workspace, _program(w)) for w in worlds]
    assert [workspace.world_at(w).loaded for w in worlds] == [False, True, True]
    again = _compiled(workspace, _program(worlds[0]))
    assert again.compiled == first[0].compiled
    assert again.world is not first[0].world  # read and loaded afresh
    assert [workspace.world_at(w).loaded for w in worlds] == [True, False, True]


@pytest.mark.usefixtures("one_mb_each")
def test_a_forgotten_world_stays_whole_for_its_holders(tmp_path: Path) -> None:
    worlds = _fleet(tmp_path, 2)
    workspace = Workspace(keep_loaded_mb=0)
    held = _compiled(workspace, _program(worlds[0]))
    _compiled(workspace, _program(worlds[1]))
    assert not workspace.world_at(worlds[0]).loaded
    assert held.world is not None and held.world.roadmap is not None


@pytest.mark.usefixtures("one_mb_each")
def test_an_open_program_keeps_its_world_loaded(tmp_path: Path) -> None:
    worlds = _fleet(tmp_path, 3)
    workspace = Workspace(keep_loaded_mb=0)
    editing = _compiled(workspace, _program(worlds[0]), keep_open=True)
    for world in worlds[1:]:
        _compiled(workspace, _program(world))
    assert workspace.world_at(worlds[0]) is editing.world
    assert editing.world is not None and editing.world.loaded
    assert [workspace.world_at(w).loaded for w in worlds[1:]] == [False, True]


def test_a_replaced_state_is_not_kept(tmp_path: Path) -> None:
    [world] = _fleet(tmp_path, 1)
    registry = WorldRegistry(budget_mb=0)
    old = registry.state(world)
    (world.parent / "landmarks.yaml").write_text("landmarks: {}\n", encoding="utf-8")
    new = registry.state(world, current=True)
    assert new is not old
    registry.load(old)  # loads what it was given, but the registry holds only `new`
    assert old.loaded and not new.loaded and registry.state(world) is new


def test_small_worlds_all_stay_loaded_by_default(tmp_path: Path) -> None:
    worlds = _fleet(tmp_path, 4)
    workspace = Workspace()
    first = [_compiled(workspace, _program(w)).world for w in worlds]
    assert [workspace.world_at(w) for w in worlds] == first


def test_loaded_bytes_counts_the_arrays_and_what_the_searches_cache(tmp_path: Path) -> None:
    [world] = _fleet(tmp_path, 1)
    workspace = Workspace()
    state = workspace.loaded_world(_program(world))
    assert isinstance(state, WorldState) and state.roadmap is not None
    roadmap = state.roadmap
    arrays = sum(a.nbytes for a in (roadmap.indptr, roadmap.indices, roadmap.weights))
    fresh = loaded_bytes(state)
    assert fresh >= arrays
    _compiled(workspace, _program(world))
    assert loaded_bytes(state) >= fresh + roadmap.weights.nbytes  # the search matrix's copy


@pytest.mark.usefixtures("one_mb_each")
def test_compile_over_more_worlds_than_it_keeps_writes_what_one_at_a_time_writes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(registry_module, "KEEP_LOADED_MB", 2.5)
    worlds = _fleet(tmp_path, 3)
    back = worlds[0].parent / "back.nav"  # the first world again, after two others
    back.write_text(PROGRAM, encoding="utf-8")
    programs = [_program(w) for w in worlds] + [back]
    monkeypatch.setattr(sys, "argv", ["navlang"])
    alone = []
    (tmp_path / "alone").mkdir()
    for program in programs:
        out = tmp_path / "alone" / f"{program.stem}.path.json"
        assert main(["compile", str(program), "-o", str(out)]) == 0
        alone.append(out.read_bytes())
    loads: list[str] = []
    real_load = registry_module.load_parts

    def counted(state: WorldState, cache: CacheFolder | None = None) -> None:
        if not state.loaded:
            loads.append(state.path.parent.name)
        real_load(state, cache)

    monkeypatch.setattr(registry_module, "load_parts", counted)
    together = tmp_path / "together"
    assert main(["compile", *map(str, programs), "--out-dir", str(together)]) == 0
    capsys.readouterr()
    assert loads == ["w0", "w1", "w2", "w0"]  # the first world was dropped and loaded again
    assert [(together / f"{p.stem}.path.json").read_bytes() for p in programs] == alone
