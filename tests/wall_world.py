"""A small world whose pose graph drives through a wall of its map, as a pose graph misaligned
with its map (or a map that changed) does: the tests of `roadmap`, `compile` and `render` use
it to see the crossing named, warned about and drawn.

    y
  1.8  4 ------- 5          the way round, over the wall's end
       |         |
  0.55 0 -- 1 -#-- 2 -- 3   edge 1-2 crosses the wall (cells 20 and 21 of row 5)
       0.5 1.5 ## 2.5  3.5 x
"""

from __future__ import annotations

from pathlib import Path

COLUMNS, ROWS, RESOLUTION = 40, 25, 0.1
WALL_COLUMNS = (20, 21)  # x from 2.0 to 2.2
WALL_ROWS = range(0, 15)  # y below 1.5
VERTICES = {
    0: (0.5, 0.55),
    1: (1.5, 0.55),
    2: (2.5, 0.55),
    3: (3.5, 0.55),
    4: (1.5, 1.8),
    5: (2.5, 1.8),
}
EDGES = [(0, 1), (1, 2), (2, 3), (1, 4), (4, 5), (5, 2)]
CROSSING = (1, 2)
FIRST_CELL = (2.05, 0.55)  # the centre of the first wall cell met going from 1 to 2


def write_wall_world(folder: Path, *, extra_roadmap: str = "") -> Path:
    """The world in `folder` (created), with landmarks `a` (vertex 0) and `b` (vertex 3) and
    the program `drive.nav` from a to b; returns world.toml."""
    folder.mkdir(parents=True, exist_ok=True)
    rows = []
    for image_row in range(ROWS):
        grid_row = ROWS - 1 - image_row  # the image's top row is the map's last row
        wall = grid_row in WALL_ROWS
        rows.append(bytes(0 if wall and c in WALL_COLUMNS else 254 for c in range(COLUMNS)))
    (folder / "map.pgm").write_bytes(f"P5\n{COLUMNS} {ROWS}\n255\n".encode() + b"".join(rows))
    (folder / "map.yaml").write_text(
        f"image: map.pgm\nresolution: {RESOLUTION}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
        encoding="utf-8",
    )
    lines = [f"VERTEX_SE2 {v} {x} {y} 0" for v, (x, y) in VERTICES.items()]
    lines += [f"EDGE_SE2 {a} {b} 1 0 0 1 0 0 1 0 1" for a, b in EDGES]
    (folder / "posegraph.g2o").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (folder / "landmarks.yaml").write_text(
        "landmarks:\n  a:\n    node: 0\n  b:\n    node: 3\n", encoding="utf-8"
    )
    (folder / "world.toml").write_text(
        '[world]\nposegraph = "posegraph.g2o"\nmap = "map.yaml"\nlandmarks = "landmarks.yaml"\n'
        f"\n[roadmap]\nk = 3\nradius = 0.9\n{extra_roadmap}",
        encoding="utf-8",
    )
    (folder / "drive.nav").write_text("start at a\ngo to b\n", encoding="utf-8")
    return folder / "world.toml"
