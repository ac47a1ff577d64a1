"""The Open-RMF outputs against their real consumers: the task request validated with the RMF
JSON schemas (../shared/schemas/rmf, never copied into the project; every `$ref` resolved from
those files, never over the network), and the navigation graph read by a port of the rules of
`rmf_fleet_adapter`'s `parse_graph.cpp` (open-rmf/rmf_ros2,
rmf_fleet_adapter/src/rmf_fleet_adapter/agv/parse_graph.cpp)."""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from jsonschema import Draft202012Validator  # type: ignore[import-untyped]
from referencing import Registry, Resource
from ruamel.yaml import YAML

from navlang.cli import main

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "compile"
# Open-RMF's schemas, third-party files (see ../shared/schemas/SOURCES.md).
SCHEMAS = ROOT.parent / "shared" / "schemas" / "rmf"


# --- the schemas, resolved locally -------------------------------------------------------------


def _registry() -> Registry:
    resources = []
    for path in sorted(SCHEMAS.glob("*.json")):
        schema = json.loads(path.read_text(encoding="utf-8"))
        resources.append((schema["$id"], Resource.from_contents(schema)))

    def refuse(uri: str) -> Resource:
        raise AssertionError(f"a schema reference left the local folder: {uri}")

    return Registry(retrieve=refuse).with_resources(resources)  # type: ignore[call-arg]


def _validator(name: str) -> Draft202012Validator:
    if not SCHEMAS.is_dir():
        pytest.skip(
            "../shared/schemas/rmf is not present: the Open-RMF schemas are read from there"
        )
    schema = json.loads((SCHEMAS / name).read_text(encoding="utf-8"))
    return Draft202012Validator(schema, registry=_registry())


def validate_task(task: dict[str, Any]) -> None:
    """The request and, as a fleet adapter would, each description against its category's
    schema (compose -> phases -> sequence -> go_to_place / perform_action)."""
    _validator("dispatch_task_request.json").validate(task)
    request = task["request"]
    assert request["category"] == "compose"
    _validator("task_description__compose.json").validate(request["description"])
    for phase in request["description"]["phases"]:
        activity = phase["activity"]
        assert activity["category"] == "sequence"
        _validator("event_description__sequence.json").validate(activity["description"])
        for step in activity["description"]["activities"]:
            schema = {
                "go_to_place": "event_description__go_to_place.json",
                "perform_action": "event_description__perform_action.json",
            }[step["category"]]
            _validator(schema).validate(step["description"])


def test_the_schemas_refuse_a_broken_task() -> None:
    good = {"type": "dispatch_task_request", "request": {"category": "compose", "description": {}}}
    _validator("dispatch_task_request.json").validate(good)
    with pytest.raises(Exception, match="is not one of"):
        _validator("dispatch_task_request.json").validate({**good, "type": "task"})
    action = {"category": "photo", "unix_millis_action_duration_estimate": 1.5}
    with pytest.raises(Exception, match="description"):
        _validator("event_description__perform_action.json").validate(action)


# --- the navigation graph reader: parse_graph.cpp's rules --------------------------------------


class GraphError(Exception):
    pass


def _as_double(node: Any, what: str) -> float:
    if isinstance(node, bool) or not isinstance(node, int | float):
        raise GraphError(f"{what} is not a number: {node!r}")
    return float(node)


def _as_bool(node: Any, what: str) -> bool:
    if not isinstance(node, bool):
        raise GraphError(f"{what} is not a boolean: {node!r}")
    return node


def _as_index(node: Any, what: str) -> int:
    if isinstance(node, bool) or not isinstance(node, int) or node < 0:
        raise GraphError(f"{what} is not a vertex index: {node!r}")
    return node


def read_nav_graph(text: str) -> dict[str, Any]:
    """What `parse_graph` makes of the file: waypoints (level, x, y), names -> index, lanes.
    Raises GraphError where parse_graph throws (or where yaml-cpp's `as<T>` would)."""
    data = YAML(typ="safe").load(text)
    if not isinstance(data, dict):
        raise GraphError("not a YAML map")
    for table in ("lifts", "doors"):  # optional (only a message when missing), maps when given
        if table in data and not isinstance(data[table], dict):
            raise GraphError(f"[{table}] is not a map")
    if data.get("lifts"):
        raise GraphError("lifts are not expected from navlang")
    levels = data.get("levels")
    if levels is None:
        raise GraphError("missing the [levels] key")
    if not isinstance(levels, dict):
        raise GraphError("the [levels] key does not point to a map")
    waypoints: list[tuple[str, float, float]] = []
    keys: dict[str, int] = {}
    lanes: list[tuple[int, int]] = []
    vnum = 0
    for level, body in levels.items():
        level_name = str(level)
        vertices = (body or {}).get("vertices") or []
        for vertex in vertices:
            x = _as_double(vertex[0], "vertex x")
            y = _as_double(vertex[1], "vertex y")
            waypoints.append((level_name, x, y))
            options = vertex[2] if len(vertex) > 2 else {}
            if not isinstance(options, dict):
                raise GraphError("vertex options are not a map")
            name = options.get("name")
            if name is not None:
                if not isinstance(name, str):
                    raise GraphError(f"vertex name is not a string: {name!r}")
                if name:
                    if name in keys:
                        raise GraphError(f"Duplicated waypoint name [{name}]")
                    keys[name] = len(waypoints) - 1
            for flag in ("is_parking_spot", "is_holding_point", "is_passthrough_point"):
                if flag in options:
                    _as_bool(options[flag], flag)
            if "is_charger" in options:
                _as_bool(options["is_charger"], "is_charger")
            if options.get("lift"):
                raise GraphError("a vertex in a lift, but the graph gives no lifts")
            if "merge_radius" in options:
                _as_double(options["merge_radius"], "merge_radius")
        for lane in (body or {}).get("lanes") or []:
            options = lane[2] if len(lane) > 2 else {}
            if not isinstance(options, dict):
                raise GraphError("lane options are not a map")
            constraint = options.get("orientation_constraint")
            if constraint is not None and constraint not in ("forward", "backward"):
                raise GraphError(f"Unrecognized orientation constraint label [{constraint}]")
            begin = _as_index(lane[0], "lane start") + vnum
            end = _as_index(lane[1], "lane end") + vnum
            if begin >= len(waypoints) or end >= len(waypoints):
                raise GraphError(f"lane [{begin}, {end}] names a waypoint that does not exist")
            if "speed_limit" in options:
                _as_double(options["speed_limit"], "speed_limit")
            lanes.append((begin, end))
        vnum = len(waypoints)
    return {"waypoints": waypoints, "keys": keys, "lanes": lanes}


