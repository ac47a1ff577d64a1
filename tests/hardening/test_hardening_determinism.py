"""Every output byte-identical across PYTHONHASHSEED 0..4 and across two runs with one seed.

tests/compile/test_compile_cli.py checks one program's path in each format across three seeds.
This widens it to everything a user gets from the shipped sample worlds: every program of
programs/office and programs/garage compiled to every path format (one call per format, so the
world and roadmap are shared as in real use), the motion-command graphs (JSON and DOT), the
roadmap report and its Nav2/DOT exports, and the diagnostics (`broken.nav`) in every
diagnostic format. One process per seed does all of it in-process.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

DRIVER = r"""
import contextlib, io, sys
from pathlib import Path
from navlang.cli import main
from navlang.cli.compile import FORMATS
from navlang.report import FORMATS as ERROR_FORMATS

def run(name, argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    Path("out", name + ".log").write_text(f"{code}\n{out.getvalue()}\n{err.getvalue()}")

Path("out").mkdir()
for fmt in FORMATS:
    run(f"compile-{fmt}", ["compile", "office", "garage", "--out-dir", f"out/{fmt}",
                           "--format", fmt])
for program in sorted(Path(".").glob("*/*.nav")):
    stem = f"{program.parent.name}-{program.stem}"
    for fmt in ("json", "dot"):
        run(f"graph-{stem}-{fmt}", ["graph", str(program), "--format", fmt,
                                    "-o", f"out/{stem}.graph.{fmt}"])
for fmt in ERROR_FORMATS:
    run(f"check-{fmt}", ["check", "office", "garage", "--error-format", fmt])
    run(f"broken-{fmt}", ["compile", "office/broken.nav", "--error-format", fmt,
                          "-o", "out/broken.path.json"])
for world in ("office", "garage"):
    run(f"roadmap-{world}", ["roadmap", "--world", world, "--format", "json",
                             "--export", f"out/{world}.geojson"])
    run(f"roadmap-{world}-dot", ["roadmap", "--world", world, "--export", f"out/{world}.dot"])
"""


def outputs(folder: Path, seed: str) -> dict[str, bytes]:
    shutil.rmtree(folder / "out", ignore_errors=True)
    env = {**os.environ, "PYTHONHASHSEED": seed}
    subprocess.run([sys.executable, "-c", DRIVER], cwd=folder, env=env, check=True, timeout=300)
    out = folder / "out"
    return {p.relative_to(out).as_posix(): p.read_bytes() for p in out.rglob("*") if p.is_file()}


@pytest.fixture(scope="module")
def samples(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("samples")
    for world in ("office", "garage"):
        shutil.copytree(ROOT / "programs" / world, folder / world)
    return folder


@pytest.fixture(scope="module")
def first(samples: Path) -> dict[str, bytes]:
    return outputs(samples, "0")


def test_the_run_covers_every_output(first: dict[str, bytes]) -> None:
    paths = [name for name in first if not name.endswith(".log")]
    for suffix in (".path.json", ".path.csv", ".path.geojson", ".graph.json", ".graph.dot"):
        assert any(name.endswith(suffix) for name in paths), suffix
    assert any(name.startswith("ros-path/") for name in paths)
    assert any(name.startswith("nav2-yaml/") for name in paths)
    assert {"office.geojson", "garage.geojson", "office.dot", "garage.dot"} <= set(paths)
    # broken.nav gives diagnostics in every format (and no file); the others compile.
    assert "broken.path.json" not in paths
    for fmt in ("text", "json", "github", "sarif"):
        assert first[f"broken-{fmt}.log"].startswith(b"1\n")
        assert b"E503" in first[f"broken-{fmt}.log"]
    compiled = len(list((ROOT / "programs").glob("*/*.nav"))) - 1  # all but broken.nav
    assert first["compile-json.log"].count(b"wrote ") == compiled


@pytest.mark.parametrize("seed", ["0", "1", "2", "3", "4"])
def test_outputs_do_not_depend_on_the_hash_seed_or_the_run(
    seed: str, samples: Path, first: dict[str, bytes]
) -> None:
    again = outputs(samples, seed)
    assert sorted(again) == sorted(first)
    differing = [name for name in first if again[name] != first[name]]
    assert differing == []
