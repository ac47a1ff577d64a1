"""world.toml: discovery, defaults, every key check with its line."""

from __future__ import annotations

from pathlib import Path

import pytest

from navlang.diagnostics import DiagnosticError
from navlang.world.config import load_config
from navlang.world.discover import find_world


def write(folder: Path, text: str, files: tuple[str, ...] = ("pg.g2o",)) -> Path:
    for name in files:
        (folder / name).write_text("VERTEX_SE2 0 0 0 0\n")
    path = folder / "world.toml"
    path.write_text(text)
    return path


def problems(path: Path) -> list[tuple[str, int | None, str]]:
    with pytest.raises(DiagnosticError) as caught:
        load_config(path)
    return [
        (d.code, d.primary.span.line if d.primary else None, d.message)
        for d in caught.value.diagnostics
    ]


def test_defaults_and_paths_relative_to_the_file(tmp_path: Path) -> None:
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "m.yaml").write_text("")
    path = write(tmp_path, '[world]\nposegraph = "pg.g2o"\nmap = "maps/m.yaml"\n')
    config = load_config(path)
    assert config.posegraph == tmp_path / "pg.g2o"
    assert config.map == tmp_path / "maps" / "m.yaml"
    assert config.landmarks is None and config.up == "z" and config.frame == "map"
    assert config.roadmap.k == 5 and config.roadmap.radius == 1.5
    assert config.turns.min_angle == 30.0
    assert config.map_from_world[3] == (0.0, 0.0, 0.0, 1.0)


def test_all_keys(tmp_path: Path) -> None:
    (tmp_path / "kf").mkdir()
    path = write(
        tmp_path,
        """[world]
posegraph = "pg.g2o"
posegraph_format = "g2o"
landmarks = "lm.yaml"
rig = "rig.yaml"
keyframes = "kf"
up = "-y"
map_from_world = [[1, 0, 0, 1], [0, 0, 1, 2],
                  [0, -1, 0, 3], [0, 0, 0, 1]]
frame = "odom"
[roadmap]
k = 3
radius = 2
collision_check = false
robot_radius = 0.2
unknown_is_obstacle = true
[turns]
min_angle = 10
max_angle = 170.5
""",
        files=("pg.g2o", "lm.yaml", "rig.yaml"),
    )
    config = load_config(path)
    assert config.posegraph_format == "g2o" and config.up == "-y" and config.frame == "odom"
    assert config.map_from_world[1] == (0.0, 0.0, 1.0, 2.0)
    assert config.keyframes == tmp_path / "kf"
    assert config.roadmap.k == 3 and config.roadmap.radius == 2.0
    assert config.roadmap.collision_check is False and config.roadmap.unknown_is_obstacle
    assert isinstance(config.roadmap.radius, float)
    assert config.turns.max_angle == 170.5


def test_unknown_keys_have_did_you_mean(tmp_path: Path) -> None:
    path = write(
        tmp_path, '[world]\nposegraph = "pg.g2o"\nlandmark = "x"\n[roadmap]\nradious = 2\n[turn]\n'
    )
    with pytest.raises(DiagnosticError) as caught:
        load_config(path)
    found = {(d.code, d.primary.span.line, d.help) for d in caught.value.diagnostics if d.primary}
    assert found == {
        ("E302", 3, "did you mean `landmarks`?"),
        ("E302", 5, "did you mean `radius` or `robot_radius`?"),
        ("E302", 6, "did you mean `turns`?"),
    }


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ('up = "q"', '`world.up` must be one of "z", "-z", "y", "-y", "x", "-x"'),
        ("frame = 3", "`world.frame` must be a string"),
        ('posegraph_format = "ply"', "`world.posegraph_format` must be one of"),
        ("map_from_world = [[1, 0], [0, 1]]", "`world.map_from_world` must be a 4x4 matrix"),
        (
            "map_from_world = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]",
            "`world.map_from_world` must have last row [0, 0, 0, 1]",
        ),
        ("keyframes_are_panoramas = 1", "`world.keyframes_are_panoramas` must be `true`"),
    ],
)
def test_world_value_errors(tmp_path: Path, line: str, message: str) -> None:
    path = write(tmp_path, f'[world]\nposegraph = "pg.g2o"\n{line}\n')
    [(code, at, text)] = problems(path)
    assert (code, at) == ("E303", 3) and text.startswith(message)


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ('k = "five"', "`roadmap.k` must be a whole number"),
        ("k = 0", "`roadmap.k` must be at least 1"),
        ("k = 2.5", "`roadmap.k` must be a whole number"),
        ("radius = -1", "`roadmap.radius` must be positive"),
        ("radius = nan", "`roadmap.radius` must be a number"),
        ("robot_radius = -0.1", "`roadmap.robot_radius` must not be negative"),
        ("collision_check = 1", "`roadmap.collision_check` must be `true` or `false`"),
    ],
)
def test_roadmap_value_errors(tmp_path: Path, line: str, message: str) -> None:
    path = write(tmp_path, f'[world]\nposegraph = "pg.g2o"\n[roadmap]\n{line}  # note\n')
    [(code, at, text)] = problems(path)
    assert (code, at, text) == ("E303", 4, message)


