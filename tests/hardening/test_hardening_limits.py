"""Resource limits and internal errors at the command line.

Each limit must fail fast with its diagnostic (exit 1, no traceback, nothing written) and
without exhausting memory. Wall time is asserted loosely (< 10 s, where the target is < 2 s and
a run here takes well under 1 s) so a loaded CI machine does not make the test flaky; memory as
the growth of this process's peak resident size, which also sees allocations outside Python
(OpenCV's image buffers).
"""

from __future__ import annotations

import resource
import shutil
import struct
import time
import zlib
from collections.abc import Callable
from pathlib import Path

import pytest

from navlang.cli import main

ROOT = Path(__file__).resolve().parents[2]
OFFICE = ROOT / "programs" / "office"
SECONDS = 10.0
GROWTH_MB = 300.0


@pytest.fixture
def office(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A copy of the office sample world, also the current folder."""
    world = tmp_path / "office"
    shutil.copytree(OFFICE, world, ignore=shutil.ignore_patterns("*.path.json"))
    monkeypatch.chdir(world)
    return world


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def run_cli(argv: list[str]) -> tuple[int, float, float]:
    """Exit code, wall seconds and growth of the peak resident size (MB) of one call."""
    before = peak_mb()
    start = time.perf_counter()
    code = main(argv)
    return code, time.perf_counter() - start, peak_mb() - before


def fails_fast(argv: list[str], capsys: pytest.CaptureFixture[str], code: str, folder: Path) -> str:
    before = sorted(p.name for p in folder.iterdir())
    exit_code, seconds, growth = run_cli(argv)
    err = capsys.readouterr().err
    assert exit_code == 1, err
    assert f"error[{code}]" in err, err
    assert "Traceback" not in err and "internal error" not in err, err
    assert seconds < SECONDS, seconds
    assert growth < GROWTH_MB, growth
    assert sorted(p.name for p in folder.iterdir()) == before
    return err


PROGRAMS: dict[str, tuple[Callable[[], str], str]] = {
    "huge-loop": (lambda: "start at door\nloop 1000000000 < go to pillar >\n", "E022"),
    "nested-huge-loops": (
        lambda: "start at door\nloop 100000 < loop 100000 < go to pillar; go to exit > >\n",
        "E022",
    ),
    "1000-deep-loops": (
        lambda: "start at door\n" + "loop 2 < " * 1000 + "go to pillar" + " >" * 1000 + "\n",
        "E021",
    ),
    "1000-deep-avoids": (
        lambda: "start at door\n" + "avoid sign < " * 1000 + "go to exit" + " >" * 1000 + "\n",
        "E021",
    ),
    "1000-deep-unclosed": (lambda: "start at door\n" + "loop 2 < " * 1000 + "\n", "E021"),
}


@pytest.mark.parametrize("command", ["check", "compile"])
@pytest.mark.parametrize("case", sorted(PROGRAMS))
def test_program_limits(
    case: str, command: str, office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text, code = PROGRAMS[case]
    (office / "p.nav").write_text(text(), encoding="utf-8")
    err = fails_fast([command, "p.nav"], capsys, code, office)
    assert "p.nav:" in err


@pytest.mark.parametrize("command", ["check", "compile"])
def test_a_50_mb_program(command: str, office: Path, capsys: pytest.CaptureFixture[str]) -> None:
    line = "go to pillar\n"
    with (office / "big.nav").open("w", encoding="utf-8") as out:
        out.write("start at door\n")
        out.write(line * (50 * 2**20 // len(line)))
    err = fails_fast([command, "big.nav"], capsys, "E020", office)
    assert "big.nav" in err


def pgm_header(width: int, height: int) -> bytes:
    return f"P5\n{width} {height}\n255\n".encode() + bytes(64)


def png_header(width: int, height: int) -> bytes:
    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    idat = zlib.compress(bytes(width + 1) * 4)  # a few rows: the rest is missing
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", idat)


@pytest.mark.parametrize(
    ("name", "image"),
    [
        ("map.pgm", pgm_header(100_000, 100_000)),
        ("map.png", png_header(100_000, 100_000)),
        ("map.pgm", b"P5\n# a comment\n100000\n100000\n255\n" + bytes(64)),
    ],
)
@pytest.mark.parametrize("command", ["compile", "roadmap"])
def test_a_map_image_declaring_100000_squared_pixels(
    name: str, image: bytes, command: str, office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (office / "map.pgm").unlink()
    (office / name).write_bytes(image)
    yaml = (office / "map.yaml").read_text(encoding="utf-8")
    (office / "map.yaml").write_text(yaml.replace("map.pgm", name), encoding="utf-8")
    argv = ["compile", "mcs1.nav"] if command == "compile" else ["roadmap"]
    err = fails_fast(argv, capsys, "E324", office)
    assert "100000 x 100000" in err and "map.yaml:" in err


# -- internal errors ---------------------------------------------------------------------------


def explode(*args: object, **kwargs: object) -> None:
    raise RuntimeError("stage exploded")


STAGES = {
    "check": ("navlang.lang.pipeline", "front_end", ["check", "mcs1.nav"]),
    "compile-front-end": ("navlang.lang.pipeline", "front_end", ["compile", "mcs1.nav"]),
    "compile-world": ("navlang.world.load", "load_world", ["compile", "mcs1.nav"]),
    "compile-roadmap": ("navlang.roadmap.build", "build_roadmap", ["compile", "mcs1.nav"]),
    "compile-execute": ("navlang.compile.run", "execute", ["compile", "mcs1.nav"]),
    "roadmap": ("navlang.roadmap.build", "build_roadmap", ["roadmap"]),
}


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_an_internal_error_is_one_line_with_how_to_report(
    stage: str, office: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    module, name, argv = STAGES[stage]
    monkeypatch.setattr(f"{module}.{name}", explode)
    before = sorted(p.name for p in office.iterdir())
    assert main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert lines[0] == "navlang: internal error: RuntimeError: stage exploded", captured.err
    assert "report" in captured.err and "--debug" in captured.err
    assert len(lines) <= 2 and "Traceback" not in captured.err
    assert sorted(p.name for p in office.iterdir()) == before

    assert main([*argv, "--debug"]) == 2
    debug = capsys.readouterr().err
    assert "Traceback (most recent call last)" in debug
    assert "RuntimeError: stage exploded" in debug


def test_an_internal_error_while_writing_is_exit_2_and_writes_nothing(
    office: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from navlang.compile import writers

    def half(path: object, ctx: object) -> str:
        raise MemoryError("out of memory halfway through")

    monkeypatch.setitem(writers.WRITERS, "csv", half)
    assert main(["compile", "mcs1.nav", "--format", "csv"]) == 2
    assert "internal error: MemoryError" in capsys.readouterr().err
    assert not (office / "mcs1.path.csv").exists()
