"""Long-run fuzzing of `navlang check` and `navlang compile`, in-process.

    python benchmarks/fuzz.py --count 100000 --seed 1 [--findings DIR] [--kinds program,g2o]

Each input is one of KINDS: a generated program, a mutated program or motion-graph JSON, or a
world whose pose graph, map YAML, map image, landmark file or `world.toml` is mutated (from
the office sample world) or generated from scratch (random pose graphs, landmarks, roadmap and
turn settings, maps). Every input goes through `navlang.cli.main` exactly as the command line
runs it (`check` and `compile --debug`, the path in a random format). Anything but exit 0 or 1
with diagnostics (an internal error, a traceback, an exception escaping `main`) is a finding:
its input is saved under --findings with the traceback, and the run goes on. Inputs slower
than --slow seconds are listed too. Deterministic for a given --seed; `--replay SEED:INDEX`
re-runs one input. tests/hardening/test_hardening_fuzz.py runs the same generators, bounded,
under hypothesis.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import random
import re
import shutil
import signal
import stat
import string
import sys
import tempfile
import time
import traceback
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OFFICE = ROOT / "programs" / "office"
WORLD_FILES = ("world.toml", "posegraph.g2o", "map.yaml", "map.pgm", "landmarks.yaml", "rig.yaml")
LANDMARKS = ("door", "pillar", "sign", "exit", "corner")
KEYWORDS = ("start", "at", "go", "to", "stop", "left", "right", "avoid", "loop", "within", "m")
PATH_FORMATS = ("json", "csv", "geojson", "nav2-yaml", "ros-path")

NUMBERS = (
    "0", "1", "2", "3", "-1", "0.5", "2.5", "1.0", "007", "10", "100000", "1000000000",
    "99999999999999999999", "0.0000001", "1e3", "nan", "inf", "-0",
)  # fmt: skip
TOKENS = {
    "program": (
        *KEYWORDS, *LANDMARKS, "<", ">", ";", "\n", "#", '"', " ", "\t", "\r", "\x00",
        "\ufeff", "é", "€", "\u202e", "𝔘", "\x7f", *NUMBERS,
    ),
    "g2o": (
        "VERTEX_SE2", "VERTEX_SE3:QUAT", "EDGE_SE2", "EDGE_SE3:QUAT", "FIX", "#", "\n", " ",
        "\t", *NUMBERS, "1e400", "-1e400", "0x10", "1,5", "\x00",
    ),
    "yaml": (
        ":", "-", "[", "]", "{", "}", ",", "'", '"', "&a", "*a", "!!str", "!!python/object",
        "?", "|", ">", "#", "\n", "  ", "\t", "~", "null", "true", "yes", "image", "mode",
        "resolution", "origin", "negate", "keyframe", "node", "camera", "bbox", "label",
        "landmarks", "cameras", "K", "R", "t", "width", "height", "trinary", "scale", "raw",
        *NUMBERS, "1e400", "<<: *a",
    ),
    "toml": (
        "[", "]", "[[", "]]", "=", '"', "'", "'''", '"""', ",", "#", "\n", " ", "{", "}",
        "true", "false", "posegraph", "map", "landmarks", "rig", "keyframes", "up",
        "map_from_world", "frame", "k", "radius", "collision_check", "robot_radius",
        "unknown_is_obstacle", "min_angle", "max_angle", "[world]", "[roadmap]", "[turns]",
        "posegraph_format", "tum", "kitti", "navlang-json", "-z", "y", *NUMBERS,
        "1979-05-27", "1e400",
    ),
    "json": (
        "{", "}", "[", "]", ",", ":", '"', "null", "true", "false", "nodes", "edges", "id",
        "kind", "source", "target", "span", "loops", "count", "entry", "format",
        "navlang.graph/1", *NUMBERS, "1e400", "\\u0000", "\\ud800",
    ),
    "image": (b"P5", b"P2", b"\n", b" ", b"255", b"65535", b"0", b"100000", b"\xff", b"\x00",
              b"#", b"\x89PNG\r\n\x1a\n", b"IHDR", b"IDAT", b"IEND"),
}  # fmt: skip


