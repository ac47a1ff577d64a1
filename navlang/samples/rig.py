"""The robot's camera rig: six synchronised 960×600 pinhole cameras in a ring, 60° apart, as
on the paper's robot (Sec. IV-A), written as `rig.yaml`.

Camera 0 looks along the robot's heading; camera i is turned 60°·i clockwise seen from above,
so left to right in a panorama they come in index order. All optical centres coincide (no
parallax between cameras), 1 m above the floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

WIDTH = 960
HEIGHT = 600
FOCAL = 520.0  # pixels: 85° horizontal field of view, so neighbours overlap by 25°
COUNT = 6


@dataclass(frozen=True)
class RingCamera:
    name: str
    yaw: float  # radians clockwise from the robot's heading, seen from above
    width: int = WIDTH
    height: int = HEIGHT
    fx: float = FOCAL
    fy: float = FOCAL
    cx: float = (WIDTH - 1) / 2  # pixel centres at integer coordinates
    cy: float = (HEIGHT - 1) / 2


def ring() -> tuple[RingCamera, ...]:
    return tuple(RingCamera(f"cam{i}", math.radians(360.0 / COUNT * i)) for i in range(COUNT))


def rotation(camera: RingCamera) -> list[list[float]]:
    """R taking camera-0 coordinates (x right, y down, z forward) into this camera's: a turn
    by `yaw` about the shared down axis."""
    c, s = math.cos(camera.yaw), math.sin(camera.yaw)
    return [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]]


def _number(value: float) -> str:
    rounded = round(value, 12) + 0.0  # + 0.0 turns -0.0 into 0.0
    return repr(rounded)


def _row(values: list[float]) -> str:
    return "[" + ", ".join(_number(v) for v in values) + "]"


def rig_yaml(cameras: tuple[RingCamera, ...]) -> str:
    lines = [
        "# Six synchronised pinhole cameras in a ring, 60 degrees apart; camera i is turned",
        "# 60*i degrees clockwise (seen from above) from camera 0, which looks ahead.",
        "# R, t take camera-0 coordinates (x right, y down, z forward) into camera i's.",
        "cameras:",
    ]
    for camera in cameras:
        rows = rotation(camera)
        lines += [
            f"  - name: {camera.name}",
            f"    width: {camera.width}",
            f"    height: {camera.height}",
            f"    K: {_row([camera.fx, camera.fy, camera.cx, camera.cy])}",
            f"    R: [{', '.join(_row(r) for r in rows)}]",
            "    t: [0.0, 0.0, 0.0]",
        ]
    return "\n".join(lines) + "\n"
