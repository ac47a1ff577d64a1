"""`navlang render` on the shipped sample worlds: files, exit codes, determinism."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from navlang.cli import main
from tests.conftest import ROOT

OFFICE = ROOT / "programs" / "office"
GARAGE = ROOT / "programs" / "garage"


@pytest.fixture(autouse=True)
def _samples() -> None:
    if not (OFFICE / "world.toml").is_file() or not (GARAGE / "world.toml").is_file():
        pytest.skip("the sample worlds are not generated")


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_render_png_twice_gives_the_same_bytes(tmp_path: Path) -> None:
    first, second = tmp_path / "a.png", tmp_path / "b.png"
    assert main(["render", str(OFFICE / "mcs2.nav"), "-o", str(first)]) == 0
    assert main(["render", str(OFFICE / "mcs2.nav"), "-o", str(second)]) == 0
    assert first.read_bytes() == second.read_bytes()
    width, _ = _png_size(first.read_bytes())
    assert 1200 <= width <= 1600


def test_render_svg_has_a_titled_element_per_moving_segment(tmp_path: Path) -> None:
    out = tmp_path / "mcs3.svg"
    assert main(["render", str(GARAGE / "mcs3.nav"), "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    titles = re.findall(r'<path class="segment" [^>]*><title>([^<]*)</title></path>', text)
    # MCS #3: three `go to`s in a loop of two, then `stop at`; `start at` does not move.
    assert len(titles) == 7
    assert sum("go to pillar (iteration" in t for t in titles) == 2
    assert text.count('class="segment"') == len(titles)
    legend = re.findall(r'<text class="legend" [^>]*>([^<]*)</text>', text)
    assert "5:5 go to pillar (iterations 1, 2)" in legend
    assert "9:1 stop at ramp" in legend


def test_roadmap_only_finds_the_world_from_the_current_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(GARAGE)
    here = tmp_path / "here.svg"
    assert main(["render", "--roadmap-only", "-o", str(here)]) == 0
    given = tmp_path / "given.svg"
    monkeypatch.chdir(tmp_path)
    assert main(["render", "--roadmap-only", "--world", str(GARAGE), "-o", str(given)]) == 0
    assert here.read_text(encoding="utf-8") == given.read_text(encoding="utf-8")
    assert 'class="segment"' not in here.read_text(encoding="utf-8")
    assert 'class="roadmap-added"' in here.read_text(encoding="utf-8")


def test_unknown_picture_suffix_is_a_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "mcs1.jpg"
    assert main(["render", str(OFFICE / "mcs1.nav"), "-o", str(out)]) == 2
    assert "must end in .png or .svg" in capsys.readouterr().err
    assert not out.exists()


def test_missing_program_is_a_usage_error(tmp_path: Path) -> None:
    assert main(["render", str(tmp_path / "nope.nav"), "-o", str(tmp_path / "x.png")]) == 2
    assert main(["render", "-o", str(tmp_path / "x.png")]) == 2
    assert not (tmp_path / "x.png").exists()


def test_program_with_errors_exits_1_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    program = tmp_path / "typo.nav"
    program.write_text("start at door\ngo to piller\n", encoding="utf-8")
    out = tmp_path / "typo.png"
    assert main(["render", str(program), "--world", str(OFFICE), "-o", str(out)]) == 1
    assert "piller" in capsys.readouterr().err
    assert not out.exists()
    broken = tmp_path / "broken.svg"
    assert main(["render", str(OFFICE / "broken.nav"), "-o", str(broken)]) == 1
    assert not broken.exists()


def test_output_does_not_depend_on_the_hash_seed_or_folder(tmp_path: Path) -> None:
    outputs = []
    for seed, folder in (("1", ROOT), ("2", tmp_path)):
        out = tmp_path / f"seed{seed}.svg"
        env = {**os.environ, "PYTHONHASHSEED": seed}
        entry = "import sys; from navlang.cli import main; sys.exit(main())"
        command = [sys.executable, "-c", entry, "render", str(OFFICE / "mcs2.nav")]
        subprocess.run(
            [*command, "-o", str(out)], check=True, cwd=folder, env=env, capture_output=True
        )
        outputs.append(out.read_bytes())
    assert outputs[0] == outputs[1]
