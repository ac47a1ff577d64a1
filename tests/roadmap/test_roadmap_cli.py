"""`navlang roadmap`: report, JSON, exports, world discovery and errors, on a tiny world."""

from __future__ import annotations

import io
import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from navlang.cli import main
from navlang.cli.roadmap import Progress

GOLDEN = Path(__file__).parent / "golden"

# Two corridors joined at one end: nodes 0..5 along y = 0.5, nodes 10..15 along y = 1.5, a
# wall between them except near x = 0; node 20 stands alone far away.
CORRIDOR = [(0.5 * i + 0.25, 0.5) for i in range(6)]
UPPER = [(0.5 * i + 0.25, 1.5) for i in range(6)]


def g2o() -> str:
    lines = []
    nodes = [*zip(range(6), CORRIDOR, strict=True), *zip(range(10, 16), UPPER, strict=True)]
    nodes.append((20, (9.0, 9.0)))
    for vid, (x, y) in nodes:
        lines.append(f"VERTEX_SE2 {vid} {x} {y} 0")
    info = "1 0 0 1 0 1"
    chain = [(i, i + 1) for i in range(5)] + [(i, i + 1) for i in range(10, 15)] + [(0, 10)]
    for a, b in [*chain, (3, 3), (1, 0)]:
        lines.append(f"EDGE_SE2 {a} {b} 0 0 0 {info}")
    return "\n".join(lines) + "\n"


def make_world(
    folder: Path, *, with_map: bool = True, landmarks: dict[str, int] | None = None
) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "posegraph.g2o").write_text(g2o())
    chosen = landmarks or {"door": 0, "exit": 15}
    entries = "\n".join(f"  {name}:\n    node: {node}" for name, node in chosen.items())
    (folder / "landmarks.yaml").write_text(f"landmarks:\n{entries}\n")
    toml = '[world]\nposegraph = "posegraph.g2o"\nlandmarks = "landmarks.yaml"\n'
    if with_map:
        # 10 m x 10 m at 0.1 m; a wall along y in [0.9, 1.1] for x >= 0.8.
        image = np.full((100, 100), 254, dtype=np.uint8)
        image[100 - 11 : 100 - 9, 8:] = 0  # image rows count from the top
        cv2.imwrite(str(folder / "map.pgm"), image)
        (folder / "map.yaml").write_text(
            "image: map.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
        )
        toml += 'map = "map.yaml"\n'
    (folder / "world.toml").write_text(toml + "\n[roadmap]\nk = 5\nradius = 1.2\n")
    return folder / "world.toml"


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_text_report(tmp_path, monkeypatch, capsys, golden) -> None:
    make_world(tmp_path / "w")
    monkeypatch.chdir(tmp_path / "w")
    code, out, err = run(capsys, "roadmap")
    assert code == 0, err
    golden.check(GOLDEN / "tiny.txt", out)
    # Node 20 is alone: the landmarks are fine (one component), no W401.
    assert "W401" not in err


def test_json_report(tmp_path, monkeypatch, capsys, golden) -> None:
    make_world(tmp_path / "w")
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "roadmap", "--world", "w", "--format", "json")
    assert code == 0, err
    report = json.loads(out)
    assert report["nodes"] == 13
    assert report["edges"] == sum(report["edges_by_kind"].values())
    assert report["components"] == [12, 1]
    assert report["landmarks"] == {
        "door": {"node": 0, "component": 0},
        "exit": {"node": 15, "component": 0},
    }
    assert report["dropped_by_collision_check"] > 0
    assert report["self_loops_dropped"] == 1 and report["duplicate_pose_graph_edges_merged"] == 1
    assert report["pose_graph_edges_through_obstacles"] == 0
    assert report["world"] == "w/world.toml"
    golden.check(GOLDEN / "tiny.json", out)


def test_without_the_map_nothing_is_dropped(tmp_path, capsys) -> None:
    world = make_world(tmp_path / "w", with_map=False)
    code, out, _ = run(capsys, "roadmap", "--world", str(world.parent), "--format", "json")
    report = json.loads(out)
    assert code == 0 and report["collision_check"] == "off (no map)"
    assert report["dropped_by_collision_check"] == 0


def test_landmarks_in_two_components_warn(tmp_path, capsys) -> None:
    world = make_world(tmp_path / "w", landmarks={"door": 0, "far": 20})
    code, _, err = run(capsys, "roadmap", "--world", str(world))
    assert code == 0
    assert "warning[W401]: the landmarks sit in 2 separate roadmap components" in err
    assert "component 1: `far`" in err