def test_turn_angles(tmp_path: Path) -> None:
    path = write(
        tmp_path, '[world]\nposegraph = "pg.g2o"\n[turns]\nmin_angle = 90\nmax_angle = 200\n'
    )
    assert problems(path) == [
        ("E303", 5, "`turns.max_angle` must be between 0 and 180 degrees"),
    ]
    path = write(
        tmp_path, '[world]\nposegraph = "pg.g2o"\n[turns]\nmin_angle = 90\nmax_angle = 80\n'
    )
    assert problems(path) == [
        ("E303", 4, "`turns.min_angle` (90) must be below `turns.max_angle` (80)"),
    ]


def test_missing_posegraph_and_missing_files(tmp_path: Path) -> None:
    path = write(tmp_path, '[world]\nmap = "nope.yaml"\nkeyframes = "kf"\n', files=())
    assert problems(path) == [
        ("E304", 1, "`world.toml` has no `posegraph`"),
        ("E305", 2, "file `nope.yaml` named by `world.map` does not exist"),
        ("E305", 3, "folder `kf` named by `world.keyframes` does not exist"),
    ]
    path = write(tmp_path, "", files=())
    assert problems(path) == [(("E304", None, "`world.toml` has no `posegraph`"))]


def test_syntax_error_has_a_position(tmp_path: Path) -> None:
    path = write(tmp_path, "[world]\nposegraph = pg.g2o\n")
    [(code, at, text)] = problems(path)
    assert (code, at) == ("E301", 2) and text.startswith("`world.toml` is not valid TOML: ")


def test_unreadable(tmp_path: Path) -> None:
    assert problems(tmp_path / "world.toml") == [
        ("E300", None, f"file `{(tmp_path / 'world.toml').as_posix()}` does not exist")
    ]
    (tmp_path / "world.toml").write_bytes(b"[world]\n\xff\n")
    [(code, _, text)] = problems(tmp_path / "world.toml")
    assert code == "E300" and text.endswith("is not UTF-8 text (bad byte on line 2)")


def test_find_world(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "a" / "b").mkdir(parents=True)
    (tmp_path / "a" / "world.toml").write_text("")
    (tmp_path / "a" / "b" / "p.nav").write_text("")
    assert find_world(tmp_path / "a" / "b" / "p.nav") == tmp_path / "a" / "world.toml"
    assert find_world(tmp_path / "a" / "b") == tmp_path / "a" / "world.toml"
    assert find_world(tmp_path) is None or find_world(tmp_path) != tmp_path / "a" / "world.toml"
    monkeypatch.chdir(tmp_path / "a" / "b")
    assert find_world(Path("p.nav")) == Path("../world.toml")
    monkeypatch.chdir(tmp_path)
    assert find_world(Path("a/b/p.nav")) == Path("a/world.toml")


def test_config_does_not_import_numpy() -> None:
    import subprocess
    import sys

    code = (
        "import sys, navlang.world.config, navlang.world.landmarks;"
        "print(sorted(m for m in ('numpy', 'cv2', 'scipy') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
