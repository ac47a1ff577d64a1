"""Synthetic rigs and worlds for the panorama tests, built in the test (no shipped data)."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np

from navlang.pano import camera as cam
from navlang.pano import sphere
from navlang.pano.boxes import PanoBox
from navlang.world.model import Camera, Rig


def yaw_rotation(yaw_deg: float, pitch_deg: float = 0.0) -> np.ndarray:
    """R taking reference coordinates into a camera turned `yaw` right and `pitch` down."""
    a, b = math.radians(yaw_deg), math.radians(pitch_deg)
    turn = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    tilt = np.array([[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]])
    # Columns of turn @ tilt are the camera axes in reference coordinates; R is its transpose.
    return (turn @ tilt.T).T


def camera(
    name: str,
    yaw: float,
    *,
    pitch: float = 0.0,
    width: int = 320,
    height: int = 200,
    fov: float = 100.0,
    centre: tuple[float, float, float] = (0.0, 0.0, 0.0),
    dist: tuple[float, ...] = (),
) -> Camera:
    focal = (width / 2) / math.tan(math.radians(fov) / 2)
    rotation = yaw_rotation(yaw, pitch)
    return Camera(
        name=name,
        width=width,
        height=height,
        K=(focal, focal * 1.01, (width - 1) / 2 + 3.0, (height - 1) / 2 - 2.0),
        R=rotation,
        t=-rotation @ np.array(centre),
        dist=dist,
    )


def ring(count: int = 4, *, fov: float = 100.0, offset: float = 0.0, **kw: object) -> Rig:
    """Cameras every 360/count degrees, `offset` metres out from the ring centre; camera 0
    is the reference, so the centres are measured from it."""
    cams = []
    for i in range(count):
        a = math.radians(360.0 * i / count)
        centre = (offset * math.sin(a), 0.0, offset * (math.cos(a) - 1.0))
        cams.append(camera(f"cam{i}", 360.0 * i / count, fov=fov, centre=centre, **kw))  # type: ignore[arg-type]
    return Rig(source=Path("rig.yaml"), cameras=tuple(cams), sphere_radius=4.0)


def rig_yaml(rig: Rig) -> str:
    lines = [f"sphere_radius: {rig.sphere_radius}", "cameras:"]
    for c in rig.cameras:
        rows = ", ".join("[" + ", ".join(f"{v:.12f}" for v in row) + "]" for row in c.R)
        lines += [
            f"  - name: {c.name}",
            f"    width: {c.width}",
            f"    height: {c.height}",
            "    K: [" + ", ".join(f"{v:.12f}" for v in c.K) + "]",
            f"    R: [{rows}]",
            "    t: [" + ", ".join(f"{v:.12f}" for v in c.t) + "]",
        ]
        if c.dist:
            lines.append("    dist: [" + ", ".join(str(v) for v in c.dist) + "]")
    return "\n".join(lines) + "\n"


def texture(camera: Camera, index: int) -> np.ndarray:
    """A deterministic image per camera: a colour per camera plus a checker pattern."""
    rng = np.random.default_rng(index)
    base = rng.integers(40, 215, size=3)
    y, x = np.mgrid[0 : camera.height, 0 : camera.width]
    checker = (((x // 16) + (y // 16)) % 2 * 40).astype(np.int64)
    image = base[np.newaxis, np.newaxis, :] + checker[..., np.newaxis]
    return np.clip(image, 0, 255).astype(np.uint8)


LANDMARKS = """# landmarks of the test world
landmarks:
  door:          # the front door
    keyframe: 0
    camera: 0
    bbox: [10, 10, 40, 60]
    label: "Front door"
  # the pillar comes next
  pillar: {keyframe: 1, camera: 1, bbox: [5, 5, 20, 20]}
"""

POSEGRAPH = """VERTEX_SE2 0 0 0 0
VERTEX_SE2 1 1 0 0
VERTEX_SE2 2 2 0 0
EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1
EDGE_SE2 1 2 1 0 0 1 0 0 1 0 1
"""


def write_world(folder: Path, rig: Rig, keyframes: tuple[int, ...] = (0, 1)) -> Path:
    """A world folder with world.toml, pose graph, rig, landmarks and keyframe images."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "world.toml").write_text(
        '[world]\nposegraph = "poses.g2o"\nlandmarks = "landmarks.yaml"\n'
        'rig = "rig.yaml"\nkeyframes = "keyframes"\n',
        encoding="utf-8",
    )
    (folder / "poses.g2o").write_text(POSEGRAPH, encoding="utf-8")
    (folder / "rig.yaml").write_text(rig_yaml(rig), encoding="utf-8")
    (folder / "landmarks.yaml").write_text(LANDMARKS, encoding="utf-8")
    for keyframe in keyframes:
        images = folder / "keyframes" / str(keyframe)
        images.mkdir(parents=True, exist_ok=True)
        for index, one in enumerate(rig.cameras):
            cv2.imwrite(str(images / f"{one.name}.png"), texture(one, index + 10 * keyframe))
    return folder / "world.toml"


def pano_box_of(rig: Rig, index: int, bbox: tuple[int, int, int, int]) -> PanoBox:
    """The panorama box whose image in level camera `index` is exactly `bbox`. Its vertical
    edges are meridians, which a level camera shows as straight columns. Its top edge is the
    latitude circle through the lowest point of the box's top row (so the rest of that circle
    runs below the row and just touches it), its bottom edge the one through the highest point
    of the bottom row."""
    c = rig.cameras[index]
    x, y, w, h = bbox
    left, right, top, bottom = x - 0.5, x + w - 0.5, y - 0.5, y + h - 0.5
    columns = np.linspace(left, right, 2001)
    rows = [np.column_stack([columns, np.full_like(columns, r)]) for r in (top, bottom)]
    _, v_top = sphere.texture_coords(cam.to_sphere(c, rows[0], rig.sphere_radius))
    _, v_bottom = sphere.texture_coords(cam.to_sphere(c, rows[1], rig.sphere_radius))
    u, _ = sphere.texture_coords(cam.to_sphere(c, rows[0][[0, -1]], rig.sphere_radius))
    return PanoBox(u[0], float(v_top.max()), u[1], float(v_bottom.min()))
