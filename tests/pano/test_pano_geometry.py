"""Sphere conventions, camera round trips and the remap tables, on rigs built here."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from pano_rigs import camera, ring

from navlang.pano import camera as cam
from navlang.pano import sphere
from navlang.pano.maps import build_maps, panorama_maps
from navlang.pano.stitch import sample
from navlang.pano.view import sample_panorama, view_directions

DIST = (-0.12, 0.03, 0.001, -0.0008, 0.0)


def test_paper_sphere_formula_and_camera_zero_axis() -> None:
    # S = [sinθ cosφ, −cosθ, −sinφ sinθ], θ = vπ, φ = π(2u − 1), r = 1.
    for u, v in [(0.1, 0.2), (0.6, 0.7), (0.9, 0.4)]:
        theta, phi = v * math.pi, math.pi * (2 * u - 1)
        expected = [
            math.sin(theta) * math.cos(phi),
            -math.cos(theta),
            -math.sin(phi) * math.sin(theta),
        ]
        assert np.allclose(sphere.directions(np.array(u), np.array(v)), expected)
    assert np.allclose(sphere.directions(np.array(0.25), np.array(0.5)), [0, 0, 1])  # camera 0
    assert np.allclose(sphere.directions(np.array(0.5), np.array(0.5)), [1, 0, 0])  # right
    assert np.allclose(sphere.directions(np.array(0.3), np.array(0.0)), [0, -1, 0])  # up


def test_texture_coords_invert_directions() -> None:
    rng = np.random.default_rng(1)
    u = rng.uniform(0, 1, 500)
    v = rng.uniform(0.01, 0.99, 500)
    back_u, back_v = sphere.texture_coords(sphere.directions(u, v) * 3.0)
    assert np.allclose(back_v, v)
    assert np.allclose(np.mod(back_u - u + 0.5, 1.0) - 0.5, 0.0, atol=1e-12)


def test_pixel_centres() -> None:
    u, v = sphere.grid(8, 4)
    assert u[0, 0] == pytest.approx(0.5 / 8) and v[-1, 0] == pytest.approx(3.5 / 4)
    col, row = sphere.to_pixels(u, v, 8, 4)
    assert np.allclose(col, np.arange(8)) and np.allclose(row.ravel(), np.arange(4))


def test_ray_plane_is_the_papers_intersection() -> None:
    rng = np.random.default_rng(2)
    c = np.array([0.1, -0.2, 0.3])
    n = np.array([0.0, 0.6, 0.8])
    p = c + 2.0 * n + np.array([0.8, 0.0, -0.6])  # any point of the plane, not only C + N
    x = c + rng.normal(size=(50, 3)) + 3 * n
    hit, front = cam.ray_plane(c, x, p, n)
    assert front.all()
    assert np.allclose((hit - p) @ n, 0.0)  # on the plane Π
    ray = x - c
    cross = np.cross(hit - c, ray)
    assert np.allclose(cross, 0.0)  # on the line L


@pytest.mark.parametrize("offset", [0.0, 0.15])
@pytest.mark.parametrize("dist", [(), DIST])
def test_point_to_camera_to_panorama_and_back(offset: float, dist: tuple[float, ...]) -> None:
    rig = ring(6, fov=80, offset=offset, dist=dist)
    rng = np.random.default_rng(3)
    for index, c in enumerate(rig.cameras):
        # 3-D points in front of camera i, in reference coordinates.
        local = np.column_stack(
            [rng.uniform(-0.6, 0.6, 40), rng.uniform(-0.4, 0.4, 40), np.ones(40)]
        ) * rng.uniform(1.0, 8.0, (40, 1))
        points = (local - c.t) @ c.R  # X_0 = Rᵀ (X_i − t)
        fx, fy, cx, cy = c.K
        matrix = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]])
        rvec, _ = cv2.Rodrigues(c.R)
        pixels, _ = cv2.projectPoints(points, rvec, c.t, matrix, np.array(dist) if dist else None)
        pixels = pixels.reshape(-1, 2)
        u, v = sphere.texture_coords(cam.to_sphere(c, pixels, rig.sphere_radius))
        col, row = sphere.to_pixels(u, v, 4096, 2048)
        assert ((col >= -0.5) & (col < 4095.5)).all() and ((row >= -0.5) & (row < 2047.5)).all()
        back, valid = cam.project(c, sphere.directions(u, v) * rig.sphere_radius)
        assert valid.all(), index
        assert np.abs(back - pixels).max() < 0.5, index


def test_point_on_the_sphere_lands_at_its_direction() -> None:
    rig = ring(6, fov=80, offset=0.15)
    c = rig.cameras[2]
    direction = np.array([math.sin(math.radians(125)), -0.1, math.cos(math.radians(125))])
    point = direction / np.linalg.norm(direction) * rig.sphere_radius
    pixel, valid = cam.project(c, point[np.newaxis])
    assert valid.all()
    u, v = sphere.texture_coords(cam.to_sphere(c, pixel, rig.sphere_radius))
    expected_u, expected_v = sphere.texture_coords(point)
    assert u[0] == pytest.approx(expected_u, abs=1e-9) and v[0] == pytest.approx(expected_v)


def _coordinate_images(rig):  # type: ignore[no-untyped-def]
    """Float images whose pixels hold their own (x, y) and the camera index: bilinear sampling
    of these is exact, so the panorama tells where each texel was read from."""
    images = []
    for index, c in enumerate(rig.cameras):
        y, x = np.mgrid[0 : c.height, 0 : c.width].astype(np.float32)
        images.append(np.dstack([x, y, np.full_like(x, index)]))
    return images


def test_panorama_texels_come_from_the_nearest_principal_point() -> None:
    rig = ring(4, fov=100, offset=0.1)
    width = 256
    maps = build_maps(rig, sphere.grid_directions(width, width // 2))
    pano = sample(maps, _coordinate_images(rig))
    points = sphere.grid_directions(width, width // 2) * rig.sphere_radius
    scores, seen_any = [], np.zeros((width // 2, width), bool)
    for c in rig.cameras:
        xy, valid = cam.project(c, points)
        seen = valid & cam.inside(c, xy)
        fx, fy, cx, cy = c.K
        scores.append(
            np.where(seen, ((xy[..., 0] - cx) / fx) ** 2 + ((xy[..., 1] - cy) / fy) ** 2, np.inf)
        )
        seen_any |= seen
    owner = np.argmin(np.stack(scores), axis=0)
    assert np.array_equal(maps.owner >= 0, seen_any)
    assert np.array_equal(pano[..., 2][seen_any], owner[seen_any].astype(np.float32))
    for index, c in enumerate(rig.cameras):
        mine = seen_any & (owner == index)
        xy, _ = cam.project(c, points)
        expected = np.clip(xy[mine], 0, [c.width - 1, c.height - 1])
        assert np.abs(pano[..., :2][mine] - expected).max() < 0.01
    assert (pano[~seen_any] == 0).all()  # uncovered texels are black
    assert panorama_maps(rig, width) is panorama_maps(rig, width)  # computed once per rig


def test_feathered_blend_mixes_only_cameras_that_see_the_texel() -> None:
    rig = ring(4, fov=110)
    width = 256
    images = [
        np.full((c.height, c.width, 3), 60 * (i + 1), np.uint8) for i, c in enumerate(rig.cameras)
    ]
    maps = panorama_maps(rig, width)
    hard = sample(maps, images)
    soft = sample(maps, images, blend=True)
    horizon = width // 4  # row of v = 0.5
    row_hard, row_soft = hard[horizon, :, 0].astype(int), soft[horizon, :, 0].astype(int)
    assert set(row_hard.tolist()) == {60, 120, 180, 240}
    # At camera 0's axis only camera 0 sees the texel; between cameras values lie in between.
    assert row_soft[width // 4] == 60
    between = int(width * (0.25 + 45 / 360))
    assert 60 < row_soft[between] < 120


def test_view_from_rig_matches_view_from_panorama() -> None:
    rig = ring(4, fov=100)
    images = [
        cv2.GaussianBlur(
            np.random.default_rng(i).integers(0, 255, (c.height, c.width, 3)).astype(np.uint8),
            (0, 0),
            6,
        )
        for i, c in enumerate(rig.cameras)
    ]
    pano = sample(panorama_maps(rig, 2048), images)
    directions = view_directions(20.0, 5.0, 60.0, 160, 100)
    direct = sample(build_maps(rig, directions), images)
    through = sample_panorama(pano, directions)
    assert np.abs(direct.astype(int) - through.astype(int)).mean() < 2.0


def test_view_looks_where_asked() -> None:
    ahead = view_directions(0.0, 0.0, 90.0, 9, 5)[2, 4]
    assert np.allclose(ahead, [0, 0, 1])
    right = view_directions(90.0, 0.0, 90.0, 9, 5)[2, 4]
    assert np.allclose(right, [1, 0, 0])
    up = view_directions(0.0, 90.0, 90.0, 9, 5)[2, 4]
    assert np.allclose(up, [0, -1, 0])
    edge = view_directions(0.0, 0.0, 90.0, 9, 5)[2, 8]
    # Pixel 8 of 9 is 4 pixels right of the centre, the half width being 4.5 pixels at 45°.
    assert math.atan2(edge[0], edge[2]) == pytest.approx(math.atan(4 / 4.5))


def test_panorama_seam_wraps_when_sampling() -> None:
    pano = np.zeros((4, 8, 3), np.uint8)
    pano[:, 0] = 100
    pano[:, -1] = 200
    seam = sphere.directions(np.array([[0.0]]), np.array([[0.5]]))
    value = sample_panorama(pano, seam)[0, 0, 0]
    assert value == 150  # halfway between the last and the first column


def test_camera_sees_nothing_behind_it() -> None:
    c = camera("front", 0.0)
    _, valid = cam.project(c, np.array([[0.0, 0.0, -2.0], [0.0, 0.0, 2.0]]))
    assert valid.tolist() == [False, True]


def test_tables_built_band_by_band_equal_one_pass(monkeypatch: pytest.MonkeyPatch) -> None:
    from navlang.pano import maps

    rig = ring(4, fov=100, offset=0.1)
    whole = build_maps(rig, sphere.grid_directions(128, 64))
    monkeypatch.setattr(maps, "BAND_TEXELS", 1000)  # 7 rows a band
    banded = panorama_maps(ring(4, fov=100, offset=0.1), 128)
    assert np.array_equal(whole.owner, banded.owner)
    for a, b in zip(whole.views, banded.views, strict=True):
        assert a is not None and b is not None
        assert np.array_equal(a.rows, b.rows) and np.array_equal(a.cols, b.cols)
        assert np.allclose(a.map_x, b.map_x) and np.allclose(a.map_y, b.map_y)
