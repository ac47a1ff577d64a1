"""The route export read by the rules of Nav2's own loader (nav2_route's
`GeoJsonGraphFileLoader`, ported below): nodes are Point features, edges LineString or
MultiLineString ones, both must exist; node `id`, edge `id`, `startid`, `endid` are unsigned
32-bit integers, edge ends must be nodes; metadata holds numbers, booleans, strings, arrays of
them and nested objects. Beyond the loader: ids are unique across nodes and edges, `cost` is
the planar length between the written points, landmark nodes carry their names, edges say
where they came from and what the collision check judged, and `crs` is Nav2's."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest

from navlang.cli import main
from tests.wall_world import CROSSING, write_wall_world

ROOT = Path(__file__).resolve().parents[2]
SAMPLE_GRAPH = ROOT.parent / "shared" / "schemas" / "nav2" / "sample_graph.geojson"
UINT32 = 2**32 - 1


def _unsigned(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and 0 <= value <= UINT32


def _metadata_ok(value: Any) -> bool:
    """convertMetaDataFromJson: objects recurse; arrays hold primitives; else a primitive."""
    if isinstance(value, dict):
        return all(isinstance(k, str) and _metadata_ok(v) for k, v in value.items())
    if isinstance(value, list):
        return all(isinstance(v, int | float | bool | str) for v in value)
    return isinstance(value, int | float | bool | str)


def load_graph(text: str) -> tuple[dict[int, dict[str, Any]], list[dict[str, Any]]]:
    """What the loader accepts, as (nodes by id, edges); AssertionError where it would fail."""
    features = json.loads(text)["features"]
    nodes, edges = [], []
    for feature in features:
        kind = feature["geometry"]["type"]
        if kind == "Point":
            nodes.append(feature)
        elif kind in ("LineString", "MultiLineString"):
            edges.append(feature)
    assert nodes and edges, "the graph is malformed: no nodes or no edges"
    by_id: dict[int, dict[str, Any]] = {}
    for node in nodes:
        props = node["properties"]
        assert _unsigned(props["id"]), props
        x, y = node["geometry"]["coordinates"][:2]
        assert all(isinstance(c, float | int) and math.isfinite(c) for c in (x, y))
        assert isinstance(props.get("frame", ""), str)
        assert _metadata_ok(props.get("metadata", {}))
        by_id[props["id"]] = node
    for edge in edges:
        props = edge["properties"]
        assert all(_unsigned(props[key]) for key in ("id", "startid", "endid")), props
        assert props["startid"] in by_id and props["endid"] in by_id, "end id does not exist"
        assert isinstance(props.get("cost", 0.0), float | int)
        assert _metadata_ok(props.get("metadata", {}))
    return by_id, edges


def _export(world: Path, out: Path, capsys: pytest.CaptureFixture[str]) -> str:
    assert main(["roadmap", "--world", str(world), "--export", str(out)]) == 0
    capsys.readouterr()
    return out.read_text(encoding="utf-8")


def _check_shape(text: str) -> tuple[dict[int, dict[str, Any]], list[dict[str, Any]]]:
    nodes, edges = load_graph(text)
    ids = [*nodes, *(e["properties"]["id"] for e in edges)]
    assert len(ids) == len(set(ids)), "nodes and edges share one id space"
    assert len(nodes) == len(json.loads(text)["features"]) - len(edges)  # no repeated node ids
    for edge in edges:
        props = edge["properties"]
        (x1, y1), (x2, y2) = (
            nodes[props[k]]["geometry"]["coordinates"] for k in ("startid", "endid")
        )
        assert edge["geometry"]["coordinates"] == [[x1, y1], [x2, y2]]
        assert props["cost"] == pytest.approx(math.hypot(x2 - x1, y2 - y1), rel=1e-12, abs=1e-15)
        assert props["metadata"]["kind"] in ("pose-graph", "added")
        assert props["metadata"]["collision"] in ("free", "blocked", "unchecked")
    for node_id, node in nodes.items():
        assert node["properties"]["metadata"]["vertex"] == node_id
    return nodes, edges


@pytest.mark.parametrize("world", ["office", "garage"])
def test_the_sample_worlds_load_with_their_landmarks_named(
    world: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = ROOT / "programs" / world
    text = _export(folder, tmp_path / "route.geojson", capsys)
    nodes, edges = _check_shape(text)
    import yaml  # the landmark file, read independently of navlang

    landmarks = yaml.safe_load((folder / "landmarks.yaml").read_text(encoding="utf-8"))
    for name, entry in landmarks["landmarks"].items():
        node = nodes[entry.get("node", entry.get("keyframe"))]
        assert name in node["properties"]["metadata"]["landmarks"]
        assert node["properties"]["name"] == node["properties"]["metadata"]["landmark"]
    named = sum(1 for n in nodes.values() if "name" in n["properties"])
    assert named == len({e.get("node", e.get("keyframe")) for e in landmarks["landmarks"].values()})
    # A world with a map and the check on: every edge is free (none crosses in the samples).
    assert {e["properties"]["metadata"]["collision"] for e in edges} == {"free"}


def test_an_edge_through_a_wall_is_marked_blocked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = write_wall_world(tmp_path / "w").parent
    _, edges = _check_shape(_export(world, tmp_path / "route.geojson", capsys))
    blocked = {
        (e["properties"]["startid"], e["properties"]["endid"])
        for e in edges
        if e["properties"]["metadata"]["collision"] == "blocked"
    }
    assert blocked == {CROSSING, CROSSING[::-1]}


def test_without_a_map_edges_are_unchecked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = write_wall_world(tmp_path / "w").parent
    toml = world / "world.toml"
    toml.write_text(toml.read_text(encoding="utf-8").replace('map = "map.yaml"\n', ""), "utf-8")
    _, edges = _check_shape(_export(world, tmp_path / "route.geojson", capsys))
    assert {e["properties"]["metadata"]["collision"] for e in edges} == {"unchecked"}


def test_crs_is_the_one_nav2s_sample_graphs_carry(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    if not SAMPLE_GRAPH.is_file():
        pytest.skip("../shared/schemas is not present")
    sample = json.loads(SAMPLE_GRAPH.read_text(encoding="utf-8"))
    load_graph(SAMPLE_GRAPH.read_text(encoding="utf-8"))  # the ported rules accept Nav2's own
    text = _export(ROOT / "programs" / "office", tmp_path / "route.geojson", capsys)
    assert json.loads(text)["crs"] == sample["crs"]
    assert (
        main(
            [
                "compile",
                str(ROOT / "programs/office/mcs1.nav"),
                "--format",
                "geojson",
                "-o",
                str(tmp_path / "p.geojson"),
            ]
        )
        == 0
    )
    assert json.loads((tmp_path / "p.geojson").read_text(encoding="utf-8"))["crs"] == sample["crs"]
