"""The ray caster: exact geometry on a one-box scene, and every shipped landmark's bbox frames
its object in the shipped keyframe image (colour test)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from ruamel.yaml import YAML

from navlang.samples.plan import WALL, Box, FloorPlan, LandmarkSpec, Leg
from navlang.samples.raycast import MATERIALS, bounding_box, scene, shade, trace
from navlang.samples.rig import ring
from tests.conftest import ROOT


def one_box_plan(box: Box) -> FloorPlan:
    return FloorPlan(
        name="test",
        boxes=(box, Box(-10, 5, 10, 5.2, 0.0, 3.0, WALL)),
        start=(0.0, 0.0),
        legs=(Leg(1.0, 0.0, 1),),
        landmarks=(LandmarkSpec("object", "crate", (0.0, 0.0)),),
        interior=(-10, -10, 10, 5),
        ceiling=3.0,
        camera_height=1.0,
        closure_radius=1.0,
        loop_closures_min_gap=10,
    )


def test_box_ahead_projects_where_a_pinhole_camera_puts_it() -> None:
    """A 1 m × 1 m face 2 m ahead, centred at camera height: with f = 520 px it spans
    ±130 px around the principal point (479.5, 299.5)."""
    plan = one_box_plan(Box(-0.5, 2.0, 0.5, 2.4, 0.5, 1.5, "object"))
    world = scene(plan, np.random.default_rng(0))
    camera = ring()[0]
    hits = trace(world, (0.0, 0.0, np.pi / 2), 1.0, camera)
    assert bounding_box(hits.landmarks(world), 0) == (350, 170, 260, 260)
    # Straight ahead the ray meets the face at 2 m; below the box, the floor.
    assert hits.t[300, 480] == pytest.approx(2.0)
    assert hits.box[599, 480] == -1
    # The camera looking the other way (cam3, 180°) does not see it.
    behind = trace(world, (0.0, 0.0, np.pi / 2), 1.0, ring()[3])
    assert bounding_box(behind.landmarks(world), 0) is None
    image = shade(world, hits)
    assert image.shape == (600, 960, 3) and image.dtype == np.uint8


def test_low_box_shows_its_top_from_above() -> None:
    """A crate lower than the camera: rays passing over its front face land on its top."""
    plan = one_box_plan(Box(-0.5, 2.0, 0.5, 3.0, 0.0, 0.5, "object"))
    world = scene(plan, np.random.default_rng(0))
    hits = trace(world, (0.0, 0.0, np.pi / 2), 1.0, ring()[0])
    # Row where the ray falls 0.5 m over 2.5 m: slope -0.2 → y = 299.5 + 0.2 * 520 = 403.5.
    row = 400
    assert hits.box[row, 480] == 0
    assert hits.face[row, 480] == 4  # top face
    assert hits.t[row, 480] > 2.0


def hue(bgr: tuple[int, int, int]) -> int:
    pixel = np.array([[bgr]], dtype=np.uint8)
    return int(cv2.cvtColor(pixel, cv2.COLOR_BGR2HSV)[0, 0, 0])


def object_coloured(image: np.ndarray, name: str) -> np.ndarray:
    """Pixels whose hue is the landmark material's and that are clearly saturated."""
    hsv = cv2.cvtColor(image, cv2.COLOR_BGR2HSV).astype(int)
    target = hue(MATERIALS[name].colour)
    distance = np.abs(hsv[:, :, 0] - target)
    distance = np.minimum(distance, 180 - distance)
    return (distance <= 8) & (hsv[:, :, 1] >= 110) & (hsv[:, :, 2] >= 40)


LANDMARKS = [
    (kind, name, entry)
    for kind in ("office", "garage")
    for name, entry in YAML(typ="safe")
    .load((ROOT / "programs" / kind / "landmarks.yaml").read_text(encoding="utf-8"))["landmarks"]
    .items()
]


@pytest.mark.parametrize(
    ("kind", "name", "entry"), LANDMARKS, ids=[f"{k}-{n}" for k, n, _ in LANDMARKS]
)
def test_bbox_frames_the_object(kind: str, name: str, entry: dict[str, object]) -> None:
    path = (
        ROOT
        / "programs"
        / kind
        / "keyframes"
        / str(entry["keyframe"])
        / f"cam{entry['camera']}.jpg"
    )
    image = cv2.imread(str(path))
    assert image is not None and image.shape == (600, 960, 3)
    x, y, w, h = entry["bbox"]  # type: ignore[misc]
    mask = object_coloured(image, name)
    inside = mask[y : y + h, x : x + w]
    assert inside.mean() > 0.6, "most of the box shows the object"
    # Tight: the object reaches every edge of the box ...
    assert inside[:3].any() and inside[-3:].any() and inside[:, :3].any() and inside[:, -3:].any()
    # ... and hardly any of it lies outside.
    outside = mask.copy()
    outside[max(y - 2, 0) : y + h + 2, max(x - 2, 0) : x + w + 2] = False
    assert outside.sum() < 0.01 * inside.sum()
