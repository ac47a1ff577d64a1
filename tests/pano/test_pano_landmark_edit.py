"""Editing the landmark file in place: comments, order and untouched entries survive."""

from __future__ import annotations

import pytest
from pano_rigs import LANDMARKS

from navlang.diagnostics import DiagnosticError
from navlang.world.landmark_edit import set_landmark

SIGN = {"keyframe": 7, "camera": 2, "bbox": [1, 2, 3, 4], "thumbnail": "thumbnails/sign.png"}


def test_add_appends_and_keeps_everything_else() -> None:
    out = set_landmark(LANDMARKS, "landmarks.yaml", "sign", SIGN, replace=False)
    # Every original line survives unchanged and in order.
    assert out.startswith(LANDMARKS)
    assert out.endswith(
        "  sign: {keyframe: 7, camera: 2, bbox: [1, 2, 3, 4], thumbnail: thumbnails/sign.png}\n"
    )


def test_add_block_style_with_the_files_indentation() -> None:
    text = "landmarks:\n    door:\n        keyframe: 3   # front\n"
    out = set_landmark(text, "l.yaml", "sign", SIGN, replace=False)
    assert out == (
        "landmarks:\n    door:\n        keyframe: 3   # front\n    sign:\n        keyframe: 7\n"
        "        camera: 2\n        bbox: [1, 2, 3, 4]\n        thumbnail: thumbnails/sign.png\n"
    )


def test_duplicate_is_refused_with_its_line() -> None:
    with pytest.raises(DiagnosticError) as caught:
        set_landmark(LANDMARKS, "landmarks.yaml", "door", SIGN, replace=False)
    (problem,) = caught.value.diagnostics
    assert problem.code == "E613" and problem.primary is not None
    assert problem.primary.span.line == 3 and "--replace" in (problem.help or "")


def test_replace_in_place_keeps_comments_and_position() -> None:
    entry = {"keyframe": 2, "camera": 1, "bbox": [4, 5, 6, 7], "thumbnail": "thumbnails/door.png"}
    out = set_landmark(LANDMARKS, "landmarks.yaml", "door", entry, replace=True)
    assert out == (
        "# landmarks of the test world\n"
        "landmarks:\n"
        "  door:          # the front door\n"
        "    keyframe: 2\n"
        "    camera: 1\n"
        "    bbox: [4, 5, 6, 7]\n"
        '    label: "Front door"\n'
        "    thumbnail: thumbnails/door.png\n"
        "  # the pillar comes next\n"
        "  pillar: {keyframe: 1, camera: 1, bbox: [5, 5, 20, 20]}\n"
    )


def test_replace_drops_keys_set_to_none_and_a_stale_node() -> None:
    text = (
        "landmarks:\n  gate:\n    keyframe: 1\n    node: 9\n    camera: 0\n    bbox: [1, 1, 2, 2]\n"
    )
    entry = {"keyframe": 4, "camera": None, "bbox": [0, 0, 9, 9]}
    out = set_landmark(text, "l.yaml", "gate", entry, replace=True)
    assert out == "landmarks:\n  gate:\n    keyframe: 4\n    bbox: [0, 0, 9, 9]\n"


def test_new_and_comment_only_files() -> None:
    assert set_landmark("", "l.yaml", "a b", {"keyframe": 1}, replace=False) == (
        "landmarks:\n  a b:\n    keyframe: 1\n"
    )
    out = set_landmark("# mine\n", "l.yaml", "x", {"keyframe": 1}, replace=False)
    assert out.startswith("# mine\n") and "x:\n    keyframe: 1" in out


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("landmarks: [\n", "not valid YAML"),
        ("landmarks:\n  a: {keyframe: 1}\n  a: {keyframe: 2}\n", "duplicate"),
        ("- a\n", "must be a mapping"),
        ("landmarks:\n  - door\n", "must map names"),
    ],
)
def test_uneditable_files(text: str, words: str) -> None:
    with pytest.raises(DiagnosticError) as caught:
        set_landmark(text, "l.yaml", "sign", SIGN, replace=False)
    (problem,) = caught.value.diagnostics
    assert problem.code == "E614" and words in problem.message
