"""The landmark file: entries, spans, round trip, duplicates and type errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from navlang.diagnostics import DiagnosticError
from navlang.world.landmarks import read_landmark_file, round_trip_yaml

GOOD = """# office landmarks
landmarks:
  door:          # the front door
    keyframe: 12
    label: front door
    camera: 1
    bbox: [10, 20.5, 30, 40]
  pillar: {node: 3, thumbnail: thumbnails/pillar.png}
  "exit sign":
    keyframe: 0
"""


def read(tmp_path: Path, text: str):
    path = tmp_path / "landmarks.yaml"
    path.write_text(text)
    return read_landmark_file(path)


def problems(tmp_path: Path, text: str) -> list[tuple[str, int | None, str]]:
    with pytest.raises(DiagnosticError) as caught:
        read(tmp_path, text)
    return [
        (d.code, d.primary.span.line if d.primary else None, d.message)
        for d in caught.value.diagnostics
    ]


def test_entries_in_file_order_with_spans(tmp_path: Path) -> None:
    lm = read(tmp_path, GOOD)
    assert lm.names == ["door", "pillar", "exit sign"]
    door = lm.entries["door"]
    assert (door.keyframe, door.node, door.label, door.camera) == (12, None, "front door", 1)
    assert door.bbox == (10.0, 20.5, 30.0, 40.0)
    assert (door.span.line, door.span.column, door.span.end_column) == (3, 3, 7)
    assert door.where("bbox").line == 7 and door.where("node") == door.span
    assert lm.entries["pillar"].node == 3 and lm.entries["pillar"].keyframe is None
    assert lm.spans["exit sign"].line == 9
    assert lm.display == (tmp_path / "landmarks.yaml").as_posix()


def test_round_trip_keeps_comments_and_order(tmp_path: Path) -> None:
    import io

    lm = read(tmp_path, GOOD)
    out = io.StringIO()
    round_trip_yaml().dump(lm.document, out)
    assert out.getvalue() == GOOD


def test_duplicate_names_name_both_lines(tmp_path: Path) -> None:
    text = "landmarks:\n  door:\n    keyframe: 1\n  sign: {keyframe: 2}\n  door:\n    keyframe: 3\n"
    with pytest.raises(DiagnosticError) as caught:
        read(tmp_path, text)
    [d] = caught.value.diagnostics
    assert d.code == "E331" and d.message == "landmark `door` is defined twice"
    assert d.primary.span.line == 5 and d.secondary[0].span.line == 2


def test_duplicate_key_inside_an_entry(tmp_path: Path) -> None:
    text = "landmarks:\n  door:\n    keyframe: 1\n    keyframe: 2\n"
    assert problems(tmp_path, text) == [
        ("E331", 4, "key `keyframe` appears twice in `landmarks.door`")
    ]


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ("keyframe: twelve", "`keyframe` of landmark `door` must be a whole number"),
        ("keyframe: 1.5", "`keyframe` of landmark `door` must be a whole number"),
        ("keyframe: true", "`keyframe` of landmark `door` must be a whole number"),
        ("node: [1]", "`node` of landmark `door` must be a whole number"),
        ("label: 3", "`label` of landmark `door` must be text"),
        ("camera: -1", "`camera` of landmark `door` must be at least 0"),
        ("camera: 99999999999999999999", "`camera` of landmark `door` is too large for an id"),
        ("bbox: [1, 2, 3]", "`bbox` of landmark `door` must be `[x, y, w, h]` (4 numbers)"),
        ("bbox: [1, 2, 0, 3]", "`bbox` of landmark `door` must have positive width and height"),
        ("bbox: [1, 2, .nan, 3]", "`bbox` of landmark `door` must hold finite numbers"),
        ("thumbnail: {}", "`thumbnail` of landmark `door` must be text"),
    ],
)
def test_wrong_types(tmp_path: Path, entry: str, message: str) -> None:
    text = f"landmarks:\n  door:\n    node: 0\n    {entry}\n"
    if entry.startswith("node"):
        text = f"landmarks:\n  door:\n    keyframe: 0\n    {entry}\n"
    assert problems(tmp_path, text) == [("E332", 4, message)]


def test_structure_errors(tmp_path: Path) -> None:
    assert problems(tmp_path, "") == [("E332", None, "landmark file is empty")]
    assert problems(tmp_path, "- a\n") == [
        ("E332", 1, "landmark file must be a mapping with a `landmarks:` key")
    ]
    assert problems(tmp_path, "landmark:\n  a: {node: 1}\n") == [
        ("E332", 1, "landmark file has no `landmarks:` mapping"),
        ("E333", 1, "unknown top-level key `landmark` in the landmark file"),
    ]
    assert problems(tmp_path, "landmarks: [a, b]\n") == [
        ("E332", 1, "`landmarks` must map names to entries")
    ]
    assert problems(tmp_path, "landmarks:\n  a: 5\n  b:\n  12: {node: 1}\n") == [
        ("E332", 2, "landmark `a` must be a mapping of keys such as `keyframe`"),
        ("E332", 3, "landmark `b` must be a mapping of keys such as `keyframe`"),
        ("E332", 4, "landmark name `12` must be text"),
    ]
    assert read(tmp_path, "landmarks:\n").entries == {}


def test_unknown_key_and_missing_keyframe(tmp_path: Path) -> None:
    text = "landmarks:\n  door:\n    kefyrame: 2\n"
    with pytest.raises(DiagnosticError) as caught:
        read(tmp_path, text)
    found = [(d.code, d.primary.span.line, d.help) for d in caught.value.diagnostics]
    assert found == [
        ("E334", 2, "add `keyframe: ID` (a pose-graph vertex id) or `node: ID`"),
        ("E333", 3, "did you mean `keyframe`?"),
    ]


def test_yaml_syntax_error(tmp_path: Path) -> None:
    [(code, line, message)] = problems(tmp_path, "landmarks:\n  a: [1, 2\n  b: 3\n")
    assert code == "E330" and line == 3 and message.startswith("landmark file is not valid YAML")
    [(code, _, _)] = problems(tmp_path, "landmarks:\n\tdoor: {node: 1}\n")
    assert code == "E330"


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(DiagnosticError) as caught:
        read_landmark_file(tmp_path / "nope.yaml")
    assert caught.value.diagnostics[0].code == "E300"
