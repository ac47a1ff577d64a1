"""The nav2-yaml waypoints file as its readers take it: PyYAML (YAML 1.1, what most ROS Python
scripts use) and ruamel.yaml (YAML 1.2) both read every number as a float, no file or frame
name can break the header comment, and the header and a warning say which frame it is in."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
import yaml
from ruamel.yaml import YAML

from navlang.cli import main
from navlang.compile.yamltext import comment_text, yaml_float

# Coordinates whose shortest decimal has an exponent: `3e-06` is a string to YAML 1.1.
VERTICES = [(0, 3e-06, 1e-05), (1, 1.000003, 2.5e-05), (2, 2.0, -3e-06), (3, 3.0, 0.5)]


def _world(folder: Path, frame: str = "map") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    lines = [f"VERTEX_SE2 {v} {x!r} {y!r} 0" for v, x, y in VERTICES]
    lines += [f"EDGE_SE2 {v} {v + 1} 1 0 0 1 0 0 1 0 1" for v in range(len(VERTICES) - 1)]
    (folder / "poses.g2o").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (folder / "landmarks.yaml").write_text(
        "landmarks:\n  a:\n    node: 0\n  b:\n    node: 3\n", encoding="utf-8"
    )
    (folder / "world.toml").write_text(
        f'[world]\nposegraph = "poses.g2o"\nlandmarks = "landmarks.yaml"\nframe = "{frame}"\n'
        "[roadmap]\nk = 2\nradius = 1.05\n",
        encoding="utf-8",
    )
    return folder


def _numbers(value: object) -> list[object]:
    if isinstance(value, dict):
        return [n for v in value.values() for n in _numbers(v)]
    if isinstance(value, list):
        return [n for v in value for n in _numbers(v)]
    return [value]


def _compile(program: Path, out: Path, capsys: pytest.CaptureFixture[str]) -> tuple[str, str]:
    code = main(["compile", str(program), "--format", "nav2-yaml", "-o", str(out)])
    assert code == 0
    return out.read_text(encoding="utf-8"), capsys.readouterr().err


def test_yaml_1_1_and_1_2_readers_read_floats(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = _world(tmp_path / "w")
    (world / "p.nav").write_text("start at a\ngo to b\n", encoding="utf-8")
    text, _ = _compile(world / "p.nav", tmp_path / "w.yaml", capsys)
    assert "e-06" in text  # the case that matters is there
    for data in (yaml.safe_load(text), YAML(typ="safe", pure=True).load(io.StringIO(text))):
        values = _numbers(data["waypoints"])
        assert len(values) == 4 * 7 and all(type(v) is float for v in values), values
    first = yaml.safe_load(text)["waypoints"]["waypoint0"]["pose"]
    assert first == [3e-06, 1e-05, 0.0]


@pytest.mark.parametrize("value", [3e-06, 1e16, -2.5e-05, 0.0, 1.0, 123.456, 1e-300, 5e300])
def test_yaml_float_round_trips_in_both_yaml_versions(value: float) -> None:
    text = yaml_float(value)
    assert yaml.safe_load(text) == value and type(yaml.safe_load(text)) is float
    assert YAML(typ="safe", pure=True).load(text) == value


@pytest.mark.parametrize("name", ["a\nb.nav", "c\rd.nav", "e\x85f.nav", "g\u2028h.nav", "i\tj.nav"])
def test_no_name_breaks_the_header_comment(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = _world(tmp_path / "w")
    program = world / name
    program.write_text("start at a\ngo to b\n", encoding="utf-8")
    text, _ = _compile(program, tmp_path / "w.yaml", capsys)
    data = yaml.safe_load(text)
    assert list(data) == ["waypoints"] and len(data["waypoints"]) == 4
    assert YAML(typ="safe", pure=True).load(text)["waypoints"] == data["waypoints"]
    header = text.splitlines()[:2]
    assert all(line.startswith("# ") for line in header)
    assert comment_text(name) in header[0]


def test_the_header_names_the_frame_and_another_frame_warns(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("NO_COLOR", "1")
    world = _world(tmp_path / "map-world")
    (world / "p.nav").write_text("start at a\ngo to b\n", encoding="utf-8")
    text, err = _compile(world / "p.nav", tmp_path / "a.yaml", capsys)
    assert "# poses in the `map` frame; the RViz Nav2 panel reads every pose in `map`\n" in text
    assert "W520" not in err
    world = _world(tmp_path / "odom-world", frame="odom")
    (world / "p.nav").write_text("start at a\ngo to b\n", encoding="utf-8")
    text, err = _compile(world / "p.nav", tmp_path / "b.yaml", capsys)
    assert "poses in the `odom` frame; the RViz Nav2 panel reads every pose in `map`, so" in text
    assert "warning[W520]: the waypoints file is in the frame `odom`" in err
    assert f"{world / 'world.toml'}:4:9" in err  # at the frame's value
    assert main(["compile", str(world / "p.nav"), "-o", str(tmp_path / "c.json")]) == 0
    assert "W520" not in capsys.readouterr().err  # only the panel's file warns
