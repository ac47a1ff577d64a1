"""Bounded fuzzing of the world readers: any input gives a value or diagnostics, never a crash."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from navlang.diagnostics import DiagnosticError
from navlang.world.config import load_config
from navlang.world.landmarks import read_landmark_file
from navlang.world.occupancy import load_map
from navlang.world.posegraph import read_posegraph
from navlang.world.rig import parse_rig

SEEDS = {
    "g2o": "VERTEX_SE2 0 0 0 0\nVERTEX_SE3:QUAT 1 1 2 3 0 0 0 1\n"
    "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE3:QUAT 1 0 1 0 0 0 0 0 1 "
    + " ".join(["1"] * 21)
    + "\n# c\nFIX 0\n",
    "txt": "1.0 1 2 3 0 0 0 1\n2.0 4 5 6 0 0 0 1\n",
    "kitti": "1 0 0 5 0 1 0 6 0 0 1 7\n",
    "json": '{"keyposes": [{"id": 0, "R": [[1,0,0],[0,1,0],[0,0,1]], "t": [0,0,0]}], '
    '"edges": [[0, 0]]}',
    "landmarks": "landmarks:\n  door: {keyframe: 1, bbox: [1, 2, 3, 4]}\n  b:\n    node: 2\n",
    "map": "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\nmode: scale\n",
    "toml": '[world]\nposegraph = "g.g2o"\nup = "z"\n[roadmap]\nk = 5\n[turns]\nmin_angle = 3\n',
    "rig": "cameras:\n  - {name: c, width: 4, height: 2, K: [2, 2, 1.5, 0.5], R: [[1, 0, 0], "
    "[0, 1, 0], [0, 0, 1]], t: [0, 0, 0]}\n",
}
PIECES = [
    " ",
    "\t",
    "\n",
    "#",
    "0",
    "1",
    "-1",
    "1e400",
    "nan",
    "inf",
    "x",
    ":",
    "[",
    "]",
    "{",
    "}",
    ",",
    '"',
    "VERTEX_SE2",
    "EDGE_SE2",
    "- ",
    "  ",
    "=",
    "\x00",
    "\x02",
    "\x7f",
    "é",
    "9" * 30,
    "'",
    "&a",
    "*a",
]


@st.composite
def mutated(draw: st.DrawFn, seed: str) -> str:
    text = seed
    for _ in range(draw(st.integers(1, 6))):
        at = draw(st.integers(0, len(text)))
        cut = draw(st.integers(0, 6))
        text = text[:at] + draw(st.sampled_from(PIECES)) + text[at + cut :]
    return text


def _run(kind: str, text: str) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "g.g2o").write_text(SEEDS["g2o"])
        (folder / "m.pgm").write_bytes(b"P5\n2 2\n255\n\x00\xfe\xcd\xfe")
        name = {"g2o": "p.g2o", "txt": "p.txt", "kitti": "p.txt", "json": "p.json"}.get(
            kind,
            {"landmarks": "l.yaml", "map": "map.yaml", "toml": "world.toml", "rig": "r.yaml"}.get(
                kind
            ),
        )
        path = folder / str(name)
        path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
        try:
            if kind == "landmarks":
                read_landmark_file(path)
            elif kind == "map":
                load_map(path)
            elif kind == "toml":
                load_config(path)
            elif kind == "rig":
                parse_rig(text, "rig.yaml", path)
            else:
                read_posegraph(path, "kitti" if kind == "kitti" else "auto")
        except DiagnosticError as exc:
            assert exc.diagnostics and all(d.path for d in exc.diagnostics)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(SEEDS)).flatmap(lambda k: st.tuples(st.just(k), mutated(SEEDS[k]))))
def test_mutated_world_files_never_crash(case: tuple[str, str]) -> None:
    _run(*case)


@settings(max_examples=30, deadline=None)
@given(st.sampled_from(sorted(SEEDS)), st.text(max_size=200))
def test_arbitrary_text_never_crashes(kind: str, text: str) -> None:
    _run(kind, text)