def test_the_reader_refuses_what_parse_graph_refuses() -> None:
    ok = "levels:\n  L1:\n    vertices:\n      - [0, 0, {name: a}]\n      - [1, 0, {}]\n"
    assert read_nav_graph(ok + "    lanes:\n      - [0, 1, {}]\n")["keys"] == {"a": 0}
    bad = [
        "lifts: {}\n",
        "levels: [1, 2]\n",
        ok.replace("{}", "{name: a}"),
        ok + "    lanes:\n      - [0, 2, {}]\n",
        ok + "    lanes:\n      - [0, -1, {}]\n",
        ok + "    lanes:\n      - [0, 1, {orientation_constraint: sideways}]\n",
        ok.replace("[1, 0", '["x", 0'),
        ok.replace("{}", "{is_charger: 3}"),
    ]
    for text in bad:
        with pytest.raises(GraphError):
            read_nav_graph(text)


# --- navlang's outputs ------------------------------------------------------------------------


def _places(task: dict[str, Any]) -> Iterator[str]:
    for phase in task["request"]["description"]["phases"]:
        for step in phase["activity"]["description"]["activities"]:
            if step["category"] == "go_to_place":
                yield step["description"]["waypoint"]


def _compile_task(golden_tree: Path) -> str:
    program = "world/programs/round2.nav"
    assert main(["compile", program, "--format", "rmf-task", "-o", "task.json"]) == 0
    return (golden_tree / "task.json").read_text(encoding="utf-8")


def test_the_rmf_task_is_valid_against_rmfs_schemas(golden_tree: Path) -> None:
    validate_task(json.loads(_compile_task(golden_tree)))


def test_rmf_task_and_nav_graph(golden_tree: Path, golden) -> None:  # type: ignore[no-untyped-def]
    text = _compile_task(golden_tree)
    golden.check(GOLDEN / "rmf" / "round2.rmf-task.json", text)
    task = json.loads(text)

    assert main(["roadmap", "--world", "world", "--export", "world.nav_graph.yaml"]) == 0
    graph_text = (golden_tree / "world.nav_graph.yaml").read_text(encoding="utf-8")
    golden.check(GOLDEN / "rmf" / "world.nav_graph.yaml", graph_text)
    graph = read_nav_graph(graph_text)
    keys, lanes = graph["keys"], set(graph["lanes"])
    # Every vertex is named, landmarks by their own names; every lane runs both ways.
    assert len(keys) == len(graph["waypoints"])
    assert {"door", "corner", "exit", "north", "south", "island"} <= set(keys)
    assert all((b, a) in lanes for a, b in lanes)

    # Every place of the task is a vertex, and each go_to_place is one lane from the last, so
    # RMF drives navlang's path and not a route of its own.
    places = list(_places(task))
    assert set(places) <= set(keys)
    for a, b in itertools.pairwise(places):
        assert a == b or (keys[a], keys[b]) in lanes, (a, b)
    path = json.loads((GOLDEN / "world" / "programs" / "round2.path.json").read_text())
    assert len(places) == len(path["waypoints"])

    actions = [
        step["description"]
        for phase in task["request"]["description"]["phases"]
        for step in phase["activity"]["description"]["activities"]
        if step["category"] == "perform_action"
    ]
    assert [(a["category"], a["unix_millis_action_duration_estimate"]) for a in actions] == [
        ("wait", 2000),
        ("take_photo", 3000),
        ("open door", 5000),
        ("wait", 30000),
    ]


def test_rmf_outputs_need_the_map_plane(golden_tree: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    toml = golden_tree / "world" / "world.toml"
    toml.write_text(toml.read_text().replace("[world]\n", '[world]\nup = "y"\n'))
    assert main(["compile", "world/programs/tour.nav", "--format", "rmf-task", "-o", "t.json"]) == 1
    assert "error[E340]" in capsys.readouterr().err
    assert main(["roadmap", "--world", "world", "--export", "g.nav_graph.yaml"]) == 1
    assert "error[E340]" in capsys.readouterr().err
    assert not (golden_tree / "t.json").exists() and not (golden_tree / "g.nav_graph.yaml").exists()