# -- generators -------------------------------------------------------------------------------


def name(rng: random.Random, landmarks: tuple[str, ...]) -> str:
    roll = rng.random()
    if roll < 0.95 and landmarks:
        plain = rng.choice(landmarks)
        return f'"{plain}"' if rng.random() < 0.05 else plain
    if roll < 0.97:
        return rng.choice(KEYWORDS)
    if roll < 0.985:
        return "".join(rng.choice(string.ascii_letters + "_-0") for _ in range(rng.randint(1, 9)))
    return rng.choice(['"a b"', '"ünïcode"', '"open', '""', '"x;y"', '"<>"', "é"])


def statement(rng: random.Random, landmarks: tuple[str, ...], depth: int, at: list[str]) -> str:
    """One statement; `at` holds the last target, so most turns are where the robot is."""
    kinds = ["go"] * 6 + ["avoid", "left", "right"] + ["start", "stop"] * (rng.random() < 0.1)
    if depth < 4:
        kinds += ["loop", "block"]
    kind = rng.choice(kinds)
    here = name(rng, landmarks)
    if kind in ("go", "start"):
        at[:] = [here]
        return f"go to {here}" if kind == "go" else f"start at {here}"
    if kind == "stop":
        return f"stop at {here}"
    if kind in ("left", "right"):
        return f"{kind} at {at[0] if at and rng.random() < 0.8 else here}"
    radius = ""
    if rng.random() < 0.5:
        radius = f" within {rng.choice(NUMBERS)}" + rng.choice(["", " m", "m"])
    if kind == "avoid":
        return f"avoid {here}{radius}"
    body = block(rng, landmarks, depth + 1, at)
    if kind == "block":
        return f"avoid {here}{radius} {body}"
    count = rng.choice(NUMBERS[:10]) if rng.random() < 0.9 else rng.choice(NUMBERS)
    return f"loop {count} {body}"


def block(rng: random.Random, landmarks: tuple[str, ...], depth: int, at: list[str]) -> str:
    inner = [statement(rng, landmarks, depth, at) for _ in range(rng.randint(0, 3))]
    return "< " + separator(rng).join(inner) + " >"


def separator(rng: random.Random) -> str:
    return rng.choice(["\n", "\n", "; ", ";", "\r\n", " ;\n", "\n\n", "  # note\n"])


def program(rng: random.Random, landmarks: tuple[str, ...] = LANDMARKS) -> str:
    """A mostly well-formed program over `landmarks` (sometimes unknown names, odd numbers,
    misplaced `start`/`stop`, deep nesting)."""
    lines = []
    at: list[str] = []
    if rng.random() < 0.9:
        at.append(name(rng, landmarks))
        lines.append(f"start at {at[0]}")
    lines += [statement(rng, landmarks, 0, at) for _ in range(rng.randint(0, 7))]
    if rng.random() < 0.6:
        lines.append(f"stop at {name(rng, landmarks)}")
    if rng.random() < 0.02:
        depth = rng.choice([150, 199, 200, 201, 400])
        lines.append("loop 1 < " * depth + "go to door" + " >" * depth)
    text = separator(rng).join(lines)
    return text + ("\n" if rng.random() < 0.9 else "")


def mutate(data: bytes, rng: random.Random, tokens: tuple[str | bytes, ...]) -> bytes:
    """One to six random edits: token insertions, deletions, duplications, byte noise,
    truncation, line swaps and repeats."""
    out = bytearray(data)
    for _ in range(rng.randint(1, 6)):
        at = rng.randint(0, len(out))
        op = rng.random()
        if op < 0.35:
            token = rng.choice(tokens)
            out[at:at] = token.encode("utf-8") if isinstance(token, str) else token
        elif op < 0.5:
            del out[at : at + rng.randint(1, 12)]
        elif op < 0.6:
            span = bytes(out[at : at + rng.randint(1, 40)])
            out[at:at] = span * rng.randint(1, 4)
        elif op < 0.7:
            out[at:at] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 4)))
        elif op < 0.78 and out:
            out[at - 1 if at else 0] = rng.choice(b"0123456789-. \n:x")
        elif op < 0.83:
            del out[at:]
        else:
            lines = bytes(out).split(b"\n")
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            if op < 0.92:
                lines[i], lines[j] = lines[j], lines[i]
            else:
                lines[i:i] = [lines[j]] * rng.randint(1, 3)
            out = bytearray(b"\n".join(lines))
    return bytes(out)


