"""`navlang landmark add NAME --node ID | --at X,Y[,Z]`: landmarks without camera images, and
the landmark file (and world.toml's `landmarks =` line) created when the world has none."""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import pytest

from navlang import cli

OFFICE = Path(__file__).resolve().parents[2] / "programs" / "office"
WORLD_TOML = """# my robot's world
[world]
posegraph = "posegraph.g2o"   # exported from my SLAM

[roadmap]
k = 4   # fewer neighbours
"""


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str]:
    try:
        code = cli.main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out + err


@pytest.fixture
def world(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The office pose graph alone: no map, no images, no landmark file."""
    folder = tmp_path / "mine"
    folder.mkdir()
    shutil.copy(OFFICE / "posegraph.g2o", folder)
    (folder / "world.toml").write_text(WORLD_TOML, encoding="utf-8")
    monkeypatch.chdir(folder)
    return folder


def test_the_first_landmark_creates_the_file_and_the_world_toml_line(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, said = run(capsys, "landmark", "add", "dock", "--at", "3,2")
    assert code == 0
    assert said == (
        "wrote landmarks.yaml (new; world.toml now names it): `dock` at node 44, the keypose "
        "nearest (3, 2) (0.02 m away)\n"
    )
    toml = (world / "world.toml").read_text(encoding="utf-8")
    # Comments and layout kept; the new key joins [world].
    assert toml.startswith("# my robot's world\n[world]\n")
    assert 'posegraph = "posegraph.g2o"   # exported from my SLAM\n' in toml
    assert "k = 4   # fewer neighbours\n" in toml
    assert tomllib.loads(toml)["world"]["landmarks"] == "landmarks.yaml"
    assert (world / "landmarks.yaml").read_text() == "landmarks:\n  dock:\n    node: 44\n"


def test_more_landmarks_by_node_and_a_program_compiles(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert run(capsys, "landmark", "add", "dock", "--node", "44")[0] == 0
    code, said = run(capsys, "landmark", "add", "desk", "--node", "22", "--label", "my desk")
    assert code == 0 and said == "wrote landmarks.yaml: `desk` at node 22\n"
    assert (world / "landmarks.yaml").read_text() == (
        "landmarks:\n  dock:\n    node: 44\n  desk:\n    node: 22\n    label: my desk\n"
    )
    (world / "tour.nav").write_text("start at dock\nstop at desk\n")
    assert run(capsys, "compile", "tour.nav")[0] == 0
    assert (world / "tour.path.json").exists()


def test_a_landmark_file_named_but_missing_is_created(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    toml = WORLD_TOML.replace("[roadmap]", 'landmarks = "marks/places.yaml"\n\n[roadmap]')
    (world / "world.toml").write_text(toml, encoding="utf-8")
    (world / "marks").mkdir()
    code, said = run(capsys, "landmark", "add", "dock", "--at", "3,2,0")
    assert code == 0 and said.startswith("wrote marks/places.yaml (new): `dock` at node 44")
    assert (world / "world.toml").read_text(encoding="utf-8") == toml


def test_a_node_that_is_not_a_vertex(world: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, said = run(capsys, "landmark", "add", "dock", "--node", "999")
    assert code == 1
    assert "error[E620]: node 999 is not a vertex of the pose graph" in said
    assert "navlang roadmap --near" in said
    assert not (world / "landmarks.yaml").exists()
    assert (world / "world.toml").read_text(encoding="utf-8") == WORLD_TOML


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--node", "3", "--at", "1,2"], "not allowed with"),
        (["--keyframe", "3"], "--keyframe needs the landmark's box"),
        (["--node", "3", "--box", "1,2,3,4"], "go with --keyframe"),
        (["--at", "1"], "expected X,Y or X,Y,Z"),
        (["--at", "1,nan"], "expected X,Y or X,Y,Z"),
        ([], "one of the arguments"),
    ],
)
def test_usage_errors(
    world: Path, capsys: pytest.CaptureFixture[str], argv: list[str], words: str
) -> None:
    code, said = run(capsys, "landmark", "add", "dock", *argv)
    assert code == 2 and words in said
    assert not (world / "landmarks.yaml").exists()


def test_replace_finds_the_name_after_normalisation(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert run(capsys, "landmark", "add", "caf\u00e9", "--node", "3")[0] == 0
    code, said = run(capsys, "landmark", "add", "cafe\u0301", "--node", "4")
    assert code == 1 and "E613" in said
    assert run(capsys, "landmark", "add", "cafe\u0301", "--node", "5", "--replace")[0] == 0
    assert (world / "landmarks.yaml").read_text() == "landmarks:\n  caf\u00e9:\n    node: 5\n"


def test_negative_coordinates_follow_the_option_like_any_others(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # argparse alone would take `-0.2,-0.1` for an option and say `expected one argument`.
    code, said = run(capsys, "roadmap", "--near", "-0.2,-0.1", "-n", "1")
    assert code == 0 and "nodes nearest (-0.2, -0.1):" in said
    code, said = run(capsys, "landmark", "add", "dock", "--at", "-0.2,-0.1")
    assert code == 0 and "`dock` at node 0, the keypose nearest (-0.2, -0.1)" in said
    code, said = run(capsys, "roadmap", "--near", "-x")  # an option-like word stays one
    assert code == 2 and "expected one argument" in said


def test_a_landmark_file_there_but_unnamed_is_merged_into_and_not_called_new(
    world: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (world / "landmarks.yaml").write_text("landmarks:\n  gate:\n    node: 3\n", encoding="utf-8")
    code, said = run(capsys, "landmark", "add", "dock", "--node", "44")
    assert code == 0 and said.startswith("wrote landmarks.yaml (world.toml now names it): ")
    text = (world / "landmarks.yaml").read_text(encoding="utf-8")
    assert "gate:" in text and "dock:" in text
