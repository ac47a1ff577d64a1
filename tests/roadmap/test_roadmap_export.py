"""Exports and report warnings at the edges of their ranges."""

from __future__ import annotations

import json

import numpy as np
import pytest

from navlang.diagnostics import DiagnosticError
from navlang.roadmap.build import build_from_arrays
from navlang.roadmap.export import DOT_MAX_NODES, dot, nav2_geojson, too_big_for_dot
from navlang.roadmap.report import report_warnings
from navlang.world.settings import RoadmapParams


def small(ids):
    positions = [(float(i), -0.0, 0.0) for i in range(len(ids))]
    return build_from_arrays(ids, positions, [(ids[0], ids[1])], RoadmapParams(k=1, radius=1.5))


def test_ids_must_fit_nav2() -> None:
    for ids in ([-1, 0, 1], [0, 1, 2**32 - 3]):
        with pytest.raises(DiagnosticError) as caught:
            nav2_geojson(small(ids), "map")
        assert caught.value.diagnostics[0].code == "E403"
    # The largest that fits: two edges, four entries after node id 2**32 - 5.
    text = nav2_geojson(small([0, 1, 2**32 - 5]), "map")
    ids = [f["properties"]["id"] for f in json.loads(text)["features"]]
    assert ids[-1] == 2**32 - 1 and len(set(ids)) == len(ids)


def test_no_negative_zero_and_frame_escaped() -> None:
    text = nav2_geojson(small([0, 1, 2]), 'odom "x"')
    assert "-0.0" not in text
    assert json.loads(text)["features"][0]["properties"]["frame"] == 'odom "x"'


def test_dot_size_limit() -> None:
    n = DOT_MAX_NODES + 1
    big = build_from_arrays(np.arange(n), np.zeros((n, 3)), [], RoadmapParams(k=0))
    assert too_big_for_dot(big) and not too_big_for_dot(small([0, 1, 2]))
    assert dot(small([0, 1, 2])).count(" -- ") == 2


def test_obstacle_warning() -> None:
    report = {"landmarks": {}, "pose_graph_edges_through_obstacles": 3, "world": "w/world.toml"}
    (found,) = report_warnings(report, None)
    assert found.code == "W402" and found.message == "3 pose-graph edges cross obstacles of the map"
    assert report_warnings({**report, "pose_graph_edges_through_obstacles": 0}, None) == []
