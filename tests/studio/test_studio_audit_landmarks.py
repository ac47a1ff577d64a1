"""Comments of the landmark file through the studio's landmark edits. Adding a landmark is the
code behind `navlang landmark add` (navlang/pano/declare.py), renaming and deleting that of
navlang/world/landmark_edit.py: the studio only calls them, so what is marked xfail here is
to be fixed there (the studio's audit found it; see its report)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.studio.studio_fixtures import office_copy, serving

POSTER = {"name": "poster", "keyframe": 12, "box": [0.084, 0.35, 0.157, 0.468]}


def _world(tmp_path: Path, edit: str, tail: str = "") -> Path:
    world = office_copy(tmp_path)
    landmarks = world / "landmarks.yaml"
    text = landmarks.read_text(encoding="utf-8")
    assert "  pillar:\n" in text
    text = text.replace("  pillar:\n", edit) + tail
    landmarks.write_text(text, encoding="utf-8")
    return world


def test_a_landmark_added_in_the_studio_is_written_as_landmark_add_writes_it(
    tmp_path: Path,
) -> None:
    """The same bytes as the command line's: one code path behind both faces."""
    from navlang.cli import main

    edit = "  # the big pillar in the middle\n  pillar:   # measured by hand\n"
    by_studio = _world(tmp_path / "a", edit, "\n# the end of the landmarks\n")
    by_cli = _world(tmp_path / "b", edit, "\n# the end of the landmarks\n")
    with serving(by_studio, "mcs1.nav") as c:
        status, reply = c.json("POST", "/api/landmarks", {**POSTER, "label": "yellow poster"})
        assert status == 200, reply
    box = "0.084,0.35,0.157,0.468"  # POSTER's
    command = ["landmark", "add", "poster", "--keyframe", "12", "--pano-box", box]
    assert main([*command, "--label", "yellow poster", "--world", str(by_cli)]) == 0
    studio_text = (by_studio / "landmarks.yaml").read_text(encoding="utf-8")
    assert studio_text == (by_cli / "landmarks.yaml").read_text(encoding="utf-8")
    assert "  # the big pillar in the middle\n  pillar:   # measured by hand\n" in studio_text
    assert studio_text.endswith("\n# the end of the landmarks\n")
    thumbnail = by_studio / "thumbnails" / "poster.png"
    assert thumbnail.read_bytes() == (by_cli / "thumbnails" / "poster.png").read_bytes()


def test_renaming_keeps_the_comment_above_the_entry(tmp_path: Path) -> None:
    world = _world(tmp_path, "  # the big pillar in the middle\n  pillar:   # measured by hand\n")
    with serving(world, "mcs1.nav") as c:
        status, reply = c.json(
            "POST", "/api/landmarks/rename", {"name": "pillar", "new_name": "column"}
        )
        assert status == 200, reply
    text = (world / "landmarks.yaml").read_text(encoding="utf-8")
    assert "  # the big pillar in the middle\n  column:   # measured by hand\n" in text


@pytest.mark.xfail(
    strict=True,
    reason="landmark_edit.remove_landmark: ruamel keeps the file's closing comment on the last "
    "entry's last scalar, so it goes with that entry",
)
def test_deleting_the_last_entry_keeps_the_files_closing_comment(tmp_path: Path) -> None:
    world = _world(tmp_path, "  pillar:\n", "  lobby:\n    node: 3\n# the end of the landmarks\n")
    with serving(world, "mcs1.nav") as c:
        status, reply = c.json("POST", "/api/landmarks/delete", {"name": "lobby"})
        assert status == 200, reply
    text = (world / "landmarks.yaml").read_text(encoding="utf-8")
    assert "lobby" not in text and text.endswith("# the end of the landmarks\n")


@pytest.mark.xfail(
    strict=True,
    reason="landmark_edit.set_landmark appends after the closing comment that ruamel keeps on "
    "the last entry, so the comment ends up above the new entry",
)
def test_a_new_entry_goes_before_the_files_closing_comment(tmp_path: Path) -> None:
    world = _world(tmp_path, "  pillar:\n", "  lobby:\n    node: 3\n# the end of the landmarks\n")
    with serving(world, "mcs1.nav") as c:
        status, reply = c.json("POST", "/api/landmarks", POSTER)
        assert status == 200, reply
    text = (world / "landmarks.yaml").read_text(encoding="utf-8")
    assert text.endswith("    thumbnail: thumbnails/poster.png\n# the end of the landmarks\n")