def generated_world(rng: random.Random) -> tuple[dict[str, bytes], tuple[str, ...]]:
    """A small random world from scratch: pose graph (SE2 or SE3, duplicates, self-loops,
    isolated vertices, huge or non-positive-definite information), landmarks on random
    vertices, random roadmap and turn settings, sometimes a random map."""
    n = rng.randint(1, 40)
    ids = rng.sample(range(-3, 3 * n + 5), n) if rng.random() < 0.3 else list(range(n))
    # Rarely a world 1000 km across: with a map, its long edges meet the collision check.
    span = rng.choice([0.0, 0.5, 3.0, 10.0, 100.0]) if rng.random() < 0.995 else 1e6
    se3 = rng.random() < 0.5
    lines = []
    for i in ids:
        x, y = rng.uniform(0, span), rng.uniform(0, span)
        if rng.random() < 0.1:
            x, y = 1.0, 1.0  # coincident keyposes
        if se3:
            lines.append(f"VERTEX_SE3:QUAT {i} {x:.4f} {y:.4f} {rng.choice([0, 0, 0.5])} 0 0 0 1")
        else:
            lines.append(f"VERTEX_SE2 {i} {x:.4f} {y:.4f} {rng.uniform(-3, 3):.3f}")
    for _ in range(rng.randint(0, 2 * n)):
        a, b = rng.choice(ids), rng.choice(ids)
        info = rng.choice(["1", "0", "-1", "1e9"])
        if se3:
            upper = " ".join(info if k in (0, 6, 11, 15, 18, 20) else "0" for k in range(21))
            lines.append(f"EDGE_SE3:QUAT {a} {b} 0.1 0 0 0 0 0 1 {upper}")
        else:
            lines.append(f"EDGE_SE2 {a} {b} 0.1 0 0 {info} 0 0 {info} 0 {info}")
    if rng.random() < 0.2:
        rng.shuffle(lines)
    names = tuple(rng.sample(["door", "pillar", "sign", "exit", "corner", "a", "loop"], 4))
    marks = ["landmarks:"]
    for landmark in names:
        node = rng.choice(ids) if rng.random() < 0.9 else rng.randint(-5, 500)
        marks.append(f"  {landmark}:\n    {'node' if rng.random() < 0.8 else 'keyframe'}: {node}")
    files = {
        "posegraph.g2o": ("\n".join(lines) + "\n").encode(),
        "landmarks.yaml": ("\n".join(marks) + "\n").encode(),
    }
    toml = [
        "[world]",
        'posegraph = "posegraph.g2o"',
        'landmarks = "landmarks.yaml"',
        f'up = "{rng.choice(["z", "z", "z", "-z", "y", "x"])}"',
    ]
    if rng.random() < 0.4:
        side, height = rng.randint(1, 40), rng.randint(1, 40)
        pixels = bytes(rng.choice([0, 0, 0, 254, 205]) for _ in range(side * height))
        files["map.pgm"] = f"P5\n{side} {height}\n255\n".encode() + pixels
        resolution = rng.choice([0.05, 0.1, 0.25, 1.0, 1e-9])
        origin = [rng.uniform(-2, 2), rng.uniform(-2, 2), rng.choice([0.0, 0.3])]
        files["map.yaml"] = (
            f"image: map.pgm\nresolution: {resolution}\norigin: {origin}\nnegate: 0\n"
            f"occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: "
            f"{rng.choice(['trinary', 'scale', 'raw'])}\n"
        ).encode()
        toml.append('map = "map.yaml"')
    toml += [
        "[roadmap]",
        f"k = {rng.choice([1, 2, 5, 10, 50])}",
        f"radius = {rng.choice([0.01, 0.5, 1.5, 5.0, 1e9])}",
        f"collision_check = {rng.choice(['true', 'false'])}",
        f"robot_radius = {rng.choice([0.0, 0.1, 1.0])}",
        f"unknown_is_obstacle = {rng.choice(['true', 'false'])}",
        "[turns]",
        f"min_angle = {rng.choice([0.0, 30.0, 89.0])}",
        f"max_angle = {rng.choice([90.0, 150.0, 180.0])}",
    ]
    files["world.toml"] = ("\n".join(toml) + "\n").encode()
    return files, names


