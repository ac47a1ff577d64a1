"""Real-data smoke test: every pose graph and map in ../shared/datasets loads, or fails with a
clear message; the results are the table in docs/datasets.md (kept current by this test)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from navlang.diagnostics import DiagnosticError
from navlang.world.occupancy import load_map
from navlang.world.posegraph import read_posegraph

ROOT = Path(__file__).resolve().parents[2]

# (vertices, edges) as SOURCES.md lists them
EXPECTED_GRAPHS = {
    "CSAIL.g2o": (1045, 1172),
    "FR079.g2o": (989, 1217),
    "FRH.g2o": (1316, 2820),
    "M3500.g2o": (3500, 5453),
    "MITb.g2o": (808, 827),
    "ais2klinik.g2o": (15115, 16727),
    "cubicle.g2o": (5750, 16869),
    "intel.g2o": (1728, 2512),
    "parking-garage.g2o": (1661, 6275),
    "sphere2500.g2o": (2500, 4949),
    "tinyGrid3D.g2o": (9, 11),
    "trajectories/fr2_desk_ORB_kf_mono.txt": (157, 156),
    "trajectories/freiburg1_xyz-groundtruth.txt": (3000, 2999),
}

HEADER = """# Real datasets

`tests/world/test_world_datasets.py` loads every pose graph and every map YAML under
`../shared/datasets` (see its `SOURCES.md`) and writes the tables below; a change in what loads
fails the test until this file is regenerated with `pytest --update-goldens`. Positions follow
the conventions in `docs/formats.md`.
"""


def _message(exc: DiagnosticError) -> str:
    first = exc.diagnostics[0]
    more = len(exc.diagnostics) - 1
    return f"{first.code}: {first.message}" + (f" (+{more} more)" if more else "")


def test_real_datasets(datasets: Path, golden) -> None:
    lines = [HEADER, "## Pose graphs", ""]
    lines += [
        "| file | format | vertices | edges | extent x, y, z (m) | notes |",
        "|---|---|---|---|---|---|",
    ]
    graphs = datasets / "posegraphs"
    seen = []
    for path in sorted(p for p in graphs.rglob("*") if p.is_file()):
        name = path.relative_to(graphs).as_posix()
        seen.append(name)
        g = read_posegraph(path)
        assert (len(g.ids), len(g.edges)) == EXPECTED_GRAPHS[name]
        assert np.isfinite(g.positions).all()
        extent = ", ".join(f"{x:.1f}" for x in np.ptp(g.positions, axis=0))
        notes = [f"{w.code}: {w.message}" for w in g.warnings]
        if name == "CSAIL.g2o":
            notes.append("no vertex lines: positions chained from the edges")
        lines.append(
            f"| `{name}` | {g.format} | {len(g.ids)} | {len(g.edges)} | {extent} | "
            f"{'; '.join(notes)} |"
        )
    assert sorted(seen) == sorted(EXPECTED_GRAPHS)
    cubicle = read_posegraph(graphs / "cubicle.g2o")
    assert cubicle.indefinite_information == 5021  # as SOURCES.md counts them

    lines += ["", "## Map YAMLs", ""]
    lines += ["| file | result | grid (rows x cols) | mode | free / occupied / unknown cells |"]
    lines += ["|---|---|---|---|---|"]
    maps = datasets / "maps"
    loaded = 0
    for path in sorted(maps.rglob("*.yaml")):
        name = path.relative_to(maps).as_posix()
        try:
            m = load_map(path)
        except DiagnosticError as exc:
            assert all(d.path for d in exc.diagnostics)
            lines.append(f"| `{name}` | fails: {_message(exc)} | | | |")
            continue
        loaded += 1
        counts = [int((m.grid == v).sum()) for v in (0, 100, -1)]
        assert m.grid.shape[0] * m.grid.shape[1] >= sum(counts)
        rows, cols = m.grid.shape
        lines.append(
            f"| `{name}` | loads | {rows} x {cols} | {m.mode} | "
            f"{counts[0]} / {counts[1]} / {counts[2]} |"
        )
    assert loaded >= 10
    lines += [
        "",
        "The `navigation_goals.yaml` files are named poses, not maps, so they fail as maps. The",
        "two TurtleBot3 office YAMLs name their image by an absolute path from the author's",
        "machine; the error says so and suggests the file beside the YAML.",
        "",
    ]
    golden.check(ROOT / "docs" / "datasets.md", "\n".join(lines))
