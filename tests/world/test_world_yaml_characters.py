"""A character YAML refuses (a control character) in any world YAML file is reported at its line
and column with the reader's code, never as an internal error: ruamel raises it as a
`ReaderError` with an offset, not the marked error the readers otherwise get."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from navlang.diagnostics import Diagnostic, DiagnosticError
from navlang.world.landmark_edit import set_landmark
from navlang.world.landmarks import parse_landmark_file
from navlang.world.occupancy import load_map
from navlang.world.rig import parse_rig
from navlang.world.yaml_bounds import yaml_problem


def _landmarks(text: str, folder: Path) -> None:
    parse_landmark_file(folder / "landmarks.yaml", "landmarks.yaml", text)


def _map(text: str, folder: Path) -> None:
    (folder / "map.yaml").write_text(text, encoding="utf-8")
    load_map(folder / "map.yaml")


def _rig(text: str, folder: Path) -> None:
    parse_rig(text, "rig.yaml", folder / "rig.yaml")


def _edit(text: str, folder: Path) -> None:
    set_landmark(text, "landmarks.yaml", "door", {"node": 3}, replace=False)


READERS: dict[str, tuple[Callable[[str, Path], None], str, str]] = {
    "landmarks": (_landmarks, "E330", "landmarks:\n  a:\n    node: 1\n  b:\n    note: x\x02y\n"),
    "map": (_map, "E320", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: x\x02y\n"),
    "rig": (_rig, "E601", "cameras:\n  - name: c\n    width: 4\n    height: x\x7fy\n"),
    "landmark edit": (_edit, "E614", "landmarks:\n  a:\n    node: 1\n  b:\n    note: x\x02y\n"),
}


@pytest.mark.parametrize("kind", sorted(READERS))
def test_a_control_character_is_an_error_at_its_line(kind: str, tmp_path: Path) -> None:
    read, code, text = READERS[kind]
    with pytest.raises(DiagnosticError) as caught:
        read(text, tmp_path)
    found: Diagnostic = caught.value.diagnostics[0]
    assert found.code == code
    assert "is not allowed in YAML" in found.message and "U+00" in found.message
    assert found.primary is not None
    assert found.primary.span.line == 1 + text.count("\n", 0, text.index("y\n"))


def test_the_position_is_the_characters_line_and_column() -> None:
    from ruamel.yaml import YAML
    from ruamel.yaml.error import YAMLError

    text = "a: 1\nb: [2,\n  x\x1by]\n"
    with pytest.raises(YAMLError) as caught:
        YAML(typ="rt").load(text)
    found = yaml_problem(caught.value, text)
    assert (found.line, found.column) == (2, 3)
    assert found.problem == "character U+001B is not allowed in YAML"


MERGED = {
    "landmarks": "base: &b\n  note: x\nlandmarks:\n  a:\n    <<: *b\n    node: 1\n",
    "map": "base: &b\n  image: m.pgm\n<<: *b\nresolution: 0.05\norigin: [0, 0, 0]\n",
    "rig": "base: &b\n  width: 4\ncameras:\n  - name: c\n    <<: *b\n    height: 3\n",
    "landmark edit": "base: &b\n  note: x\nlandmarks:\n  a:\n    <<: *b\n    node: 1\n",
}


@pytest.mark.parametrize("kind", sorted(READERS))
def test_a_merge_key_is_an_error_at_its_line(kind: str, tmp_path: Path) -> None:
    # Merged keys have no line of their own: reading on would crash where a message or an
    # edit needs the key's place (it did, for the landmark file).
    read, code, _ = READERS[kind]
    text = MERGED[kind]
    with pytest.raises(DiagnosticError) as caught:
        read(text, tmp_path)
    found: Diagnostic = caught.value.diagnostics[0]
    assert found.code == code and "merge key" in found.message
    assert found.primary is not None
    assert found.primary.span.line == 1 + text.count("\n", 0, text.index("<<"))
