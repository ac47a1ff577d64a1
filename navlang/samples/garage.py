"""The garage: a 181-keypose drive through a 40 m × 22 m parking level (paper Sec. IV, Fig. 6b).

Driving lanes run along y = 3, 11, 19 and x = 3, 20, 37 between two rows of concrete pillars
(y = 7 and 15); the robot keeps 0.5 m right of a lane's centre, so lanes driven both ways get
two tracks 1 m apart (joined by loop closures and by the roadmap's added edges). A stepped ramp
leads up in the west, a plant room stands in the north pillar row. One pillar is painted (the
`pillar` landmark); `sign` hangs on the east wall, `object` is a crate in a parking bay.
"""

from __future__ import annotations

from navlang.samples.plan import CONCRETE, CURB, WALL, Box, FloorPlan, LandmarkSpec, Leg, wall

CEILING = 3.0
PILLAR_COLUMNS = (6.0, 11.0, 16.0, 24.0, 29.0, 34.0)
PILLAR_ROWS = (7.0, 15.0)
PAINTED_PILLAR = (29.0, 15.0)
PLANT_ROOM = (22.5, 14.2, 26.5, 15.8)


def _pillars() -> list[Box]:
    boxes = []
    for y in PILLAR_ROWS:
        for x in PILLAR_COLUMNS:
            if PLANT_ROOM[0] <= x <= PLANT_ROOM[2] and PLANT_ROOM[1] <= y <= PLANT_ROOM[3]:
                continue
            material = "pillar" if (x, y) == PAINTED_PILLAR else CONCRETE
            boxes.append(Box(x - 0.3, y - 0.3, x + 0.3, y + 0.3, 0.0, CEILING, material))
    return boxes


def _ramp() -> list[Box]:
    """Four steps rising to the west over x 0..4.2, y 5.2..8.8, with a curb on the south."""
    steps = [
        Box(4.2 - (i + 1) * 1.05, 5.2, 4.2 - i * 1.05, 8.8, 0.0, 0.15 * (i + 1), "ramp")
        for i in range(4)
    ]
    return [*steps, Box(0.0, 5.0, 4.2, 5.2, 0.0, 1.0, CURB)]


def garage() -> FloorPlan:
    boxes: list[Box] = []
    boxes += wall(-0.3, -0.15, 40.3, -0.15, 0.3, CEILING)
    boxes += wall(-0.3, 22.15, 40.3, 22.15, 0.3, CEILING)
    boxes += wall(-0.15, -0.3, -0.15, 22.3, 0.3, CEILING)
    boxes += wall(40.15, -0.3, 40.15, 22.3, 0.3, CEILING)
    boxes += _pillars()
    boxes.append(Box(*PLANT_ROOM, 0.0, CEILING, WALL))
    boxes += _ramp()
    boxes.append(Box(39.94, 10.0, 40.0, 11.0, 1.4, 2.0, "sign"))
    boxes.append(Box(13.0, 12.2, 13.8, 13.0, 0.0, 0.8, "object"))
    return FloorPlan(
        name="garage",
        boxes=tuple(boxes),
        start=(3.0, 2.5),
        legs=(
            Leg(37.5, 2.5, 35),
            Leg(37.5, 19.5, 17),
            Leg(2.5, 19.5, 35),
            Leg(2.5, 10.5, 9),
            Leg(36.5, 10.5, 34),
            Leg(36.5, 3.5, 7),
            Leg(20.5, 3.5, 16),
            # 14 segments, not 15: keyposes stay clear of the y = 10.5 track where they cross.
            Leg(20.5, 18.5, 14),
            Leg(33.0, 18.5, 13),
        ),
        landmarks=(
            LandmarkSpec("ramp", "ramp up", (2.5, 10.5)),
            LandmarkSpec("pillar", "painted pillar", (28.0, 18.5)),
            LandmarkSpec("sign", "level sign", (36.5, 10.5)),
            LandmarkSpec("object", "crate", (12.5, 10.5)),
        ),
        interior=(0.0, 0.0, 40.0, 22.0),
        ceiling=CEILING,
        camera_height=1.0,
        closure_radius=1.05,
        loop_closures_min_gap=10,
    )
