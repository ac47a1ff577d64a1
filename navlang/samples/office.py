"""The office: a 45-keypose lap of a loop corridor around six rooms (paper Sec. IV, Fig. 6a).

The corridor centre line is the rectangle (2, 2)–(17, 9.5); the robot drives it clockwise seen
from above, so every corner is a right turn. Landmarks sit where the shipped programs need
them: on the top corridor `sign` lies between `pillar` (left corridor) and `exit`, so `avoid
sign` on the way from `pillar` to `exit` forces the long way round; `corner` is the top-right
corner, reached from `exit` along the top corridor, where a right turn leads down the right
corridor.
"""

from __future__ import annotations

from navlang.samples.plan import CONCRETE, WALL, Box, FloorPlan, LandmarkSpec, Leg, wall

CEILING = 2.6
DOOR_HEIGHT = 2.1


def _door(x0: float, x1: float, y: float, depth: float, material: str) -> list[Box]:
    """A closed door leaf in a wall opening across x0..x1 at wall line y, and the lintel."""
    half = depth / 2
    return [
        Box(x0, y - half - 0.02, x1, y + half + 0.02, 0.0, DOOR_HEIGHT, material),
        Box(x0, y - half, x1, y + half, DOOR_HEIGHT, CEILING, WALL),
    ]


def office() -> FloorPlan:
    boxes: list[Box] = []
    # Outer walls: the corridor's outside edge is x = 1 and 18, y = 1 and 10.5.
    boxes += wall(0.8, 0.9, 18.2, 0.9, 0.2, CEILING)
    boxes += wall(0.8, 10.6, 18.2, 10.6, 0.2, CEILING, gaps=((12.75, 13.65),))
    boxes += wall(0.9, 0.8, 0.9, 10.7, 0.2, CEILING)
    boxes += wall(18.1, 0.8, 18.1, 10.7, 0.2, CEILING)
    # The block of six rooms inside the loop (x 3..16, y 3..8.5); open doorways and one door.
    boxes += wall(
        3.0, 3.075, 16.0, 3.075, 0.15, CEILING, gaps=((5.0, 5.9), (8.35, 9.25), (13.5, 14.4))
    )
    boxes += wall(
        3.0, 8.425, 16.0, 8.425, 0.15, CEILING, gaps=((4.5, 5.4), (9.5, 10.4), (14.0, 14.9))
    )
    boxes += wall(3.075, 3.0, 3.075, 8.5, 0.15, CEILING)
    boxes += wall(15.925, 3.0, 15.925, 8.5, 0.15, CEILING)
    boxes += wall(7.5, 3.15, 7.5, 8.35, 0.1, CEILING)
    boxes += wall(11.5, 3.15, 11.5, 8.35, 0.1, CEILING)
    boxes += wall(3.15, 5.75, 15.85, 5.75, 0.1, CEILING)
    # A column at the top-right inner corner: without it the roadmap would cut that corner,
    # and `right at corner` could turn straight back into the top corridor.
    boxes.append(Box(15.6, 8.15, 16.45, 9.05, 0.0, CEILING, CONCRETE))
    # Landmarks.
    boxes += _door(8.35, 9.25, 3.075, 0.15, "door")
    boxes += _door(12.75, 13.65, 10.6, 0.2, "exit")
    boxes.append(Box(1.0, 8.0, 1.4, 8.4, 0.0, CEILING, "pillar"))
    boxes.append(Box(7.6, 10.44, 8.4, 10.5, 1.2, 1.6, "sign"))
    boxes.append(Box(17.5, 10.0, 18.0, 10.5, 0.0, CEILING, "corner"))
    return FloorPlan(
        name="office",
        boxes=tuple(boxes),
        start=(2.0, 2.0),
        legs=(Leg(2.0, 9.5, 7), Leg(17.0, 9.5, 15), Leg(17.0, 2.0, 8), Leg(3.0, 2.0, 14)),
        landmarks=(
            LandmarkSpec("door", "office door", (10.0, 2.0)),
            LandmarkSpec("pillar", "pillar", (2.0, 7.36)),
            LandmarkSpec("sign", "fire safety sign", (7.0, 9.5)),
            LandmarkSpec("exit", "exit door", (12.0, 9.5)),
            LandmarkSpec("corner", "corner cabinet", (17.0, 9.5)),
        ),
        interior=(1.0, 1.0, 18.0, 10.5),
        ceiling=CEILING,
        camera_height=1.0,
        closure_radius=1.05,
        loop_closures_min_gap=10,
    )
