"""`world.toml`'s `[robot]` and `[actions.NAME]`, and `navlang check` of `do` against them."""

from __future__ import annotations

from pathlib import Path

import pytest

from navlang.cli import main
from navlang.diagnostics import DiagnosticError
from navlang.world.config import load_config

BASE = '[world]\nposegraph = "pg.g2o"\nlandmarks = "lm.yaml"\n'


def _world(tmp_path: Path, extra: str) -> Path:
    (tmp_path / "pg.g2o").write_text("VERTEX_SE2 0 0 0 0\n")
    (tmp_path / "lm.yaml").write_text("landmarks:\n  door:\n    node: 0\n")
    path = tmp_path / "world.toml"
    path.write_text(BASE + extra, encoding="utf-8")
    return path


def test_robot_and_actions_are_read(tmp_path: Path) -> None:
    config = load_config(
        _world(
            tmp_path,
            '[robot]\nspeed = 1.2\n\n[actions.photo]\nduration = 3\nrmf_category = "snap"\n'
            '\n[actions."caf\\u00e9"]\nduration = 0.5\ndescription = "coffee"\n',
        )
    )
    assert config.robot.speed == 1.2 and config.robot.turn_rate == 90.0
    assert [(a.name, a.duration, a.rmf_category) for a in config.actions] == [
        ("photo", 3.0, "snap"),
        ("café", 0.5, None),
    ]
    photo = config.action("photo")
    assert photo is not None and photo.span is not None and photo.span.line == 7
    # Compared after NFC normalisation: a decomposed spelling finds the action too.
    assert config.action("café") is not None
    assert load_config(_world(tmp_path, "")).robot.speed == 0.5


@pytest.mark.parametrize(
    ("extra", "code", "words"),
    [
        ("[robot]\nspeed = 0\n", "E303", "`robot.speed` must be positive"),
        ("[robot]\nturn_rate = -5\n", "E303", "`robot.turn_rate` must be positive"),
        ("[robot]\nsped = 1\n", "E302", "unknown key `sped` in `[robot]`"),
        ("[actions.photo]\ndescription = 'x'\n", "E360", "action `photo` has no `duration`"),
        ("[actions.photo]\nduration = -1\n", "E303", "`actions.photo.duration` must not be"),
        ("[actions.photo]\nduration = 1\nlength = 2\n", "E302", "unknown key `length`"),
        ("[actions]\nphoto = 3\n", "E303", "action `photo` must be a table"),
        (
            '[actions."caf\\u00e9"]\nduration = 1\n[actions."cafe\\u0301"]\nduration = 2\n',
            "E361",
            "declared twice",
        ),
    ],
)
def test_bad_robot_and_action_tables(tmp_path: Path, extra: str, code: str, words: str) -> None:
    with pytest.raises(DiagnosticError) as caught:
        load_config(_world(tmp_path, extra))
    found = caught.value.diagnostics
    assert found[0].code == code and words in found[0].message, found[0].message
    assert found[0].primary is not None  # every one points at its line in world.toml


def test_check_knows_the_actions_of_the_world(tmp_path: Path, capsys, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.setenv("NO_COLOR", "1")
    _world(tmp_path, "[actions.photo]\nduration = 3\n")
    program = tmp_path / "p.nav"
    program.write_text("start at door\ndo photo\ndo foto\n")
    assert main(["check", str(program)]) == 1
    err = capsys.readouterr().err
    assert "error[E210]: unknown action `foto`" in err and "did you mean `photo`?" in err
    assert "`photo` is declared here" in err and err.count("E210") == 1
    program.write_text("start at door\ndo photo\n")
    assert main(["check", str(program)]) == 0
    # Without a world (only a landmark file) action names are not checked.
    program.write_text("start at door\ndo anything\n")
    assert main(["check", str(program), "--landmarks", str(tmp_path / "lm.yaml")]) == 0
