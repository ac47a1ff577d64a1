"""The golden compiler: the output `navlang test` and the plugin compare, one world load per
process however many programs it has."""

from __future__ import annotations

from pathlib import Path

import pytest

import navlang.roadmap.build as build_module
from navlang.goldens.outputs import GoldenCompiler


def test_a_world_is_loaded_once_for_all_its_programs(
    tree: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    builds: list[object] = []
    real = build_module.build_roadmap

    def counted(*args: object, **kwargs: object) -> object:
        builds.append(args)
        return real(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(build_module, "build_roadmap", counted)
    compiler = GoldenCompiler()
    programs = sorted((tree / "world" / "programs").glob("*.nav"))
    outputs = [compiler.actual(program) for program in programs]
    assert len(builds) == 1
    # What is compared does not depend on the folder the program is named from.
    monkeypatch.chdir(tree / "world")
    again = GoldenCompiler()
    assert [again.actual(Path("programs") / p.name) for p in programs] == [
        (Path("programs") / target.name, text) for target, text in outputs
    ]
