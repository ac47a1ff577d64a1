"""`navlang roadmap`'s 2-D outputs and places: the DOT picture needs the map plane as every
2-D output does (DECISIONS Round 2), and a place beyond any pose graph's range is refused
before it could print a distance of Infinity, which is no JSON."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from navlang.cli import main

OFFICE = Path(__file__).resolve().parents[2] / "programs" / "office"


def test_the_dot_picture_needs_the_map_plane(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "pg.g2o").write_text(
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0.5 0 0\nEDGE_SE2 0 1 0.5 0 0 1 0 0 1 0 1\n"
    )
    (tmp_path / "world.toml").write_text('[world]\nposegraph = "pg.g2o"\nup = "-y"\n')
    monkeypatch.chdir(tmp_path)
    assert main(["roadmap", "--export", "r.dot"]) == 1
    err = capsys.readouterr().err
    assert "error[E340]: the DOT picture of the roadmap (`--export FILE.dot`) is 2-D" in err
    assert not (tmp_path / "r.dot").exists()


@pytest.mark.parametrize("place", ["1e308,1e308", "0,-2e12"])
def test_a_place_out_of_range_is_a_usage_error(
    place: str, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    shutil.copytree(OFFICE, tmp_path / "office")
    monkeypatch.chdir(tmp_path / "office")
    with pytest.raises(SystemExit) as stopped:
        main(["roadmap", "--near", place, "--format", "json"])
    assert stopped.value.code == 2
    out, err = capsys.readouterr()
    assert out == "" and "a coordinate is over 1e+12 m from the origin" in err