# -- the inputs -------------------------------------------------------------------------------


@dataclass
class Case:
    """One input: the world files that differ from the office world (`None` removes a file),
    the program text, and whether `compile` reads a motion-graph JSON instead."""

    kind: str
    files: dict[str, bytes | None] = field(default_factory=dict)
    program: bytes = b"start at door\n"
    graph: bytes | None = None
    path_format: str = "json"
    generated_world: bool = False
    check: bool = True
    # Files made as something other than a regular file: name -> one of FILE_TYPES.
    specials: dict[str, str] = field(default_factory=dict)


def _mutated_world_file(
    filename: str, tokens: str
) -> Callable[[random.Random, dict[str, bytes]], Case]:
    def make(rng: random.Random, pristine: dict[str, bytes]) -> Case:
        data = mutate(pristine[filename], rng, TOKENS[tokens])
        # Half the time a program known to compile, so the world gets as far as it can.
        text = pristine["mcs2.nav"] if rng.random() < 0.5 else program(rng).encode()
        return Case(f"mutated {filename}", {filename: data}, text)

    return make


def _generated_program(rng: random.Random, pristine: dict[str, bytes]) -> Case:
    return Case("generated program", program=program(rng).encode())


def _mutated_program(rng: random.Random, pristine: dict[str, bytes]) -> Case:
    seed = program(rng).encode() if rng.random() < 0.7 else pristine["mcs2.nav"]
    return Case("mutated program", program=mutate(seed, rng, TOKENS["program"]))


def _mutated_graph(rng: random.Random, pristine: dict[str, bytes]) -> Case:
    key = rng.choice(["graph:patrol", "graph:scoped", "graph:turns"])
    return Case("mutated graph json", graph=mutate(pristine[key], rng, TOKENS["json"]))


def _generated_world(rng: random.Random, pristine: dict[str, bytes]) -> Case:
    files, names = generated_world(rng)
    removed: dict[str, bytes | None] = {f: None for f in WORLD_FILES if f not in files}
    text = program(rng, names)
    if rng.random() < 0.3:
        files = {k: mutate(v, rng, TOKENS["yaml" if k.endswith("yaml") else "g2o"])
                 if k != "map.pgm" else v for k, v in files.items()}  # fmt: skip
    return Case("generated world", {**removed, **files}, text.encode(), generated_world=True)


def _mutated_image(rng: random.Random, pristine: dict[str, bytes]) -> Case:
    data = pristine["map.pgm"]
    head, body = data[:64], data[64:]
    return Case("mutated map image", {"map.pgm": mutate(head, rng, TOKENS["image"]) + body})


# -- world-file structure and file types (issue 18) ---------------------------------------------

HUGE_INT = "9" * 5000


def alias_bomb(levels: int, width: int) -> str:
    """`levels` anchors of `width` aliases each to the one before: width^levels values."""
    rows = [f"b0: &b0 [{', '.join(['x'] * width)}]"]
    rows += [f"b{i}: &b{i} [{', '.join([f'*b{i - 1}'] * width)}]" for i in range(1, levels)]
    return "\n".join(rows) + "\n"


def nested(rng: random.Random, opening: str, closing: str) -> str:
    depth = rng.choice([150, 199, 200, 201, 500, 2000, 100_000])
    return opening * depth + closing * depth


