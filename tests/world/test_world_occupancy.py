"""Occupancy maps: map_server value semantics per mode, grid orientation, transforms, errors."""

from __future__ import annotations

import math
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from navlang.diagnostics import DiagnosticError
from navlang.world.occupancy import cell_to_world, inside, load_map, world_to_cell


def write_map(folder: Path, pixels: np.ndarray, yaml_extra: str = "", name: str = "m.png") -> Path:
    cv2.imwrite(str(folder / name), pixels)
    path = folder / "map.yaml"
    path.write_text(f"image: {name}\nresolution: 0.5\norigin: [-1.0, -2.0, 0.0]\n{yaml_extra}")
    return path


def problems(path: Path) -> list[tuple[str, int | None, str]]:
    with pytest.raises(DiagnosticError) as caught:
        load_map(path)
    return [
        (d.code, d.primary.span.line if d.primary else None, d.message)
        for d in caught.value.diagnostics
    ]


# image rows top-down: top row occupied/free/unknown, bottom row free
IMAGE = np.array([[0, 254, 205], [254, 254, 254]], dtype=np.uint8)


def test_trinary_and_bottom_row_first(tmp_path: Path) -> None:
    m = load_map(write_map(tmp_path, IMAGE))
    assert m.grid.dtype == np.int8 and m.grid.shape == (2, 3)
    assert m.grid.tolist() == [[0, 0, 0], [100, 0, -1]]
    assert (m.resolution, m.origin, m.mode, m.negate) == (0.5, (-1.0, -2.0, 0.0), "trinary", False)
    assert m.image == tmp_path / "m.png" and m.warnings == ()


def test_negate(tmp_path: Path) -> None:
    m = load_map(write_map(tmp_path, IMAGE, "negate: 1\n"))
    assert m.grid.tolist() == [[100, 100, 100], [0, 100, 100]]  # 205 is dark once negated


def test_scale_and_raw(tmp_path: Path) -> None:
    grey = np.array([[0, 127, 191, 254, 255]], dtype=np.uint8)
    m = load_map(write_map(tmp_path, grey, "mode: scale\noccupied_thresh: 1.0\nfree_thresh: 0.0\n"))
    assert m.grid.tolist() == [[100, 50, 25, 0, 0]]
    m = load_map(write_map(tmp_path, grey, "mode: scale\n"))  # 0.65 / 0.196
    between = [round((1 - v / 255 - 0.196) / (0.65 - 0.196) * 100) for v in (127, 191)]
    expected = [100, *between, 0, 0]
    assert between == [67, 12]
    assert m.grid.tolist() == [expected]
    raw = np.array([[0, 50, 100, 101, 255]], dtype=np.uint8)
    m = load_map(write_map(tmp_path, raw, "mode: raw\n"))
    assert m.grid.tolist() == [[0, 50, 100, -1, -1]]


def test_colour_and_alpha(tmp_path: Path) -> None:
    colour = cv2.cvtColor(IMAGE, cv2.COLOR_GRAY2BGR)
    assert load_map(write_map(tmp_path, colour)).grid.tolist() == [[0, 0, 0], [100, 0, -1]]
    rgba = np.dstack([colour, np.array([[255, 255, 255], [255, 0, 255]], dtype=np.uint8)])
    m = load_map(write_map(tmp_path, rgba, "mode: scale\n"))
    assert m.grid.tolist() == [[0, -1, 0], [100, 0, 0]]


def test_trinary_averages_alpha_in_as_nav2_does(tmp_path: Path) -> None:
    # Nav2 map_io: shade = (R + G + B + A) / 4 in trinary mode. Opaque grey 205 is free
    # ((3·205 + 255) / 4 → occupancy 0.147), transparent white unknown (0.25), transparent
    # black occupied.
    grey = np.array([[205, 255, 0]], dtype=np.uint8)
    rgba = np.dstack([cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR), np.array([[255, 0, 0]], np.uint8)])
    assert load_map(write_map(tmp_path, rgba)).grid.tolist() == [[0, -1, 100]]


