"""With a map, a world whose `up` is not +z needs `map_from_world`; the E340 help gives the line
for that very `up` (not always the `-y` one), and the line it gives works."""

from __future__ import annotations

import re
from pathlib import Path

import cv2
import numpy as np
import pytest

from navlang.diagnostics import DiagnosticError
from navlang.world.config import load_config
from navlang.world.load import load_world


def _world(folder: Path, up: str) -> Path:
    (folder / "pg.g2o").write_text(
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0.5 0 0\nEDGE_SE2 0 1 0.5 0 0 1 0 0 1 0 1\n"
    )
    cv2.imwrite(str(folder / "map.pgm"), np.full((10, 10), 254, dtype=np.uint8))
    (folder / "map.yaml").write_text("image: map.pgm\nresolution: 0.5\norigin: [-2, -2, 0]\n")
    path = folder / "world.toml"
    path.write_text(f'[world]\nposegraph = "pg.g2o"\nmap = "map.yaml"\nup = "{up}"\n')
    return path


@pytest.mark.parametrize("up", ["y", "-y", "x", "-x", "-z"])
def test_the_help_gives_the_line_for_this_up(tmp_path: Path, up: str) -> None:
    path = _world(tmp_path, up)
    with pytest.raises(DiagnosticError) as caught:
        load_world(load_config(path))
    [problem] = caught.value.diagnostics
    assert problem.code == "E340" and problem.help is not None
    line = re.search(r"map_from_world = \[\[.*?\]\]", problem.help)
    assert line is not None, problem.help
    path.write_text(path.read_text() + line.group(0) + "\n")
    world = load_world(load_config(path))
    assert world.up == pytest.approx((0.0, 0.0, 1.0))