def _yaml_structure(rng: random.Random, text: str) -> str:
    roll = rng.random()
    if roll < 0.3:
        return alias_bomb(rng.randint(2, 9), rng.randint(2, 9)) + text
    if roll < 0.45:
        return "cycle: &c [*c]\n" + text if rng.random() < 0.5 else text + "x: *undefined\n"
    if roll < 0.65:
        return f"deep: {nested(rng, rng.choice('[{'), ']')}\n".replace("{]", "{}") + text
    if roll < 0.85:
        # A huge number as the value of some key of the file.
        lines = text.splitlines(keepends=True)
        keyed = [i for i, line in enumerate(lines) if re.search(r":\s+[-\d.]", line)]
        if keyed:
            i = rng.choice(keyed)
            lines[i] = re.sub(r"(:\s+)[-\d.][^,\]\n]*", r"\g<1>" + HUGE_INT, lines[i], count=1)
        return "".join(lines)
    lines = text.splitlines(keepends=True)
    i = rng.randrange(len(lines)) if lines else 0
    return "".join(lines[: i + 1] + lines[i : i + 1] + lines[i + 1 :])  # a duplicated key


def _toml_structure(rng: random.Random, text: str) -> str:
    roll = rng.random()
    if roll < 0.4:
        return text + f"[extra]\nx = {nested(rng, '[', ']')}\n"
    if roll < 0.6:
        return text + "[extra]\ny = " + "{a = " * 600 + "1" + "}" * 600 + "\n"
    key = rng.choice(["k", "radius", "robot_radius", "min_angle", "max_angle"])
    value = rng.choice([HUGE_INT, "-" + HUGE_INT, "1e400", "10000000", "1e10", "0x" + "f" * 5000])
    return (
        re.sub(rf"(?m)^{key} = .*$", f"{key} = {value}", text, count=1)
        if key in text
        else (text + f"[roadmap]\n{key} = {value}\n")
    )


def _json_posegraph(rng: random.Random) -> bytes:
    poses = [f'{{"id": {i}, "x": {i * 0.5}, "y": 0}}' for i in range(5)]
    attack = rng.random()
    if attack < 0.3:
        poses[rng.randrange(5)] = f'{{"id": 1, "x": 0, "y": {nested(rng, "[", "]")}}}'
    elif attack < 0.6:
        poses[rng.randrange(5)] = f'{{"id": {HUGE_INT}, "x": 0, "y": 0}}'
    body = f'"keyposes": [{", ".join(poses)}], "edges": [[0, 1], [1, 2]]'
    if attack >= 0.6:
        body += rng.choice([', "keyposes": []', ', "edges": []', ', "edges": ' + HUGE_INT])
    return ("{" + body + "}\n").encode()


def _structure(rng: random.Random, pristine: dict[str, bytes]) -> Case:
    """A world file (or the graph JSON) with an attack on its structure: alias bombs and
    cycles, deep nesting, huge numbers, duplicated keys."""
    text = pristine["mcs2.nav"]
    target = rng.choice(["landmarks.yaml", "rig.yaml", "map.yaml", "world.toml", "json", "graph"])
    if target == "json":
        toml = pristine["world.toml"].replace(b'"posegraph.g2o"', b'"pg.json"')
        return Case(
            "structure pose json", {"world.toml": toml, "pg.json": _json_posegraph(rng)}, text
        )
    if target == "graph":
        graph = pristine[f"graph:{rng.choice(['patrol', 'scoped', 'turns'])}"].decode()
        if rng.random() < 0.5:
            graph = graph.replace('"entry": 0', f'"entry": {HUGE_INT}', 1)
        else:
            graph = graph.replace('"edges": [', f'"edges": [{nested(rng, "[", "]")}, ', 1)
        return Case("structure graph json", graph=graph.encode())
    old = pristine[target].decode()
    new = _toml_structure(rng, old) if target == "world.toml" else _yaml_structure(rng, old)
    return Case(f"structure {target}", {target: new.encode()}, text)


FILE_TYPES = ("fifo", "folder", "symlink-loop", "dangling-symlink", "device")


def _file_type(rng: random.Random, pristine: dict[str, bytes]) -> Case:
    """A file the world, the program or `--graph` names is a FIFO, a folder, a symlink loop, a
    dangling symlink or (as root) a device node: each must be a diagnostic, never a hang."""
    target = rng.choice([*WORLD_FILES, "p.nav", "g.json"])
    kind = rng.choice(FILE_TYPES)
    case = Case(f"file type {kind}", program=pristine["mcs2.nav"], specials={target: kind})
    if target == "g.json":
        case.graph = pristine["graph:patrol"]
    return case