def test_pgm_image(tmp_path: Path) -> None:
    (tmp_path / "m.pgm").write_bytes(b"P5\n# a comment\n3 2\n255\n" + IMAGE.tobytes())
    path = tmp_path / "map.yaml"
    path.write_text("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    assert load_map(path).grid.tolist() == [[0, 0, 0], [100, 0, -1]]


def test_world_to_cell_with_origin_offset(tmp_path: Path) -> None:
    m = load_map(write_map(tmp_path, np.full((10, 10), 254, np.uint8)))
    cells = world_to_cell(m, np.array([[0.1, -1.9], [-1.0, -2.0], [-1.01, 0.0], [3.99, 2.99]]))
    assert cells.tolist() == [[0, 2], [0, 0], [4, -1], [9, 9]]
    assert inside(m, cells).tolist() == [True, True, False, True]
    assert np.allclose(
        cell_to_world(m, np.array([0, 9]), np.array([2, 9])), [[0.25, -1.75], [3.75, 2.75]]
    )


def test_world_to_cell_with_yaw(tmp_path: Path) -> None:
    path = write_map(tmp_path, np.full((4, 4), 254, np.uint8))
    path.write_text(f"image: m.png\nresolution: 0.5\norigin: [1.0, 1.0, {math.pi / 2}]\n")
    m = load_map(path)
    # the map's x axis points along world +y, its y axis along world -x
    point = np.array([[1 - 0.75, 1 + 0.25]])
    assert world_to_cell(m, point).tolist() == [[1, 0]]
    assert np.allclose(cell_to_world(m, np.array([1]), np.array([0])), point)
    rng = np.random.default_rng(3)
    rows, cols = rng.integers(-5, 5, 50), rng.integers(-5, 5, 50)
    back = world_to_cell(m, cell_to_world(m, rows, cols))
    assert back.tolist() == np.column_stack((rows, cols)).tolist()


@pytest.mark.parametrize(
    ("yaml", "expected"),
    [
        ("image: m.png\nresolution: 0.5\n", [("E321", None, "map YAML has no `origin`")]),
        ("resolution: 0.5\norigin: [0, 0, 0]\n", [("E321", None, "map YAML has no `image`")]),
        (
            "image: m.png\nresolution: -0.05\norigin: [0, 0, 0]\n",
            [("E322", 2, "`resolution` must be positive, not -0.05")],
        ),
        (
            "image: m.png\nresolution: fine\norigin: [0, 0, 0]\n",
            [("E322", 2, "`resolution` must be a number (metres per pixel)")],
        ),
        (
            "image: m.png\nresolution: 0.5\norigin: [0, 0]\n",
            [("E322", 3, "`origin` must be `[x, y, yaw]` (3 finite numbers)")],
        ),
        (
            "image: m.png\nresolution: 0.5\norigin: [0, .nan, 0]\n",
            [("E322", 3, "`origin` must be `[x, y, yaw]` (3 finite numbers)")],
        ),
        (
            "image: m.png\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 2\n",
            [("E322", 4, "`negate` must be 0 or 1")],
        ),
        (
            "image: m.png\nresolution: 0.5\norigin: [0, 0, 0]\noccupied_thresh: 1.5\n",
            [("E322", 4, "`occupied_thresh` must be a number from 0 to 1")],
        ),
        (
            "image: m.png\nresolution: 0.5\norigin: [0, 0, 0]\nfree_thresh: 0.7\n",
            [("E322", 4, "`free_thresh` (0.7) is above `occupied_thresh` (0.65)")],
        ),
        (
            "image: m.png\nresolution: 0.5\norigin: [0, 0, 0]\nmode: binary\n",
            [("E322", 4, "`mode` must be `trinary`, `scale` or `raw`")],
        ),
        ("image: m.png\nresolution: [0.5\n", [("E320", 3, None)]),
        ("- a\n", [("E320", None, "map YAML must be a mapping of keys to values")]),
    ],
)
def test_yaml_errors(tmp_path: Path, yaml: str, expected: list) -> None:
    path = write_map(tmp_path, IMAGE)
    path.write_text(yaml)
    found = problems(path)
    if expected[0][2] is None:
        assert [(c, line) for c, line, _ in found] == [e[:2] for e in expected]
    else:
        assert found == expected


def test_unknown_key_is_a_warning(tmp_path: Path) -> None:
    m = load_map(write_map(tmp_path, IMAGE, "ocupied_thresh: 0.5\n"))
    [w] = m.warnings
    assert (w.code, w.primary.span.line) == ("W320", 4)
    assert w.help == "did you mean `occupied_thresh` or `free_thresh`?"


def test_missing_and_corrupt_image(tmp_path: Path) -> None:
    path = write_map(tmp_path, IMAGE)
    path.write_text("image: gone.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n")
    gone = (tmp_path / "gone.pgm").as_posix()
    assert problems(path) == [("E323", 1, f"map image `{gone}` does not exist")]
    (tmp_path / "gone.pgm").write_bytes(b"this is not an image")
    assert problems(path) == [
        ("E323", 1, f"map image `{gone}` cannot be decoded (corrupt or not an image)")
    ]


def test_absolute_image_path_gets_a_hint(tmp_path: Path) -> None:
    path = write_map(tmp_path, IMAGE)
    path.write_text("image: /nowhere/m.png\nresolution: 0.5\norigin: [0, 0, 0]\n")
    with pytest.raises(DiagnosticError) as caught:
        load_map(path)
    assert caught.value.diagnostics[0].help == (
        "`image` is an absolute path; a file of that name is beside the YAML: `image: m.png`"
    )


def test_absurd_declared_size_fails_fast(tmp_path: Path) -> None:
    (tmp_path / "huge.pgm").write_bytes(b"P5\n100000 100000\n255\n" + bytes(64))
    path = tmp_path / "map.yaml"
    path.write_text("image: huge.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    start = time.perf_counter()
    found = problems(path)
    assert time.perf_counter() - start < 2.0
    assert found == [
        (
            "E324",
            1,
            f"map image `{(tmp_path / 'huge.pgm').as_posix()}` declares 100000 x 100000 "
            "pixels, more than the 20000 x 20000 limit",
        )
    ]
    png = np.full((1, 1), 254, np.uint8)
    _, data = cv2.imencode(".png", png)
    header = bytearray(data.tobytes())
    header[16:24] = (30000).to_bytes(4, "big") + (5).to_bytes(4, "big")
    (tmp_path / "huge.png").write_bytes(bytes(header))
    path.write_text("image: huge.png\nresolution: 0.05\norigin: [0, 0, 0]\n")
    assert problems(path)[0][0] == "E324"
