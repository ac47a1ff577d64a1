"""The pytest plugin, run as users run it: `python -m pytest` in a copy of the golden world (the
plugin comes from the installed `pytest11` entry point, as in any project)."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from junitparser import Failure, JUnitXml


def pytest_run(tree: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", *args],
        cwd=tree,
        capture_output=True,
        text=True,
        timeout=300,
    )


def programs(tree: Path) -> list[str]:
    return sorted(p.name for p in (tree / "world" / "programs").glob("*.nav"))


def test_off_unless_asked_and_nothing_imported(tree: Path) -> None:
    ran = pytest_run(tree, "-q", "world")
    assert ran.returncode == 5, ran.stdout  # no tests collected: .nav files are not tests
    probe = (
        "import sys, pytest\n"
        "code = pytest.main(['-q', '-p', 'no:cacheprovider', '--co', 'world'])\n"
        "print(sorted(m for m in sys.modules if m.startswith('navlang')))\n"
    )
    shown = subprocess.run(
        [sys.executable, "-c", probe], cwd=tree, capture_output=True, text=True, timeout=300
    )
    assert shown.stdout.strip().splitlines()[-1] == "['navlang', 'navlang.pytest_plugin']"


def test_items_pass_fail_with_the_diff_and_bless(tree: Path) -> None:
    n = len(programs(tree))
    ran = pytest_run(tree, "-q", "--navlang", "world")
    assert ran.returncode == 0 and f"{n} passed" in ran.stdout, ran.stdout
    expected = tree / "world" / "programs" / "tour.path.json"
    good = expected.read_bytes()
    expected.write_bytes(good.replace(b'"length": 0.0', b'"length": 9.0', 1))
    ran = pytest_run(tree, "-q", "--navlang", "world")
    assert ran.returncode == 1
    assert "--- world/programs/tour.path.json (expected)" in ran.stdout
    assert "accept it with `pytest --navlang --navlang-bless world/programs/tour.nav`" in ran.stdout
    assert pytest_run(tree, "-q", "--navlang", "--navlang-bless", "world").returncode == 0
    assert expected.read_bytes() == good


def test_a_new_program_is_skipped_in_a_folder_and_fails_when_named(tree: Path) -> None:
    new = tree / "world" / "programs" / "new.nav"
    new.write_text("start at door\ngo to exit\n")
    ran = pytest_run(tree, "-q", "-rs", "--navlang", "world")
    assert ran.returncode == 0 and "1 skipped" in ran.stdout
    assert "world/programs/new.nav:1: no expected file" in ran.stdout
    ran = pytest_run(tree, "-q", "--navlang", "world/programs/new.nav")
    assert ran.returncode == 1 and "has no expected file" in ran.stdout
    assert pytest_run(tree, "-q", "--navlang", "--navlang-bless", str(new)).returncode == 0
    assert json.loads(new.with_suffix(".path.json").read_text())["program"] == "new.nav"


def test_the_ini_option_enables_it_for_a_folder(tree: Path) -> None:
    (tree / "pytest.ini").write_text("[pytest]\nnavlang = true\n")
    ran = pytest_run(tree, "-q", "world")
    assert ran.returncode == 0 and f"{len(programs(tree))} passed" in ran.stdout, ran.stdout


def test_junitxml_has_one_case_per_program_with_the_diff(tree: Path) -> None:
    (tree / "world" / "programs" / "E503_turn.stderr").write_text("stale\n")
    report = tree / "report.xml"
    ran = pytest_run(tree, "-q", "--navlang", "world", f"--junitxml={report}")
    assert ran.returncode == 1
    cases = {case.name: case for suite in JUnitXml.fromfile(str(report)) for case in suite}
    assert sorted(cases) == programs(tree)
    (failure,) = cases["E503_turn.nav"].result
    assert isinstance(failure, Failure)
    assert "-stale" in (failure.text or "") and "+error[E503]" in (failure.text or "")


def test_shards_split_the_items(tree: Path) -> None:
    seen: list[str] = []
    for k in (1, 2):
        ran = pytest_run(tree, "-q", "--co", "--navlang", "--navlang-shard", f"{k}/2", "world")
        seen += re.findall(r"world/programs/(\S+\.nav)::", ran.stdout)
    assert sorted(seen) == programs(tree)
    ran = pytest_run(tree, "-q", "--navlang", "--navlang-shard", "3/2", "world")
    assert ran.returncode == 4 and "--navlang-shard: `3/2` is not a shard" in ran.stderr


def test_xdist_keeps_a_world_on_one_worker(tree: Path) -> None:
    pytest.importorskip("xdist")
    shutil.copytree(tree / "world", tree / "other")
    ran = pytest_run(tree, "-v", "--navlang", "-n", "2", "--dist", "loadgroup", "world", "other")
    assert ran.returncode == 0, ran.stdout
    workers: dict[str, set[str]] = {}
    for worker, world in re.findall(r"\[(gw\d)\] \[\s*\d+%\] PASSED (\w+)/", ran.stdout):
        workers.setdefault(world, set()).add(worker)
    assert sorted(workers) == ["other", "world"]
    assert all(len(found) == 1 for found in workers.values()), workers


def test_the_cache_folder_is_shared_by_runs(tree: Path) -> None:
    cache = tree / "cache"
    for _ in range(2):
        ran = pytest_run(tree, "-q", "--navlang", f"--navlang-cache-dir={cache}", "world")
        assert ran.returncode == 0, ran.stdout
    kinds = sorted(p.name.split("-")[0] for p in cache.iterdir())
    assert kinds == ["posegraph", "roadmap"]  # one world: one entry of each, reused


def test_a_program_warning_is_a_pytest_warning_at_its_line(tree: Path) -> None:
    program = tree / "world" / "programs" / "again.nav"
    program.write_text("start at door\ngo to door\n")
    assert pytest_run(tree, "-q", "--navlang", "--navlang-bless", str(program)).returncode == 0
    ran = pytest_run(tree, "-q", "--navlang", "world/programs/again.nav")
    assert ran.returncode == 0 and "1 passed, 1 warning" in ran.stdout, ran.stdout
    assert (
        "again.nav:2: NavlangWarning: warning[W501]: the robot is already at `door`" in ran.stdout
    )
    strict = ("-W", "error::navlang.pytest_plugin.NavlangWarning")
    assert pytest_run(tree, "-q", "--navlang", *strict, "world/programs/again.nav").returncode == 1


def test_a_world_warning_is_raised_once_not_per_program(tree: Path) -> None:
    with (tree / "world" / "poses.g2o").open("a", encoding="utf-8") as g2o:
        g2o.write("FIX 3\n")  # W311: a tag navlang does not read, skipped
    both = ["world/programs/tour.nav", "world/programs/round2.nav"]
    ran = pytest_run(tree, "-q", "--navlang", *both)
    assert ran.returncode == 0 and "2 passed, 1 warning" in ran.stdout, ran.stdout
    assert "poses.g2o:45: NavlangWarning: warning[W311]" in ran.stdout


def test_an_unusable_cache_folder_is_said_and_the_run_goes_on(tree: Path) -> None:
    (tree / "a_file").write_text("not a folder\n")
    ran = pytest_run(tree, "-q", "--navlang", "--navlang-cache-dir=a_file", "-n", "2", "world")
    assert ran.returncode == 0, ran.stdout
    line = "navlang: warning: cache folder a_file cannot be used (it is not a folder)"
    assert ran.stdout.count(line) == 1, ran.stdout  # by the controller, not by each worker


@pytest.mark.parametrize("value", ["0", "-5"])
def test_a_cache_bound_below_one_mb_is_a_usage_error(tree: Path, value: str) -> None:
    ran = pytest_run(tree, "-q", "--navlang", f"--navlang-cache-max-mb={value}", "world")
    assert ran.returncode == 4, ran.stdout  # as `navlang test --cache-max-mb` refuses it
    assert f"--navlang-cache-max-mb: must be at least 1: {value}" in ran.stderr