KINDS: dict[str, tuple[float, Callable[[random.Random, dict[str, bytes]], Case]]] = {
    "program": (0.22, _generated_program),
    "program-mutated": (0.22, _mutated_program),
    "graph-json": (0.08, _mutated_graph),
    "g2o": (0.1, _mutated_world_file("posegraph.g2o", "g2o")),
    "map-yaml": (0.06, _mutated_world_file("map.yaml", "yaml")),
    "map-image": (0.04, _mutated_image),
    "landmarks": (0.08, _mutated_world_file("landmarks.yaml", "yaml")),
    "world-toml": (0.08, _mutated_world_file("world.toml", "toml")),
    "world-generated": (0.12, _generated_world),
    "world-structure": (0.08, _structure),
    "file-type": (0.04, _file_type),
}


# -- running them ----------------------------------------------------------------------------


@dataclass
class Outcome:
    ok: bool
    seconds: float
    detail: str = ""
    codes: tuple[int, ...] = ()
    diagnostics: tuple[str, ...] = ()


class InputTimeout(BaseException):
    """Raised by the alarm in the middle of an input that takes longer than --timeout (a
    BaseException, so `navlang.cli.main`'s handler of internal errors does not catch it)."""


def _alarm(signum: int, frame: object) -> None:
    raise InputTimeout


class Harness:
    """A working copy of the office world in `folder`; each case rewrites only the files it
    changes and puts back those the previous case changed."""

    def __init__(self, folder: Path, timeout: float = 0.0) -> None:
        from navlang.cli import build_parser

        self.timeout = timeout

        # `navlang.cli.main` is build_parser + parse_args + args.run + mapping exceptions to
        # exit codes; the parser is built once here (it costs more than most inputs), and
        # `call` maps exceptions the way `main` does, except that an unexpected exception is
        # a finding instead of exit 2.
        self.parser = build_parser()
        self.folder = folder
        self.world = folder / "world"
        self.world.mkdir(parents=True)
        self.pristine = {name: (OFFICE / name).read_bytes() for name in WORLD_FILES}
        self.pristine["mcs2.nav"] = (OFFICE / "mcs2.nav").read_bytes()
        for name in WORLD_FILES:
            (self.world / name).write_bytes(self.pristine[name])
        shutil.copytree(OFFICE / "keyframes", self.world / "keyframes")
        for stem in ("patrol", "scoped", "turns"):
            graph = self.world / f"{stem}.graph.json"
            shutil.copy(OFFICE / f"{stem}.nav", self.world / f"{stem}.nav")
            self.call(["graph", f"{stem}.nav", "--format", "json", "-o", graph.name])
            self.pristine[f"graph:{stem}"] = graph.read_bytes()
        self.dirty: set[str] = set()

    def call(self, argv: list[str]) -> tuple[int, str]:
        """Exit code and stderr of one command; raises what `main` would report as an
        internal error."""
        from navlang.cli.common import EXIT_USAGE, UsageError

        out, err = io.StringIO(), io.StringIO()
        here = Path.cwd()
        os.chdir(self.world)
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                args = self.parser.parse_args(argv)
                try:
                    code: int = args.run(args)
                except UsageError as exc:
                    print(f"navlang: error: {exc}", file=sys.stderr)
                    code = EXIT_USAGE
        finally:
            os.chdir(here)
        return code, err.getvalue()

    def prepare(self, case: Case) -> None:
        from navlang.world import load

        touched = set(case.files) | set(case.specials) | self.dirty
        for name in sorted(touched):
            data = case.files[name] if name in case.files else self.pristine.get(name)
            path = self.world / name
            _remove(path)
            if name in case.specials:
                _make_special(path, case.specials[name])
            elif data is not None:
                path.write_bytes(data)
        self.dirty = set(case.files) | set(case.specials)
        if touched:
            # The world cache is keyed by path, size and mtime; inputs rewritten within one
            # clock tick could otherwise reuse the previous input's world.
            load._CACHE.clear()
        if "p.nav" not in case.specials:
            (self.world / "p.nav").write_bytes(case.program)
        if case.graph is not None and "g.json" not in case.specials:
            (self.world / "g.json").write_bytes(case.graph)
        for stale in ("out", "out.json"):
            (self.world / stale).unlink(missing_ok=True)

    def run(self, case: Case) -> Outcome:
        self.prepare(case)
        start = time.perf_counter()
        # `compile` runs the same front end as `check`; `check` adds only its landmark lookup,
        # so it runs on a quarter of the inputs.
        runs = [["check", "p.nav"]] if case.check else []
        if case.graph is not None:
            runs.append(["compile", "--graph", "g.json", "--world", ".", "-o", "out"])
        else:
            runs.append(["compile", "p.nav", "-o", "out", "--format", case.path_format])
        codes = []
        seen: set[str] = set()
        for argv in runs:
            try:
                if self.timeout:
                    signal.signal(signal.SIGALRM, _alarm)
                    signal.setitimer(signal.ITIMER_REAL, self.timeout)
                try:
                    code, err = self.call(argv)
                finally:
                    signal.setitimer(signal.ITIMER_REAL, 0)
            except KeyboardInterrupt:
                raise
            except BaseException as exc:  # anything but UsageError is what main calls internal
                detail = "".join(traceback.format_exception(exc))
                return Outcome(False, time.perf_counter() - start, f"{argv[0]}: raised\n{detail}")
            codes.append(code)
            seen.update(re.findall(r"^(?:error|warning)\[([EW]\d+)\]", err, re.MULTILINE))
            if code not in _allowed_exits(case) or "Traceback" in err or "internal error" in err:
                return Outcome(False, time.perf_counter() - start, f"{argv[0]}: exit {code}\n{err}")
            if _wrong_words(case, err):
                return Outcome(False, time.perf_counter() - start, f"{argv[0]}: wrong words\n{err}")
        elapsed = time.perf_counter() - start
        return Outcome(True, elapsed, codes=tuple(codes), diagnostics=tuple(sorted(seen)))


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    elif os.path.lexists(path):
        path.unlink()


