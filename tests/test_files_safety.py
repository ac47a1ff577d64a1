"""The write rules as the commands keep them (docs/cli.md "Output files"): an output that is a
symlink loop is a usage error, and no command but `--out-dir` makes a missing folder."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from navlang.cli import main

OFFICE = Path(__file__).resolve().parents[1] / "programs" / "office"


@pytest.fixture
def office(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A copy of the office programs and world, and the current folder the test's own."""
    world = tmp_path / "office"
    shutil.copytree(OFFICE, world)
    monkeypatch.chdir(tmp_path)
    return world


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    return code, capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "loop", "words"),
    [
        (["office/mcs1.nav", "-o", "loop1"], "loop1", "cannot write loop1: it is a symlink loop"),
        (
            ["office/mcs1.nav", "office/mcs2.nav"],
            "office/mcs2.path.json",
            "cannot write office/mcs2.path.json: it is a symlink loop",
        ),
        (
            ["office/mcs1.nav", "--out-dir", "dloop1"],
            "dloop1",
            "cannot write dloop1/mcs1.path.json: dloop1 is a symlink loop",
        ),
    ],
    ids=["output", "default-output", "out-dir"],
)
def test_compile_into_a_symlink_loop_is_a_usage_error(
    office: Path, capsys: pytest.CaptureFixture[str], argv: list[str], loop: str, words: str
) -> None:
    Path(loop).unlink(missing_ok=True)
    Path(loop).symlink_to(Path(loop).name)
    code, err = run(capsys, "compile", *argv)
    assert code == 2, err
    assert words in err and "internal error" not in err


def test_roadmap_export_into_a_missing_folder_makes_nothing(
    office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = sorted(Path().rglob("*"))
    code, err = run(capsys, "roadmap", "--world", "office", "--export", "nof1/x.geojson")
    assert code == 2, err
    assert "cannot write nof1/x.geojson: the folder nof1 does not exist" in err
    assert sorted(Path().rglob("*")) == before


def test_junit_xml_into_a_missing_folder_makes_nothing(
    office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = sorted(Path().rglob("*"))
    code, err = run(capsys, "test", "office/mcs1.nav", "--junit-xml", "nof2/j.xml")
    assert code == 2, err
    assert "cannot write nof2/j.xml: the folder nof2 does not exist" in err
    assert sorted(Path().rglob("*")) == before


def test_out_dir_makes_its_folders(office: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err = run(capsys, "compile", "office/mcs1.nav", "--out-dir", "ci/paths")
    assert code == 0, err
    written = json.loads((Path("ci") / "paths" / "mcs1.path.json").read_text(encoding="utf-8"))
    committed = json.loads((office / "mcs1.path.json").read_text(encoding="utf-8"))
    assert written["waypoints"] == committed["waypoints"]
