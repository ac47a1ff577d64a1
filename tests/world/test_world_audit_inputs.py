"""Audit of world loading through the command line: inputs real tools write that navlang misread.

Each case runs `navlang roadmap` (or `navlang compile`) on a small world in a temporary folder
and checks the result or the diagnostic: its code, file and line, the exit code, and that
nothing else reached stderr.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from navlang.cli import main
from navlang.world.occupancy import load_map

EDGE = "EDGE_SE2 {} {} 1 0 0 1 0 0 1 0 1\n"


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("NO_COLOR", "1")
    return tmp_path


def world(folder: Path, posegraph: str = "pg.g2o", extra: str = "") -> None:
    (folder / "world.toml").write_text(
        f'[world]\nposegraph = "{posegraph}"\n{extra}', encoding="utf-8"
    )


def roadmap_json(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, dict, str]:
    """`navlang roadmap --format json` with JSON diagnostics: (exit code, report, stderr)."""
    code = main(["roadmap", "--format", "json", *args])
    captured = capsys.readouterr()
    return code, json.loads(captured.out) if code == 0 else {}, captured.err


def diagnostics(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, list[dict], str]:
    code = main(["roadmap", "--error-format", "json", *args])
    captured = capsys.readouterr()
    return code, json.loads(captured.out)["diagnostics"], captured.err


def where(found: dict) -> tuple[str, str, int | None]:
    primary = found.get("primary") or {}
    return found["code"], found["file"], primary.get("line")


# --- a byte-order mark at the start of a text pose graph ------------------------------------

BOM = b"\xef\xbb\xbf"


@pytest.mark.parametrize(
    ("name", "text"),
    [
        ("pg.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n" + EDGE.format(0, 1)),
        ("pg.tum", "# t x y z qx qy qz qw\r\n1.0 0 0 0 0 0 0 1\r\n2.0 1 0 0 0 0 0 1\r\n"),
        ("pg.kitti", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n"),
    ],
)
def test_a_byte_order_mark_is_not_part_of_the_first_line(
    folder: Path, capsys: pytest.CaptureFixture[str], name: str, text: str
) -> None:
    # Windows editors (Notepad, Excel's "CSV UTF-8") start a saved file with U+FEFF. The other
    # world files (TOML, YAML, JSON) skip it; the text pose graphs took it for part of the
    # first line: g2o skipped its first vertex as an unknown tag, TUM and KITTI refused it.
    (folder / name).write_bytes(BOM + text.encode())
    world(folder, name)
    code, report, err = roadmap_json(capsys)
    assert (code, err) == (0, "")
    assert (report["nodes"], report["edges_by_kind"]["pose-graph"]) == (2, 1)


def test_a_byte_order_mark_keeps_lines_and_columns(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (folder / "pg.g2o").write_bytes(BOM + b"VERTEX_SE2 0 0 x 0\n")
    world(folder)
    code, found, _ = diagnostics(capsys)
    assert code == 1
    [problem] = found
    assert where(problem) == ("E312", "pg.g2o", 1)
    assert problem["primary"]["column"] == 16  # `x`, counted without the invisible mark


# --- ids past what float64 holds exactly ------------------------------------------------------


def test_an_id_just_past_2_to_the_53_is_refused_not_rounded(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # 2^53 + 1 reads as the float 2^53: it was taken silently as vertex 9007199254740992.
    (folder / "pg.g2o").write_text(
        "VERTEX_SE2 9007199254740993 0 0 0\nVERTEX_SE2 1 1 0 0\n", encoding="utf-8"
    )
    world(folder)
    code, found, _ = diagnostics(capsys)
    assert code == 1
    assert [where(d) for d in found] == [("E312", "pg.g2o", 1)]
    assert "2^53" in found[0]["message"]


def test_the_largest_exact_id_is_read(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    big = 2**53 - 1
    (folder / "pg.g2o").write_text(
        f"VERTEX_SE2 {big} 0 0 0\nVERTEX_SE2 {-big} 1 0 0\n" + EDGE.format(big, -big),
        encoding="utf-8",
    )
    world(folder)
    assert main(["roadmap", "--export", "r.dot"]) == 0
    dot = (folder / "r.dot").read_text(encoding="utf-8")
    assert f"  {big} -- {-big} " in dot or f"  {-big} -- {big} " in dot


# --- PGM images whose white is not 255 ---------------------------------------------------------


def pnm_map(folder: Path, image: bytes, name: str = "m.pgm", extra: str = "") -> Path:
    (folder / name).write_bytes(image)
    path = folder / "map.yaml"
    path.write_text(f"image: {name}\nresolution: 1.0\norigin: [0, 0, 0]\n{extra}")
    return path


# Shades 0, 0.4, 0.5 and 1 of white: occupied, unknown, unknown, free (values at a threshold
# are left out: GraphicsMagick rounds samples to its own quantum first).
EXPECTED_ROW = [100, -1, -1, 0]


@pytest.mark.parametrize(
    "image",
    [
        b"P5\n4 1\n100\n" + bytes([0, 40, 50, 100]),
        b"P2\n# plain\n4 1\n100\n0 40\n50 100\n",
        b"P5 4 1 1000\n" + np.array([0, 400, 500, 1000], ">u2").tobytes(),
        b"P2\n4 1\n1000\n0 400 500 1000\n",
        b"P5\n4 1\n255\n" + bytes([0, 153, 127, 255]),  # 255: the common case, as before
    ],
    ids=["P5-100", "P2-100", "P5-1000", "P2-1000", "P5-255"],
)
def test_pgm_values_are_scaled_by_the_files_own_maxval(folder: Path, image: bytes) -> None:
    # map_server (SDL_image) and Nav2 (GraphicsMagick) read a PGM's shade as value / maxval.
    # OpenCV returns a binary file's stored values as they are, so white in a maxval-100 map
    # was read as 100/255: every free cell came out unknown.
    assert load_map(pnm_map(folder, image)).grid.tolist() == [EXPECTED_ROW]


def test_ppm_colour_values_are_scaled_by_maxval(folder: Path) -> None:
    image = b"P6\n2 1\n100\n" + bytes([0, 0, 0, 100, 100, 100])
    assert load_map(pnm_map(folder, image, "m.ppm")).grid.tolist() == [[100, 0]]


def test_pgm_scale_and_raw_modes_use_maxval(folder: Path) -> None:
    image = b"P5\n3 1\n100\n" + bytes([0, 50, 100])
    scale = "mode: scale\noccupied_thresh: 1.0\nfree_thresh: 0.0\n"
    assert load_map(pnm_map(folder, image, extra=scale)).grid.tolist() == [[100, 50, 0]]
    # raw: round(255 * shade), as Nav2 computes it: 0, 128 (-1, over 100), 255 (-1)
    assert load_map(pnm_map(folder, image, extra="mode: raw\n")).grid.tolist() == [[0, -1, -1]]


def test_a_pgm_value_above_maxval_counts_as_white(folder: Path) -> None:
    image = b"P5\n2 1\n100\n" + bytes([0, 200])
    assert load_map(pnm_map(folder, image)).grid.tolist() == [[100, 0]]


@pytest.mark.parametrize(
    "image",
    [
        b"P5\n2 1\n0\n\x00\x00",
        b"P5\n2 1\n255\n\x00",
        b"P5\n2 1\n70000\n" + bytes(8),
        b"P2\n1 1\n255\n  \n",
        b"P2\n2 1\n255\n0 x\n",
    ],
    ids=["maxval-0", "short", "maxval-too-big", "plain-no-value", "plain-word"],
)
def test_a_broken_pgm_is_e323(
    folder: Path, capsys: pytest.CaptureFixture[str], image: bytes
) -> None:
    pnm_map(folder, image)
    (folder / "pg.g2o").write_text("VERTEX_SE2 0 0.5 0.5 0\n", encoding="utf-8")
    world(folder, extra='map = "map.yaml"\n')
    code, found, err = diagnostics(capsys)
    assert (code, err) == (1, "")
    assert [where(d) for d in found] == [("E323", "map.yaml", 1)]


# --- spans of values in flow mappings ---------------------------------------------------------


def test_a_value_in_a_flow_mapping_is_underlined_alone(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (folder / "pg.g2o").write_text("VERTEX_SE2 0 0 0 0\n", encoding="utf-8")
    (folder / "lm.yaml").write_text(
        "landmarks:\n  b: {keyframe: 9, label: x}\n  c: {keyframe: [1], label: x}\n"
        "  d:\n    keyframe: 9   # block style: the value, without the comment\n"
        "  e: {node: 9}\n",
        encoding="utf-8",
    )
    world(folder, extra='landmarks = "lm.yaml"\n')
    code, found, _ = diagnostics(capsys)
    assert code == 1
    spans = [
        (d["code"], d["primary"]["line"], d["primary"]["column"], d["primary"]["end_column"])
        for d in found
    ]
    assert spans == [("E332", 3, 17, 20)]  # `[1]`, not `[1], label: x}`
    (folder / "lm.yaml").write_text(
        "landmarks:\n  b: {keyframe: 9, label: x}\n  d:\n    keyframe: 9   # block\n"
        "  e: {node: 9}\n",
        encoding="utf-8",
    )
    code, found, _ = diagnostics(capsys)
    spans = [
        (d["code"], d["primary"]["line"], d["primary"]["column"], d["primary"]["end_column"])
        for d in found
    ]
    assert spans == [("E335", 2, 17, 18), ("E335", 4, 15, 16), ("E335", 5, 13, 14)]


# --- a map YAML number written in quotes -----------------------------------------------------


def test_a_quoted_number_in_the_map_yaml_is_called_text(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # "must be a number from 0 to 1, found `0.2`" contradicted itself.
    pnm_map(folder, b"P5\n1 1\n255\n\xfe", extra='free_thresh: "0.2"\n')
    (folder / "pg.g2o").write_text("VERTEX_SE2 0 0.5 0.5 0\n", encoding="utf-8")
    world(folder, extra='map = "map.yaml"\n')
    code, found, _ = diagnostics(capsys)
    assert code == 1
    [problem] = found
    assert where(problem) == ("E322", "map.yaml", 4)
    assert problem["primary"]["message"] == 'found the text "0.2"'


# --- an origin with a yaw --------------------------------------------------------------------


def test_an_origin_yaw_is_honoured_with_a_warning(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # map_server puts the yaw into the OccupancyGrid's origin and RViz draws the map turned,
    # but Nav2's costmap and AMCL ignore it (navigation2#1511): the map navlang checks the
    # roadmap against is then not the map the robot plans on.
    (folder / "m.pgm").write_bytes(b"P5\n2 2\n255\n" + bytes([254] * 4))
    (folder / "map.yaml").write_text("image: m.pgm\nresolution: 1.0\norigin: [0, 0, 0.3]\n")
    (folder / "pg.g2o").write_text("VERTEX_SE2 0 0.5 0.5 0\n", encoding="utf-8")
    world(folder, extra='map = "map.yaml"\n')
    code, found, _ = diagnostics(capsys)
    assert code == 0
    [warned] = found
    assert where(warned) == ("W321", "map.yaml", 3)
    assert "Nav2" in warned["message"]
    (folder / "map.yaml").write_text("image: m.pgm\nresolution: 1.0\norigin: [0, 0, 0.0]\n")
    assert load_map(folder / "map.yaml").warnings == ()


# --- a key written twice inside a JSON keypose --------------------------------------------------


@pytest.mark.parametrize(
    ("text", "line", "key"),
    [
        ('{"keyposes": [\n {"id": 0, "position": [0, 0],\n  "position": [5, 5]}]}', 3, "position"),
        (
            '{"keyposes": [{"id": 0, "position": [0, 0]},\n'
            ' {"id": 1, "id": 2, "position": [1, 0]}]}',
            2,
            "id",
        ),
        ('{"keyposes": [{"id": 0, "position": [0, 0]}],\n "keyposes": []}', 2, "keyposes"),
    ],
    ids=["position", "id", "top-level"],
)
def test_a_json_key_written_twice_is_an_error_everywhere(
    folder: Path, capsys: pytest.CaptureFixture[str], text: str, line: int, key: str
) -> None:
    # JSON readers keep the last of two equal keys silently: a keypose placed twice took the
    # second position, one with two ids the second id (then reported as a duplicate keypose).
    # Only a repeated top-level key was an error.
    (folder / "pg.json").write_text(text, encoding="utf-8")
    world(folder, "pg.json")
    code, found, _ = diagnostics(capsys)
    assert code == 1
    [problem] = found
    assert where(problem) == ("E317", "pg.json", line)
    assert problem["message"].startswith(f"key `{key}` appears twice")
    assert problem["secondary"][0]["message"] == "first here"


# --- a rotation written with rounded entries --------------------------------------------------


def test_a_rotation_with_rounded_entries_is_told_apart_from_a_scaling(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # cos 30° written 0.866 is off a rotation by 1e-4: "remove any scaling, shear or mirroring"
    # sent the user looking for a scaling that is not there.
    (folder / "m.pgm").write_bytes(b"P5\n1 1\n255\n\xfe")
    (folder / "map.yaml").write_text("image: m.pgm\nresolution: 1.0\norigin: [0, 0, 0]\n")
    (folder / "pg.g2o").write_text("VERTEX_SE2 0 0.5 0.5 0\n", encoding="utf-8")
    rotation = "[[0.866, -0.5, 0, 0], [0.5, 0.866, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"
    world(folder, extra=f'map = "map.yaml"\nmap_from_world = {rotation}\n')
    code, found, _ = diagnostics(capsys)
    assert code == 1
    [problem] = found
    assert where(problem) == ("E340", "world.toml", 4)
    assert "decimals" in problem["help"] and "0.8660254" in problem["help"]
