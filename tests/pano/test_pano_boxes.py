"""Panorama boxes mapped into camera images: recovery, curved edges, seam, two cameras."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from pano_rigs import camera, pano_box_of, ring

from navlang.diagnostics import DiagnosticError
from navlang.pano import camera as cam
from navlang.pano import sphere
from navlang.pano.boxes import PanoBox, crop, map_box, panorama_pixel_box
from navlang.world.model import Rig


@pytest.mark.parametrize(
    ("index", "bbox"),
    [
        (0, (100, 60, 80, 50)),
        (1, (20, 30, 150, 120)),
        (2, (200, 10, 60, 170)),
        (3, (140, 0, 40, 40)),
    ],
)
def test_pano_box_recovers_the_camera_box(index: int, bbox: tuple[int, int, int, int]) -> None:
    rig = ring(4, fov=100)
    found, warnings = map_box(rig, pano_box_of(rig, index, bbox))
    assert found.camera == index and not warnings
    assert np.abs(np.array(found.bbox) - np.array(bbox)).max() <= 1


def test_box_two_cameras_see_whole_goes_to_the_nearer_principal_point() -> None:
    rig = ring(4, fov=100)
    # The left edge of camera 3 is also seen by camera 2, nearer the latter's axis.
    found, _ = map_box(rig, pano_box_of(rig, 3, (0, 80, 30, 40)))
    assert found.camera == 2
    x, _, w, _ = found.bbox
    assert x + w > rig.cameras[2].width - 80  # near camera 2's right edge


def test_curved_edges_are_sampled_not_only_corners() -> None:
    # A camera pitched down 35°: latitude circles are arcs around the nadir below the image,
    # so the box's top edge is highest mid-edge and the corners alone would miss those rows.
    tilted = camera("down", 0.0, pitch=35.0, width=400, height=300, fov=90)
    rig = Rig(source=ring(1).source, cameras=(tilted,), sphere_radius=4.0)
    box = PanoBox(0.25 - 0.06, 0.56, 0.25 + 0.06, 0.66)
    found, _ = map_box(rig, box)
    # Reference: project a dense grid of the box with OpenCV.
    u, v = box.grid(400, 400)
    points = sphere.directions(u, v).reshape(-1, 3) * rig.sphere_radius
    fx, fy, cx, cy = tilted.K
    matrix = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]])
    pixels, _ = cv2.projectPoints(points, cv2.Rodrigues(tilted.R)[0], tilted.t, matrix, None)
    pixels = pixels.reshape(-1, 2)
    lo, hi = pixels.min(axis=0), pixels.max(axis=0)
    expected = (
        math.floor(lo[0] + 0.5),
        math.floor(lo[1] + 0.5),
        math.ceil(hi[0] + 0.5) - math.floor(lo[0] + 0.5),
        math.ceil(hi[1] + 0.5) - math.floor(lo[1] + 0.5),
    )
    assert np.abs(np.array(found.bbox) - np.array(expected)).max() <= 1
    corners = np.array([[box.u0, box.v0], [box.u1, box.v0]])
    corner_xy, _ = cam.project(tilted, sphere.directions(corners[:, 0], corners[:, 1]) * 4.0)
    assert corner_xy[:, 1].min() - expected[1] > 3  # corners alone fall short


def test_box_across_the_seam_wraps() -> None:
    rig = ring(4, fov=100)  # camera 3 looks along −x, the panorama's u = 0 / 1
    c = rig.cameras[3]
    found, warnings = map_box(rig, PanoBox(0.96, 0.45, 0.04, 0.55))
    assert found.camera == 3 and not warnings
    x, _y, w, _h = found.bbox
    fx, _, cx, _ = c.K
    half = fx * math.tan(math.radians(0.04 * 360))
    assert x == pytest.approx(cx - half, abs=1) and x + w - 1 == pytest.approx(cx + half, abs=1)


def test_box_spanning_two_cameras_is_an_error_naming_both() -> None:
    rig = ring(4, fov=100)  # cameras 0 and 1 overlap over 45° ± 5°
    start = 0.25 + 30 / 360
    with pytest.raises(DiagnosticError) as caught:
        map_box(rig, PanoBox(start, 0.45, start + 30 / 360, 0.55))
    (problem,) = caught.value.diagnostics
    assert problem.code == "E611"
    assert "`cam0`" in problem.message and "`cam1`" in problem.message
    assert "declare two landmarks" in (problem.help or "")


def test_box_no_camera_sees_is_an_error() -> None:
    rig = ring(4, fov=100)
    with pytest.raises(DiagnosticError) as caught:
        map_box(rig, PanoBox(0.2, 0.0, 0.3, 0.05))
    assert [d.code for d in caught.value.diagnostics] == ["E610"]


def test_box_partly_unseen_is_clipped_with_a_warning() -> None:
    rig = ring(4, fov=100)
    found, warnings = map_box(rig, PanoBox(0.24, 0.1, 0.26, 0.5))
    assert found.camera == 0
    assert [d.code for d in warnings] == ["W610"]
    _x, y, _w, h = found.bbox
    assert y == 0 and 0 < h < rig.cameras[0].height


def test_panorama_pixel_box_and_wrapping_crop() -> None:
    image = np.arange(8 * 16).reshape(8, 16)
    box = PanoBox(0.875, 0.25, 0.125, 0.5)
    bbox = panorama_pixel_box(box, 16, 8)
    assert bbox == (14, 2, 4, 2)
    assert crop(image, bbox, wrap=True)[0].tolist() == [46, 47, 32, 33]


def test_problem_boxes() -> None:
    assert "outside" in (PanoBox(0.1, 0.2, 1.2, 0.3).problem() or "")
    assert "empty" in (PanoBox(0.1, 0.3, 0.2, 0.3).problem() or "")
    assert "empty" in (PanoBox(0.1, 0.2, 0.1, 0.3).problem() or "")
    assert PanoBox(0.9, 0.2, 0.1, 0.3).problem() is None


def test_box_reaching_behind_the_only_camera_is_an_error() -> None:
    rig = Rig(source=ring(1).source, cameras=(camera("front", 0.0),), sphere_radius=4.0)
    with pytest.raises(DiagnosticError) as caught:
        map_box(rig, PanoBox(0.0, 0.4, 0.5, 0.6))
    assert [d.code for d in caught.value.diagnostics] == ["E612"]


def test_panorama_region_of_a_box_scales_and_wraps() -> None:
    from navlang.pano.show import panorama_region

    # A 300×100 source (not 2:1): columns 290..309 wrap to 290..299 and 0..9.
    mask = panorama_region((290, 50, 20, 50), (100, 300), 60)
    cols = np.flatnonzero(mask.any(axis=0))
    rows = np.flatnonzero(mask.any(axis=1))
    assert cols.tolist() == [0, 1, 58, 59]
    assert rows.tolist() == list(range(15, 30))  # v in 0.5 .. 1 of 30 rows


@settings(max_examples=40, deadline=None)
@given(
    yaw=st.floats(-180, 180),
    x=st.integers(0, 250),
    y=st.integers(0, 150),
    w=st.integers(4, 70),
    h=st.integers(4, 50),
)
def test_any_box_of_a_level_camera_is_recovered(yaw: float, x: int, y: int, w: int, h: int) -> None:
    rig = Rig(source=ring(1).source, cameras=(camera("c", yaw),), sphere_radius=4.0)
    box = pano_box_of(rig, 0, (x, y, w, h))
    # A flat box far off-axis has no panorama box: its latitude circles would cross.
    assume(box.problem() is None)
    found, warnings = map_box(rig, box)
    assert not warnings and found.camera == 0
    assert np.abs(np.array(found.bbox) - np.array((x, y, w, h))).max() <= 1
