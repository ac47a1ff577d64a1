"""A compile killed halfway through writing a path file leaves the previous file or none.

tests/compile/test_compile_cli.py covers a failing `fsync` and a writer that raises inside
the process. Here the process really dies (`os._exit`) after writing half of a file's bytes, as
under `kill -9` or a power cut, and the second of two outputs is the one being written, so the
first must be complete and the second untouched.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
OFFICE = ROOT / "programs" / "office"

# Dies during the `which`-th file write of the run, after half of its bytes reached the file.
DRIVER = r"""
import os, sys
from navlang.cli import main

which = int(sys.argv[1])
real_fdopen = os.fdopen
writes = 0

class DiesHalfway:
    def __init__(self, handle):
        self.handle = handle
    def __enter__(self):
        return self
    def __exit__(self, *exc):
        return self.handle.__exit__(*exc)
    def write(self, data):
        self.handle.write(data[: len(data) // 2])
        self.handle.flush()
        os.fsync(self.handle.fileno())
        os._exit(137)
    def __getattr__(self, name):
        return getattr(self.handle, name)

def fdopen(fd, mode="r", *args, **kwargs):
    global writes
    handle = real_fdopen(fd, mode, *args, **kwargs)
    if "w" in mode:
        writes += 1
        if writes == which:
            return DiesHalfway(handle)
    return handle

os.fdopen = fdopen
sys.exit(main(sys.argv[2:]))
"""


@pytest.fixture
def office(tmp_path: Path) -> Path:
    world = tmp_path / "office"
    shutil.copytree(OFFICE, world)
    return world


def compile_dying(office: Path, which: int, *programs: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", DRIVER, str(which), "compile", *programs],
        cwd=office,
        capture_output=True,
        text=True,
        check=False,
        timeout=120,
    )


@pytest.mark.parametrize("previous", [True, False])
def test_killed_while_writing_the_second_file(office: Path, previous: bool) -> None:
    first, second = office / "mcs1.path.json", office / "mcs2.path.json"
    expected_first = first.read_bytes()
    first.write_text("old mcs1\n", encoding="utf-8")
    if previous:
        second.write_text("old mcs2\n", encoding="utf-8")
    else:
        second.unlink()
    done = compile_dying(office, 2, "mcs1.nav", "mcs2.nav")
    assert done.returncode == 137, done.stderr
    assert first.read_bytes() == expected_first  # written completely before the kill
    if previous:
        assert second.read_text(encoding="utf-8") == "old mcs2\n"
    else:
        assert not second.exists()
    # What the kill leaves is a hidden temporary file, never a half-written path file.
    for leftover in office.glob(".*.tmp"):
        assert leftover.name.startswith(".mcs2.path.json.")


def test_the_same_driver_without_the_kill_writes_both(office: Path) -> None:
    expected = {p: (office / p).read_bytes() for p in ("mcs1.path.json", "mcs2.path.json")}
    for name in expected:
        (office / name).unlink()
    done = compile_dying(office, 99, "mcs1.nav", "mcs2.nav")
    assert done.returncode == 0, done.stderr
    assert {p: (office / p).read_bytes() for p in expected} == expected
    assert list(office.glob(".*.tmp")) == []
