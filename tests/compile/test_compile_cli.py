"""`navlang compile` and `navlang test` end to end on the golden world (in a temporary copy)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from navlang.cli import main

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "compile"
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def tree(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The golden world (with its programs/) under a fresh folder that is also the current
    folder, so paths on the command line are short and relative."""
    shutil.copytree(GOLDEN / "world", tmp_path / "world")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_compile_writes_beside_the_program_and_says_so(tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    out = tree / "world" / "programs" / "tour.path.json"
    out.unlink()
    assert main(["compile", "world/programs/tour.nav"]) == 0
    stdout = capsys.readouterr().out
    data = json.loads(out.read_text(encoding="utf-8"))
    assert stdout == (
        f"wrote world/programs/tour.path.json: {len(data['waypoints'])} waypoints, "
        f"{len(data['segments'])} segments, {data['length']:.1f} m, {data['duration']:.1f} s\n"
    )
    expected = GOLDEN / "world" / "programs" / "tour.path.json"
    assert out.read_text(encoding="utf-8") == expected.read_text(encoding="utf-8")
    assert data["program"] == "tour.nav" and data["world"] == "../world.toml"


def test_several_programs_share_one_world_load(tree: Path, monkeypatch, capsys) -> None:  # type: ignore[no-untyped-def]
    import navlang.roadmap.build as build
    import navlang.world.load as load

    calls = {"load": 0, "build": 0}
    real_load, real_build = load.load_world, build.build_roadmap

    def counting_load(config, cache=None):  # type: ignore[no-untyped-def]
        calls["load"] += 1
        return real_load(config, cache)

    def counting_build(world, **kw):  # type: ignore[no-untyped-def]
        calls["build"] += 1
        return real_build(world, **kw)

    monkeypatch.setattr(load, "load_world", counting_load)
    monkeypatch.setattr(build, "build_roadmap", counting_build)
    code = main(["compile", "world/programs", "--out-dir", "out"])
    assert code == 1  # the error cases fail ...
    assert sorted(p.name for p in (tree / "out").iterdir()) == [
        "round2.path.json",
        "tour.path.json",
    ]
    assert calls == {"load": 1, "build": 1}
    err = capsys.readouterr().err
    assert "error[E501]" in err and "error[E503]" in err


def test_nothing_is_written_for_a_program_with_errors(tree: Path) -> None:
    assert main(["compile", "world/programs/E501_components.nav"]) == 1
    assert not (tree / "world" / "programs" / "E501_components.path.json").exists()


def test_max_waypoints(tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    program = "world/programs/tour.nav"
    out = tree / "world" / "programs" / "tour.path.json"
    out.unlink(missing_ok=True)
    assert main(["compile", program, "--max-waypoints", "20"]) == 1
    assert "error[E515]: the path would have more than 20 waypoints" in capsys.readouterr().err
    assert not out.exists()
    for command in (["compile", program], ["test", program], ["render", program, "-o", "x.png"]):
        with pytest.raises(SystemExit) as caught:
            main([*command, "--max-waypoints", "0"])
        assert caught.value.code == 2
    assert main(["compile", program, "--max-waypoints", "100000"]) == 0 and out.exists()


def test_output_options(tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    program = "world/programs/tour.nav"
    assert main(["compile", program, "-o", "elsewhere/t.json"]) == 2  # -o creates no folders
    assert "does not exist" in capsys.readouterr().err and not (tree / "elsewhere").exists()
    (tree / "elsewhere").mkdir()
    assert main(["compile", program, "-o", "elsewhere/t.json"]) == 0
    data = json.loads((tree / "elsewhere" / "t.json").read_text(encoding="utf-8"))
    assert data["program"] == "../world/programs/tour.nav"
    assert data["world"] == "../world/world.toml"
    capsys.readouterr()
    assert main(["compile", program, "-o", "-", "--format", "csv"]) == 0
    header = "index,node,x,y,z,landmark,kind,command,line,duration\n"
    assert capsys.readouterr().out.startswith(header)
    for fmt, suffix in [
        ("geojson", ".path.geojson"),
        ("nav2-yaml", ".waypoints.yaml"),
        ("ros-path", ".ros-path.json"),
    ]:
        assert main(["compile", program, "--format", fmt, "--out-dir", "o"]) == 0
        assert (tree / "o" / f"tour{suffix}").is_file()
    assert main(["compile", "world/programs", "-o", "x.json"]) == 2
    assert main(["compile", "missing.nav"]) == 2


def test_start_from(tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    program = "world/programs/E505_no_heading.nav"  # start at corner; right at corner
    assert main(["compile", program, "--from", "door", "-o", "a.json"]) == 0
    first = json.loads((tree / "a.json").read_text(encoding="utf-8"))["segments"][0]
    assert first["command"] == "start at corner" and first["length"] == 5.0
    assert main(["compile", program, "--from", "node:100", "-o", "b.json"]) == 0
    a, b = (json.loads((tree / f).read_text(encoding="utf-8")) for f in ("a.json", "b.json"))
    assert a["segments"] == b["segments"]
    assert a["waypoints"][0]["landmark"] == "door" and b["waypoints"][0]["landmark"] is None
    capsys.readouterr()
    assert main(["compile", program, "--from", "dor"]) == 2
    assert "did you mean `door`?" in capsys.readouterr().err
    assert main(["compile", program, "--from", "node:999"]) == 2


def test_graph_input_compiles_like_the_program(tree: Path) -> None:
    from navlang.lang.graph_json import dump_graph
    from navlang.lang.pipeline import front_end
    from navlang.lang.reader import read_source

    source = read_source(tree / "world/programs/tour.nav", "world/programs/tour.nav")
    graph = front_end(source).graph
    assert graph is not None
    (tree / "world" / "programs" / "tour.graph.json").write_text(
        dump_graph(graph), encoding="utf-8"
    )
    assert main(["compile", "--graph", "world/programs/tour.graph.json", "-o", "g.json"]) == 0
    assert main(["compile", "world/programs/tour.nav", "-o", "p.json"]) == 0
    g = json.loads((tree / "g.json").read_text(encoding="utf-8"))
    p = json.loads((tree / "p.json").read_text(encoding="utf-8"))
    assert g["waypoints"] == p["waypoints"] and g["segments"] == p["segments"]


def test_no_world_is_an_error(tmp_path: Path, monkeypatch, capsys) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.chdir(tmp_path)
    (tmp_path / "lost.nav").write_text("start at door\n", encoding="utf-8")
    assert main(["compile", "lost.nav"]) == 1
    err = capsys.readouterr().err
    assert "error[E514]: no `world.toml` for `lost.nav` in its folder or any parent" in err
    assert main(["compile", "lost.nav", "--world", "nowhere"]) == 2


def test_a_failed_write_leaves_the_old_file_intact(tree: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    out = tree / "world" / "programs" / "tour.path.json"
    out.write_text("old\n", encoding="utf-8")

    def fail(fd: int) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", fail)  # the data is half on its way to disk
    assert main(["compile", "world/programs/tour.nav"]) == 2
    assert out.read_text(encoding="utf-8") == "old\n"
    assert sorted(p.name for p in out.parent.iterdir() if p.name.startswith(".")) == []


def test_a_writer_failing_halfway_leaves_the_old_file_intact(tree: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    from navlang.compile import writers

    out = tree / "world" / "programs" / "tour.path.json"
    out.write_text("old\n", encoding="utf-8")

    def broken(path, ctx):  # type: ignore[no-untyped-def]
        raise RuntimeError("writer bug")

    monkeypatch.setitem(writers.WRITERS, "json", broken)
    assert main(["compile", "world/programs/tour.nav"]) == 2
    assert out.read_text(encoding="utf-8") == "old\n"


SEEDED_RUN = """
import sys
from navlang.cli import main
for fmt in ("json", "csv", "geojson", "nav2-yaml", "ros-path"):
    code = main(["compile", "world/programs", "--format", fmt, "--out-dir", sys.argv[1]])
    assert code == 1, code  # the error cases fail, the others are written
"""


def test_output_is_identical_across_hash_seeds(tree: Path) -> None:
    outputs = []
    for seed in ("0", "1", "4242"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        subprocess.run(
            [sys.executable, "-c", SEEDED_RUN, f"out-{seed}"],
            capture_output=True,
            env=env,
            check=True,
            cwd=tree,
        )
        folder = tree / f"out-{seed}"
        outputs.append({p.name: p.read_bytes() for p in sorted(folder.iterdir())})
    assert len(outputs[0]) == 10  # tour and round2, five formats each
    assert outputs[0] == outputs[1] == outputs[2]


def test_navlang_test_passes_fails_with_a_diff_and_blesses(tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    programs = tree / "world" / "programs"
    count = len(list(programs.glob("*.nav")))
    assert main(["test", "world/programs"]) == 0
    assert capsys.readouterr().out == f"{count} passed, 0 failed\n"
    expected = programs / "tour.path.json"
    expected.write_text(expected.read_text().replace('"length": 0.0', '"length": 9.0', 1))
    (programs / "E503_turn.stderr").write_text("nothing\n")
    assert main(["test", "world/programs"]) == 1
    out = capsys.readouterr().out
    assert "FAIL world/programs/tour.nav" in out and '-    {"command": "start at door"' in out
    assert "+error[E503]" in out
    assert out.endswith(f"{count - 2} passed, 2 failed\n")
    assert main(["test", "world/programs", "--bless"]) == 0
    assert main(["test", "world/programs"]) == 0
    assert expected.read_text() == (GOLDEN / "world" / "programs" / "tour.path.json").read_text()


def test_navlang_test_does_not_depend_on_the_current_folder(
    tree: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    # World files are named relative to the program's folder, in spans and in messages.
    programs = tree / "world" / "programs"
    landmarks = tree / "world" / "landmarks.yaml"
    landmarks.write_text(landmarks.read_text() + "  north:\n    node: 1\n")
    (programs / "E201_unknown_landmark.stderr").write_text("stale\n")
    assert main(["test", "world/programs/E201_unknown_landmark.nav", "--bless"]) == 0
    blessed = (programs / "E201_unknown_landmark.stderr").read_text()
    assert "error[E331]: landmark `north` is defined twice" in blessed
    assert "--> ../landmarks.yaml:" in blessed and "world/landmarks.yaml" not in blessed
    capsys.readouterr()
    for folder in (programs, tree / "world", tree.parent):
        monkeypatch.chdir(folder)
        assert main(["test", str(programs / "E201_unknown_landmark.nav")]) == 0, folder
        assert capsys.readouterr().out == "1 passed, 0 failed\n"


def test_two_programs_never_write_the_same_file(tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    other = tree / "other"
    other.mkdir()
    shutil.copy(tree / "world" / "programs" / "tour.nav", other / "tour.nav")
    args = ["compile", "world/programs/tour.nav", "other/tour.nav", "--out-dir", "out"]
    assert main([*args, "--world", "world"]) == 2
    assert "would both be written to out/tour.path.json" in capsys.readouterr().err
    assert not (tree / "out").exists()


def test_a_broken_world_is_reported_with_the_program(tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    toml = tree / "world" / "world.toml"
    toml.write_text(toml.read_text().replace("radius = 1.1", "radious = 1.1"))
    out = tree / "world" / "programs" / "tour.path.json"
    out.unlink()
    assert main(["compile", "world/programs/tour.nav"]) == 1
    err = capsys.readouterr().err
    assert "error[E302]" in err and "radious" in err
    assert not out.exists()


@pytest.mark.parametrize(
    ("command", "named", "what"),
    [
        (["check"], "world/world.toml", "a world file"),
        (["fmt", "--check"], "world/landmarks.yaml", "a YAML file"),
        (["compile"], "world/poses.g2o", "a pose graph"),
        (["test"], "world/programs/tour.path.json", "a JSON file"),
        (["test", "--bless"], "world/programs/E201_unknown_landmark.stderr", "an expected file"),
        (["explain"], "world/world.toml", "a world file"),
        (["graph"], "world/world.toml", "a world file"),
        (["render", "-o", "out.png"], "world/world.toml", "a world file"),
    ],
)
def test_a_world_or_test_file_named_as_a_program_is_a_usage_error(  # type: ignore[no-untyped-def]
    tree: Path, capsys, command: list[str], named: str, what: str
) -> None:
    before = sorted(p.relative_to(tree) for p in tree.rglob("*"))
    assert main([*command, named]) == 2
    err = capsys.readouterr().err
    assert f"navlang: error: {named} is {what}" in err and "programs are .nav files" in err
    assert err.count("\n") == 1  # one line, not the file's lines as syntax errors
    assert sorted(p.relative_to(tree) for p in tree.rglob("*")) == before  # nothing written


def test_a_file_name_with_a_newline_stays_on_its_line(tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    programs = tree / "world" / "programs"
    (programs / "odd\nname.nav").write_bytes((programs / "tour.nav").read_bytes())
    assert main(["compile", "world/programs/odd\nname.nav"]) == 0
    (line,) = capsys.readouterr().out.splitlines()
    assert line.startswith("wrote world/programs/odd\u240aname.path.json: ")
    assert (programs / "odd\nname.path.json").is_file()  # the file itself has its real name