def _make_special(path: Path, kind: str) -> None:
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    elif kind == "symlink-loop":
        path.symlink_to(path.name)
    elif kind == "dangling-symlink":
        path.symlink_to(f"{path.name}.gone")
    elif hasattr(os, "geteuid") and os.geteuid() == 0:
        # Read as zero bytes forever: a zero device (1, 5), made here, never the machine's.
        os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 5))
    else:
        os.mkfifo(path)  # without root, a FIFO stands in for a device


def _allowed_exits(case: Case) -> tuple[int, ...]:
    # A path given on the command line that is not a file is a usage error (exit 2).
    return (0, 1, 2) if {"p.nav", "g.json"} & set(case.specials) else (0, 1)


def _wrong_words(case: Case, err: str) -> bool:
    """A file that is there, but is not a regular file, called missing (issue 18)."""
    there = [kind for kind in case.specials.values() if kind != "dangling-symlink"]
    return bool(there) and ("does not exist" in err or "no such file" in err)


def make_case(seed: int, index: int, pristine: dict[str, bytes], kinds: list[str]) -> Case:
    rng = random.Random(f"{seed}:{index}")
    weights = [KINDS[k][0] for k in kinds]
    kind = rng.choices(kinds, weights)[0]
    case = KINDS[kind][1](rng, pristine)
    case.path_format = rng.choice(PATH_FORMATS)
    case.check = rng.random() < 0.25
    return case


def save(findings: Path, label: str, case: Case, detail: str) -> Path:
    folder = findings / label
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "p.nav").write_bytes(case.program)
    if case.graph is not None:
        (folder / "g.json").write_bytes(case.graph)
    for name, data in case.files.items():
        if data is not None:
            (folder / name).write_bytes(data)
    removed = sorted(name for name, data in case.files.items() if data is None)
    (folder / "finding.txt").write_text(
        f"kind: {case.kind}\nremoved: {removed}\nspecial files: {case.specials}\n"
        f"format: {case.path_format}\n\n{detail}",
        encoding="utf-8",
    )
    return folder


