"""Generate a complete sample world folder from a floor plan and a seed.

`generate` is pure: it returns every file as bytes under its path relative to the world folder,
and the command line writes them. One seeded numpy Generator drives all randomness, in a fixed
order (odometry noise, estimate noise, then textures), so a seed always gives the same bytes.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np
import numpy.typing as npt

from navlang.samples.drive import Drive, drive, g2o_text
from navlang.samples.garage import garage
from navlang.samples.occupancy import map_yaml, pgm_bytes, rasterise
from navlang.samples.office import office
from navlang.samples.plan import FloorPlan
from navlang.samples.raycast import Hits, Scene, bounding_box, scene, shade, trace
from navlang.samples.rig import RingCamera, rig_yaml, ring

PLANS: dict[str, Callable[[], FloorPlan]] = {"office": office, "garage": garage}
DEFAULT_SEED = 1
JPEG_QUALITY = 90
KEYFRAMES = "keyframes"
ROBOT_RADIUS = 0.2


@dataclass(frozen=True)
class PlacedLandmark:
    name: str
    label: str
    keyframe: int
    camera: int
    bbox: tuple[int, int, int, int]


def keyframe_path(keyframe: int, camera: RingCamera) -> str:
    return f"{KEYFRAMES}/{keyframe}/{camera.name}.jpg"


def jpeg(image: npt.NDArray[np.uint8]) -> bytes:
    ok, data = cv2.imencode(
        ".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY, cv2.IMWRITE_JPEG_OPTIMIZE, 1]
    )
    if not ok:
        raise RuntimeError("opencv could not encode a keyframe as JPEG")
    return bytes(data.tobytes())


class _Rig:
    """Traces the rig's cameras at the drive's true keyposes (the robot saw the world from
    where it really was, not from where SLAM thinks)."""

    def __init__(self, plan: FloorPlan, world: Scene, result: Drive) -> None:
        self.plan = plan
        self.scene = world
        self.drive = result
        self.cameras = ring()

    def trace(self, keyframe: int, camera: int) -> Hits:
        x, y, heading = (float(v) for v in self.drive.truth[keyframe])
        return trace(self.scene, (x, y, heading), self.plan.camera_height, self.cameras[camera])


def place_landmarks(plan: FloorPlan, result: Drive, rig: _Rig) -> list[PlacedLandmark]:
    """Each landmark's keyframe is the keypose nearest its spec's point; its camera the one
    showing most of the object; its bbox frames every pixel of the object in that image."""
    placed = []
    for index, spec in enumerate(plan.landmarks):
        offsets = result.truth[:, :2] - np.array(spec.near)
        keyframe = int(np.argmin(np.hypot(offsets[:, 0], offsets[:, 1])))
        buffers = [rig.trace(keyframe, c).landmarks(rig.scene) for c in range(len(rig.cameras))]
        camera = int(np.argmax([int((b == index).sum()) for b in buffers]))
        bbox = bounding_box(buffers[camera], index)
        if bbox is None:
            # A mistake in the floor plan, not in the user's input.
            raise RuntimeError(
                f"plan `{plan.name}`: no camera at keypose {keyframe} sees `{spec.name}`"
            )
        placed.append(PlacedLandmark(spec.name, spec.label, keyframe, camera, bbox))
    return placed


def landmarks_yaml(plan: FloorPlan, seed: int, placed: Iterable[PlacedLandmark]) -> str:
    lines = [
        f"# Landmarks of the generated {plan.name} world (seed {seed}). Each bbox [x, y, w, h]",
        "# frames, in keyframes/<keyframe>/cam<camera>.jpg, every pixel the renderer drew for",
        "# that object; the landmark's roadmap node is its keyframe.",
        "landmarks:",
    ]
    for mark in placed:
        x, y, w, h = mark.bbox
        lines += [
            f"  {mark.name}:",
            f"    label: {mark.label}",
            f"    keyframe: {mark.keyframe}",
            f"    camera: {mark.camera}",
            f"    bbox: [{x}, {y}, {w}, {h}]",
        ]
    return "\n".join(lines) + "\n"


def world_toml(plan: FloorPlan, seed: int) -> str:
    return (
        f"# A navlang sample world: `navlang world generate {plan.name} DIR --seed {seed}`.\n"
        "# Regenerate it rather than edit it: a test compares it with a fresh generation.\n"
        "[world]\n"
        'posegraph = "posegraph.g2o"\n'
        'map = "map.yaml"\n'
        'landmarks = "landmarks.yaml"\n'
        'rig = "rig.yaml"\n'
        f'keyframes = "{KEYFRAMES}"\n'
        'up = "z"\n'
        'frame = "map"\n'
        "map_from_world = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
        "\n"
        "[roadmap]\n"
        "k = 5\n"
        "radius = 1.5\n"
        "collision_check = true\n"
        f"robot_radius = {ROBOT_RADIUS}\n"
    )


def generate(
    kind: str,
    seed: int = DEFAULT_SEED,
    keyframes: Iterable[int] | Literal["all"] = (),
    *,
    landmark_keyframes: bool = True,
) -> dict[str, bytes]:
    """Every file of the world, by POSIX path relative to the world folder. Images are
    rendered for the keyframes landmarks refer to (unless `landmark_keyframes` is false)
    and for `keyframes` (keypose ids, or "all")."""
    plan = PLANS[kind]()
    rng = np.random.default_rng(seed)
    result = drive(plan, rng)
    count = result.truth.shape[0]
    chosen = set(range(count)) if keyframes == "all" else set(keyframes)
    unknown = sorted(k for k in chosen if not 0 <= k < count)
    if unknown:
        raise ValueError(f"the {kind} has no keypose {unknown[0]} (its ids are 0 to {count - 1})")
    rig = _Rig(plan, scene(plan, rng), result)
    placed = place_landmarks(plan, result, rig)
    grid, origin = rasterise(plan)
    files = {
        "world.toml": world_toml(plan, seed).encode(),
        "posegraph.g2o": g2o_text(result).encode(),
        "map.yaml": map_yaml("map.pgm", origin).encode(),
        "map.pgm": pgm_bytes(grid),
        "rig.yaml": rig_yaml(rig.cameras).encode(),
        "landmarks.yaml": landmarks_yaml(plan, seed, placed).encode(),
    }
    if landmark_keyframes:
        chosen |= {mark.keyframe for mark in placed}
    for keyframe in sorted(chosen):
        for index, camera in enumerate(rig.cameras):
            image = shade(rig.scene, rig.trace(keyframe, index))
            files[keyframe_path(keyframe, camera)] = jpeg(image)
    return files
