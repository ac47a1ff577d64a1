"""Bounded fuzzing: generated and mutated programs, motion-graph JSON and world files (g2o, map
YAML and image, landmark YAML, world.toml, whole generated worlds) through `check` and
`compile` in-process. Anything but exit 0/1 with diagnostics is a bug.

The generators and the harness are benchmarks/fuzz.py's (its long run does >= 100,000 inputs,
docs/fuzzing.md); here hypothesis drives their random choices, a few dozen inputs per kind.
"""

from __future__ import annotations

import random
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import fuzz

from navlang.cli import main

EXAMPLES = 30


@pytest.fixture(scope="module")
def harness(tmp_path_factory: pytest.TempPathFactory) -> Iterator[fuzz.Harness]:
    yield fuzz.Harness(tmp_path_factory.mktemp("fuzz"))
    from navlang.world import load

    load._CACHE.clear()  # the fuzzed worlds are gone; do not keep them for later tests


@pytest.mark.parametrize("kind", sorted(fuzz.KINDS))
@settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(rng=st.randoms(use_true_random=False), fmt=st.sampled_from(fuzz.PATH_FORMATS))
def test_inputs_give_diagnostics_only(
    kind: str, rng: random.Random, fmt: str, harness: fuzz.Harness
) -> None:
    case = fuzz.KINDS[kind][1](rng, harness.pristine)
    case.path_format = fmt
    outcome = harness.run(case)
    assert outcome.ok, outcome.detail


def test_the_harness_reports_an_internal_error(
    harness: fuzz.Harness, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(*args: object, **kwargs: object) -> None:
        raise ZeroDivisionError("bug")

    monkeypatch.setattr("navlang.compile.run.execute", broken)
    outcome = harness.run(fuzz.Case("known good", program=harness.pristine["mcs2.nav"]))
    assert not outcome.ok and "ZeroDivisionError: bug" in outcome.detail


def test_the_harness_passes_a_good_program(harness: fuzz.Harness) -> None:
    outcome = harness.run(fuzz.Case("known good", program=harness.pristine["mcs2.nav"]))
    assert outcome.ok and outcome.codes == (0, 0), outcome.detail


def test_generation_is_deterministic_per_seed(harness: fuzz.Harness) -> None:
    kinds = list(fuzz.KINDS)
    first = [fuzz.make_case(7, i, harness.pristine, kinds) for i in range(50)]
    again = [fuzz.make_case(7, i, harness.pristine, kinds) for i in range(50)]
    assert first == again
    assert len({c.kind for c in first}) >= 6


# -- findings of the long run, kept as regression tests ------------------------------------------


def test_a_graph_file_that_is_not_utf8_is_a_diagnostic(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    # fuzz finding: `compile --graph` with invalid UTF-8 was exit 2 "cannot read" (usage).
    monkeypatch.chdir(tmp_path)
    (tmp_path / "g.json").write_bytes(b'{"format": "navlang.graph/1", "x": "\xa2"}')
    world = Path(fuzz.OFFICE)
    assert main(["compile", "--graph", "g.json", "--world", str(world), "-o", "out.json"]) == 1
    err = capsys.readouterr().err
    assert "error[E010]: `g.json` is not UTF-8 text: byte 0xA2 on line 1" in err
    assert not (tmp_path / "out.json").exists()


@pytest.mark.parametrize(
    ("line", "typo"),
    [
        # fuzz 2-8867: internal error (ValueError: negative dimensions are not allowed)
        ("VERTEX_SE2 9 3.987413 ", "VERTEX_SE2 9 3.987411e33 "),
        # fuzz 2-21498: the process dies of a segmentation fault inside numpy.repeat
        ("VERTEX_SE2 24 17.037343 7.605616 ", "VERTEX_SE2 24 17.037343 7.605611e36 "),
    ],
)
def test_an_absurd_coordinate_is_a_diagnostic_not_a_crash(
    line: str, typo: str, tmp_path: Path
) -> None:
    import shutil
    import subprocess

    world = tmp_path / "office"
    shutil.copytree(fuzz.OFFICE, world)
    g2o = world / "posegraph.g2o"
    g2o.write_text(g2o.read_text(encoding="utf-8").replace(line, typo), encoding="utf-8")
    done = subprocess.run(  # a separate process: the second case kills its process
        [sys.executable, "-c", "import sys; from navlang.cli import main; sys.exit(main())",
         "compile", "mcs2.nav", "-o", "out.json"],
        cwd=world, capture_output=True, text=True, check=False, timeout=120,
    )  # fmt: skip
    assert done.returncode in (0, 1) and "internal error" not in done.stderr, done.returncode


def test_a_corrupt_map_image_prints_only_navlang_diagnostics(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capfd: pytest.CaptureFixture[str]
) -> None:
    import shutil

    world = tmp_path / "office"
    shutil.copytree(fuzz.OFFICE, world)
    (world / "map.pgm").write_bytes(b"P5\n2 -\n255\n" + bytes(4))
    monkeypatch.chdir(world)
    assert main(["compile", "mcs2.nav", "-o", "out.json", "--error-format", "json"]) == 1
    # File descriptors 1 and 2 (OpenCV writes to 2): the JSON document alone on stdout, and
    # nothing of OpenCV's on stderr.
    captured = capfd.readouterr()
    assert captured.out.lstrip().startswith("{") and captured.err == "", captured.err


def test_a_map_resolution_without_a_value_is_a_diagnostic(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    # fuzz finding 2-20535: `resolution:` (null) was taken as 0 and the roadmap divided by it.
    import shutil

    world = tmp_path / "office"
    shutil.copytree(fuzz.OFFICE, world)
    yaml = world / "map.yaml"
    yaml.write_text(yaml.read_text(encoding="utf-8").replace("resolution: 0.05", "resolution:"))
    monkeypatch.chdir(world)
    assert main(["compile", "mcs2.nav", "-o", "out.json"]) == 1
    assert "error[E321]: map YAML has no `resolution`" in capsys.readouterr().err