def signature(detail: str) -> str:
    """The exception type and innermost navlang frame of a traceback, numbers blanked (an
    allocation's size varies with the input): groups duplicates."""
    lines = [line.strip() for line in detail.splitlines() if line.strip()]
    frames = [line for line in lines if line.startswith('File "') and "/navlang/" in line]
    last = re.sub(r"\d+(\.\d+)?", "N", lines[-1][:120]) if lines else "?"
    return f"{last} @ {frames[-1] if frames else '?'}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=1000)
    parser.add_argument("--start", type=int, default=0, help="index of the first input")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--kinds", default=",".join(KINDS), help="comma-separated subset")
    parser.add_argument("--findings", default="fuzz-findings", help="folder for failing inputs")
    parser.add_argument("--slow", type=float, default=2.0, help="report inputs slower than this")
    parser.add_argument("--replay", metavar="SEED:INDEX", help="run one input and print it")
    parser.add_argument("--every", type=int, default=5000, help="progress line every N inputs")
    parser.add_argument("--timeout", type=float, default=10.0, help="seconds per input (finding)")
    parser.add_argument(
        "--memory-gb", type=float, default=4.0, help="address-space limit of this process"
    )
    args = parser.parse_args(argv)
    if args.memory_gb:
        # An input that would take the machine's memory becomes a MemoryError: a finding.
        import resource

        limit = int(args.memory_gb * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    kinds = args.kinds.split(",")
    findings = Path(args.findings)
    with tempfile.TemporaryDirectory(prefix="navlang-fuzz-") as tmp:
        harness = Harness(Path(tmp), args.timeout)
        if args.replay:
            seed, index = (int(x) for x in args.replay.split(":"))
            case = make_case(seed, index, harness.pristine, kinds)
            outcome = harness.run(case)
            print(f"{case.kind}: ok={outcome.ok} exits={outcome.codes}\n{outcome.detail}")
            print(case.program.decode("utf-8", "replace"))
            return 0 if outcome.ok else 1
        started = time.perf_counter()
        kinds_run: Counter[str] = Counter()
        exits: Counter[tuple[int, ...]] = Counter()
        reported: Counter[str] = Counter()
        bugs: dict[str, list[str]] = {}
        slow: list[tuple[float, str]] = []
        findings.mkdir(parents=True, exist_ok=True)
        current = findings / "current.txt"
        for index in range(args.start, args.start + args.count):
            # Written before each input, so a crash of the process itself (a segfault in a
            # C extension) still names its input: --replay SEED:INDEX.
            current.write_text(f"{args.seed}:{index}\n", encoding="utf-8")
            case = make_case(args.seed, index, harness.pristine, kinds)
            kinds_run[case.kind] += 1
            outcome = harness.run(case)
            exits[outcome.codes] += 1
            reported.update(outcome.diagnostics)
            label = f"{args.seed}-{index}"
            if not outcome.ok:
                key = signature(outcome.detail)
                bugs.setdefault(key, []).append(label)
                if len(bugs[key]) <= 3:
                    save(findings, label, case, outcome.detail)
            if outcome.seconds > args.slow:
                slow.append((outcome.seconds, f"{label} ({case.kind})"))
                save(findings, f"slow-{label}", case, f"{outcome.seconds:.1f} s")
            if (index + 1 - args.start) % args.every == 0:
                elapsed = time.perf_counter() - started
                print(f"{index + 1} inputs, {elapsed:.0f} s, {len(bugs)} distinct findings",
                      flush=True)  # fmt: skip
        elapsed = time.perf_counter() - started
    print(json.dumps({
        "inputs": args.count, "seed": args.seed, "seconds": round(elapsed, 1),
        "per_kind": dict(sorted(kinds_run.items())),
        "exit_codes (check, compile)": {str(k): v for k, v in sorted(exits.items())},
        "inputs_with_code": dict(sorted(reported.items())),
        "distinct_findings": {k: {"count": len(v), "first": v[:3]} for k, v in bugs.items()},
        "slow_inputs": [f"{s:.1f} s {what}" for s, what in sorted(slow, reverse=True)[:20]],
    }, indent=2))  # fmt: skip
    return 1 if bugs else 0


if __name__ == "__main__":
    sys.exit(main())