def test_geojson_export(tmp_path, capsys) -> None:
    world = make_world(tmp_path / "w")
    target = tmp_path / "out" / "graph.geojson"
    target.parent.mkdir()
    code, out, err = run(
        capsys, "roadmap", "--world", str(world), "--export", str(target), "--format", "json"
    )
    assert code == 0, err
    report = json.loads(out)
    data = json.loads(target.read_text())
    assert data["type"] == "FeatureCollection"
    points = [f for f in data["features"] if f["geometry"]["type"] == "Point"]
    lines = [f for f in data["features"] if f["geometry"]["type"] == "LineString"]
    node_ids = [p["properties"]["id"] for p in points]
    assert node_ids == [0, 1, 2, 3, 4, 5, 10, 11, 12, 13, 14, 15, 20]
    assert all(p["properties"]["frame"] == "map" for p in points)
    edge_ids = [e["properties"]["id"] for e in lines]
    assert edge_ids == list(range(21, 21 + 2 * report["edges"]))  # after the nodes, shared space
    directions = {(e["properties"]["startid"], e["properties"]["endid"]) for e in lines}
    assert len(directions) == len(lines) == 2 * report["edges"]
    assert all((b, a) in directions for a, b in directions)  # one LineString per direction
    where = {p["properties"]["id"]: p["geometry"]["coordinates"] for p in points}
    for e in lines:
        a, b = where[e["properties"]["startid"]], where[e["properties"]["endid"]]
        assert e["geometry"]["coordinates"] == [a, b]
        assert e["properties"]["cost"] == pytest.approx(np.hypot(a[0] - b[0], a[1] - b[1]))
        assert e["properties"]["metadata"]["kind"] in ("pose-graph", "added")
    first = target.read_bytes()
    run(capsys, "roadmap", "--world", str(world), "--export", str(target))
    assert target.read_bytes() == first


def test_ids_past_nav2s_range_point_at_the_pose_graph_line(tmp_path, capsys) -> None:
    world = make_world(tmp_path / "w", with_map=False)
    graph = world.parent / "posegraph.g2o"
    graph.write_text(graph.read_text().replace("VERTEX_SE2 20 ", "VERTEX_SE2 -7 "))
    target = tmp_path / "graph.geojson"
    code, _, err = run(capsys, "roadmap", "--world", str(world), "--export", str(target))
    assert code == 1 and not target.exists()
    assert "error[E403]" in err
    assert f"--> {world.as_posix()}:2:13\n" in err
    assert "the vertex ids come from this pose graph" in err
    assert "vertex ids run from -7 to" in err


def test_a_roadmap_without_edges_is_no_nav2_route_graph(tmp_path, capsys) -> None:
    # Nav2's loader refuses such a file as malformed, so none is written.
    folder = tmp_path / "w"
    folder.mkdir()
    (folder / "pg.g2o").write_text("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 9 0 0\n")
    (folder / "world.toml").write_text('[world]\nposegraph = "pg.g2o"\n')
    target = tmp_path / "graph.geojson"
    code, _, err = run(capsys, "roadmap", "--world", str(folder), "--export", str(target))
    assert code == 1 and not target.exists()
    assert "error[E404]: the roadmap has no edges" in err and "2 nodes and no edge" in err


def test_dot_export(tmp_path, capsys) -> None:
    world = make_world(tmp_path / "w")
    target = tmp_path / "graph.dot"
    code, out, _ = run(capsys, "roadmap", "--world", str(world), "--export", str(target))
    assert code == 0 and f"wrote {target.as_posix()}" in out
    text = target.read_text()
    assert text.startswith("graph roadmap {") and '0 -- 1 [kind="pose-graph", length=0.5];' in text
    assert 'style="dashed"' in text


def test_no_world(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, "roadmap")
    assert code == 1 and "error[E402]: no `world.toml` in the current folder or any parent" in err


def test_bad_export_suffix_and_missing_world(tmp_path, capsys) -> None:
    world = make_world(tmp_path / "w")
    code, _, err = run(capsys, "roadmap", "--world", str(world), "--export", "x.png")
    assert code == 2 and "--export writes .geojson, .nav_graph.yaml or .dot files" in err
    code, _, err = run(capsys, "roadmap", "--world", str(tmp_path / "nowhere"))
    assert code == 2


def test_broken_world_is_exit_1(tmp_path, capsys) -> None:
    world = make_world(tmp_path / "w")
    (world.parent / "posegraph.g2o").write_text("VERTEX_SE2 0 1 2\n")
    code, _, err = run(capsys, "roadmap", "--world", str(world))
    assert code == 1 and "posegraph.g2o" in err and "Traceback" not in err


class FakeTerminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_only_on_a_terminal_after_a_second(monkeypatch) -> None:
    quiet = io.StringIO()
    bar = Progress(quiet)
    bar.start -= 10
    bar(0.5)
    bar.close()
    assert quiet.getvalue() == ""
    terminal = FakeTerminal()
    bar = Progress(terminal)
    bar(0.5)  # under a second: nothing yet
    assert terminal.getvalue() == ""
    bar.start -= 10
    bar(0.5)
    bar.close()
    assert "building roadmap [###############---------------]  50%" in terminal.getvalue()
    assert terminal.getvalue().endswith("\r\x1b[K")
