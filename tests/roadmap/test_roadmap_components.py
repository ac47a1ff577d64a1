"""Component numbering: by the smallest vertex id, zero-length edges connect."""

from __future__ import annotations

import numpy as np

from navlang.roadmap.build import build_from_arrays
from navlang.roadmap.components import components
from navlang.world.settings import RoadmapParams


def test_numbered_by_smallest_id() -> None:
    ids = [9, 4, 7, 1, 3]
    positions = [(0, 0, 0), (0, 0, 0), (10, 0, 0), (20, 0, 0), (20, 1, 0)]
    roadmap = build_from_arrays(ids, positions, [], RoadmapParams(k=2, radius=1.5))
    labels, sizes = components(roadmap)
    by_id = dict(zip(ids, labels.tolist(), strict=True))
    # {1, 3} holds the smallest id, then {4, 9} (joined by a zero-length edge), then {7}.
    assert by_id == {1: 0, 3: 0, 4: 1, 9: 1, 7: 2}
    assert sizes == [2, 2, 1]


def test_empty() -> None:
    labels, sizes = components(build_from_arrays([], np.zeros((0, 3)), [], RoadmapParams()))
    assert labels.size == 0 and sizes == []
