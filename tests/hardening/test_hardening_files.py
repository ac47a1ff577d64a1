"""Issue 18's reproductions, each on the office world copied to a temporary folder: hostile
world files (aliases, nesting, huge numbers), inputs that are not files, outputs that are not
regular files, interrupted edits, parameters that allocate.

Each case runs through the real command line. Cases that could hang if the rule broke (a FIFO
read as a program) run as a separate process with a timeout, so a regression fails instead of
stopping the suite. Device nodes are made with `mknod` in the test folder (root only).
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import struct
import subprocess
import sys
import time
import zlib
from pathlib import Path
from typing import Any

import pytest

from navlang.cli import main
from navlang.world.landmarks import read_landmark_file

ROOT = Path(__file__).resolve().parents[2]
OFFICE = ROOT / "programs" / "office"
ROOT_ONLY = pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() != 0, reason="mknod needs root"
)
ENTRY = [sys.executable, "-c", "import sys; from navlang.cli import main; sys.exit(main())"]
# Nine levels of nine aliases: 9^9 values from 542 bytes of YAML.
BOMB = "".join(
    f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9) if i else ', '.join(['x'] * 9)}]\n"
    for i in range(9)
)
HUGE = "9" * 5000


@pytest.fixture
def office(tmp_path: Path) -> Path:
    world = tmp_path / "office"
    shutil.copytree(OFFICE, world, ignore=shutil.ignore_patterns("keyframes"))
    shutil.copytree(OFFICE / "keyframes" / "12", world / "keyframes" / "12")
    return world


def run(office: Path, *argv: str, capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    cwd = Path.cwd()
    os.chdir(office)
    try:
        code = main(list(argv))
    finally:
        os.chdir(cwd)
    out = capsys.readouterr()
    return code, out.out, out.err


def process(
    office: Path, *argv: str, stdout: Any = subprocess.PIPE
) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*ENTRY, *argv], cwd=office, stdout=stdout, stderr=subprocess.PIPE, text=True, timeout=60
    )


def replace_in(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert old in text
    path.write_text(text.replace(old, new, 1), encoding="utf-8")


# --- data loss: outputs that are not regular files --------------------------------------------


def test_compile_into_a_fifo_writes_through(office: Path) -> None:
    pipe = office / "out.fifo"
    os.mkfifo(pipe)
    reader = subprocess.Popen(["cat", str(pipe)], stdout=subprocess.PIPE)
    for _ in range(100):  # until `cat` has the FIFO open (before, the write is refused)
        done = process(office, "compile", "mcs1.nav", "-o", str(pipe))
        if "no process is reading" not in done.stderr:
            break
        time.sleep(0.05)
    written, _ = reader.communicate(timeout=30)
    assert done.returncode == 0, done.stderr
    assert written == (office / "mcs1.path.json").read_bytes()
    assert stat.S_ISFIFO(os.stat(pipe).st_mode)


@ROOT_ONLY
def test_compile_into_a_device_keeps_the_device(office: Path) -> None:
    null = office / "null"
    os.mknod(null, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    done = process(office, "compile", "mcs1.nav", "-o", str(null))
    assert done.returncode == 0, done.stderr
    assert stat.S_ISCHR(os.stat(null).st_mode)


@ROOT_ONLY
def test_a_full_stdout_is_cannot_write_not_a_bug(office: Path) -> None:
    full = office / "full"
    os.mknod(full, 0o666 | stat.S_IFCHR, os.makedev(1, 7))
    with full.open("w") as stdout:
        done = process(office, "compile", "mcs1.nav", "-o", "-", stdout=stdout)
    assert done.returncode == 2
    assert "cannot write to standard output" in done.stderr
    assert "bug" not in done.stderr and "Traceback" not in done.stderr


def test_fmt_through_a_symlink_edits_the_target_and_keeps_its_mode(
    office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    real = office / "shared.nav"
    real.write_text("start at door\ngo   to pillar\n", encoding="utf-8")
    real.chmod(0o600)
    link = office / "link.nav"
    link.symlink_to("shared.nav")
    code, _, err = run(office, "fmt", "link.nav", capsys=capsys)
    assert code == 0, err
    assert link.is_symlink()
    assert real.read_text(encoding="utf-8") == "start at door\ngo to pillar\n"
    assert stat.S_IMODE(real.stat().st_mode) == 0o600


def test_stale_temporaries_of_a_killed_compile_are_removed(
    office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    stale = office / ".mcs1.path.json.navlang-q1w2e3r4.tmp"
    stale.write_text('{"half": ', encoding="utf-8")
    old = time.time() - 3600
    os.utime(stale, (old, old))
    code, _, err = run(office, "compile", "mcs1.nav", capsys=capsys)
    assert code == 0, err
    assert not stale.exists()


def test_world_generate_refuses_to_overwrite_edits_without_force(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = tmp_path / "w"
    assert main(["world", "generate", "office", str(world)]) == 0
    edited = world / "landmarks.yaml"
    edited.write_text(edited.read_text(encoding="utf-8") + "# mine\n", encoding="utf-8")
    capsys.readouterr()
    assert main(["world", "generate", "office", str(world)]) == 2
    assert "landmarks.yaml" in capsys.readouterr().err
    assert edited.read_text(encoding="utf-8").endswith("# mine\n")
    assert main(["world", "generate", "office", str(world), "--force"]) == 0
    assert not edited.read_text(encoding="utf-8").endswith("# mine\n")


# `landmark add --replace` killed after `which` file writes: the pair stays consistent.
KILL_AFTER = r"""
import os, sys
from navlang import files
from navlang.cli import main
from navlang.world.landmarks import read_landmark_file

which = int(sys.argv[1])
real = files.write_atomic
count = 0

def write_atomic(path, data, **options):
    global count
    count += 1
    if count > which:
        os._exit(137)
    real(path, data, **options)

files.write_atomic = write_atomic
import navlang.pano.declare as declare
declare.write_atomic = write_atomic
sys.exit(main(sys.argv[2:]))
"""


def landmark_pair(office: Path, name: str) -> tuple[str, bytes]:
    """The thumbnail the landmark file names for `name`, and that file's bytes."""
    entry = read_landmark_file(office / "landmarks.yaml").entries[name]
    assert entry.thumbnail is not None
    return entry.thumbnail, (office / entry.thumbnail).read_bytes()


def add_landmark(name: str, box: str, *more: str) -> list[str]:
    return ["landmark", "add", name, "--keyframe", "12", "--camera", "0", "--box", box, *more]


@pytest.mark.parametrize("writes", [0, 1, 2])
def test_landmark_replace_interrupted_leaves_a_consistent_pair(
    office: Path, writes: int, capsys: pytest.CaptureFixture[str]
) -> None:
    assert run(office, *add_landmark("shelf", "10,10,40,40"), capsys=capsys)[0] == 0
    before = landmark_pair(office, "shelf")
    replacing = add_landmark("shelf", "100,100,60,30", "--replace")
    done = subprocess.run(
        [sys.executable, "-c", KILL_AFTER, str(writes), *replacing],
        cwd=office,
        capture_output=True,
        text=True,
        timeout=120,
    )
    after = landmark_pair(office, "shelf")
    if writes < 2:  # killed before the landmark file was written: the old entry and its crop
        assert done.returncode == 137, done.stderr
        assert after == before
    else:  # the landmark file names the new crop, which exists; the old crop is gone
        assert done.returncode == 0, done.stderr
        assert after[0] != before[0] and after[1] != before[1]
        assert not (office / before[0]).exists()


def test_a_long_landmark_name_gets_a_short_thumbnail_name(
    office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(office, *add_landmark("a" * 300, "1,1,9,9"), capsys=capsys)
    assert code == 0, err
    [made] = (office / "thumbnails").iterdir()
    assert len(made.name) < 100


# --- hangs: inputs that are not regular files ---------------------------------------------------


def test_a_fifo_program_is_named_not_read(office: Path) -> None:
    os.mkfifo(office / "pipe.nav")
    done = process(office, "check", "pipe.nav")  # would block forever on a plain open()
    assert done.returncode == 1
    assert "error[E060]: `pipe.nav` is a FIFO (named pipe), not a regular file" in done.stderr


def test_a_fifo_graph_is_named_not_read(office: Path) -> None:
    os.mkfifo(office / "g.json")
    done = process(office, "compile", "--graph", "g.json", "-o", "out.json")
    assert done.returncode == 1 and "is a FIFO" in done.stderr
    assert "help: give the path of a graph JSON file" in done.stderr


@pytest.mark.parametrize("what", ["folder", "fifo", "symlink loop"])
def test_world_files_that_are_not_files_say_what_they_are(
    office: Path, what: str, capsys: pytest.CaptureFixture[str]
) -> None:
    target = office / "map.yaml"
    target.unlink()
    if what == "folder":
        target.mkdir()
    elif what == "fifo":
        os.mkfifo(target)
    else:
        target.symlink_to("map.yaml")
    code, _, err = run(office, "compile", "mcs1.nav", "-o", "-", capsys=capsys)
    assert code == 1
    words = {"folder": "a folder", "fifo": "a FIFO (named pipe)", "symlink loop": "a symlink loop"}
    assert f"file `map.yaml` named by `world.map` is {words[what]}, not a regular file" in err
    assert "does not exist" not in err


def test_a_fifo_as_a_cache_entry_is_passed_over(office: Path, tmp_path: Path) -> None:
    cache = tmp_path / "cache"
    first = process(office, "roadmap", "--cache-dir", str(cache))
    assert first.returncode == 0, first.stderr
    [entry] = [p for p in cache.iterdir() if p.name.startswith("roadmap-")]
    entry.unlink()
    os.mkfifo(entry)
    again = process(office, "roadmap", "--cache-dir", str(cache))
    assert again.returncode == 0, again.stderr
    assert again.stdout == first.stdout


def test_graph_snippets_come_only_from_the_matching_program(
    office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert (
        run(office, "graph", "mcs1.nav", "--format", "json", "-o", "g.json", capsys=capsys)[0] == 0
    )
    graph = json.loads((office / "g.json").read_text(encoding="utf-8"))
    landmarks = office / "landmarks.yaml"  # without `pillar`, so the graph's search fails
    text = landmarks.read_text(encoding="utf-8")
    landmarks.write_text(text.replace("  pillar:\n", "  pillar_gone:\n"), encoding="utf-8")
    # A forged graph: one node whose text and span land on the first word of /etc/passwd.
    first = Path("/etc/passwd").read_text(encoding="utf-8").splitlines()[0]
    node = {**graph["nodes"][0], "landmark": "pillar", "text": first, "span": [1, 1, 1, 2, 0, 1]}
    forged = {**graph, "entry": 0, "nodes": [node], "edges": []}
    cases = [
        (graph, "mcs1.nav", True),
        (graph, "/etc/passwd", False),
        (graph, "broken.nav", False),
        (forged, "/etc/passwd", False),
    ]
    for data, program, snippet in cases:
        data["program"] = program
        (office / "bad.json").write_text(json.dumps(data), encoding="utf-8")
        code, _, err = run(office, "compile", "--graph", "bad.json", "-o", "x.json", capsys=capsys)
        assert code == 1 and "error[E510]" in err
        assert ("4 | go to pillar" in err) is snippet, err
        assert "root:" not in err and first not in err.replace(f"`{first}`", "")


# --- unbounded work: aliases, nesting, huge numbers, sizes ---------------------------------------


@pytest.mark.parametrize("file", ["landmarks.yaml", "rig.yaml", "map.yaml"])
def test_alias_bombs_are_refused_at_once(
    office: Path, file: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = office / file
    path.write_text(BOMB + path.read_text(encoding="utf-8"), encoding="utf-8")
    start = time.perf_counter()
    command = (
        ["pano", "build", "--keyframe", "12", "-o", "p.png"]
        if file == "rig.yaml"
        else ["compile", "mcs1.nav", "-o", "-"]
    )
    code, out, err = run(office, *command, capsys=capsys)
    assert time.perf_counter() - start < 10
    assert code == 1 and out == ""
    assert "aliases expand to more than 100000 values" in err
    assert f"{file}:6:" in err  # the alias where the expansion passed the bound
    assert len(err) < 5000


@pytest.mark.parametrize("file", ["landmarks.yaml", "rig.yaml", "map.yaml"])
def test_deep_yaml_is_a_diagnostic(
    office: Path, file: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = office / file
    path.write_text(f"deep: {'[' * 600}{']' * 600}\n" + path.read_text(encoding="utf-8"))
    command = (
        ["pano", "build", "--keyframe", "12", "-o", "p.png"]
        if file == "rig.yaml"
        else ["compile", "mcs1.nav", "-o", "-"]
    )
    code, _, err = run(office, *command, capsys=capsys)
    assert code == 1 and "nested more than 200 levels deep" in err and f"{file}:1:" in err


def test_deep_toml_is_a_diagnostic(office: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with (office / "world.toml").open("a", encoding="utf-8") as handle:
        handle.write(f"[extra]\nx = {'[' * 600}{']' * 600}\n")
    code, _, err = run(office, "compile", "mcs1.nav", "-o", "-", capsys=capsys)
    assert code == 1 and "error[E301]: `world.toml` is nested too deeply" in err


@pytest.mark.parametrize(
    ("file", "old", "new", "words"),
    [
        ("world.toml", "k = 5", f"k = {HUGE}", "`world.toml` has a number too long to read"),
        ("landmarks.yaml", "keyframe: 37", f"keyframe: {HUGE}", "more than 4300 digits"),
        ("map.yaml", "negate: 0", f"negate: {HUGE}", "more than 4300 digits"),
        ("rig.yaml", "width: 960", f"width: {HUGE}", "more than 4300 digits"),
    ],
)
def test_numbers_over_4300_digits_are_diagnostics(
    office: Path, file: str, old: str, new: str, words: str, capsys: pytest.CaptureFixture[str]
) -> None:
    replace_in(office / file, old, new)
    command = (
        ["pano", "build", "--keyframe", "12", "-o", "p.png"]
        if file == "rig.yaml"
        else ["compile", "mcs1.nav", "-o", "-"]
    )
    code, _, err = run(office, *command, capsys=capsys)
    assert code == 1 and words in err and "internal error" not in err


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ('{"keyposes": ' + "[" * 100_000 + "]" * 100_000 + ', "edges": []}', "nested too deeply"),
        ('{"keyposes": [{"id": ' + HUGE + '}], "edges": []}', "a number too long to read"),
        ('{"keyposes": [], "edges": [],\n "keyposes": []}', "key `keyposes` appears twice"),
    ],
    ids=["deep", "huge", "duplicate-key"],
)
def test_json_pose_graph_limits(
    office: Path, text: str, words: str, capsys: pytest.CaptureFixture[str]
) -> None:
    (office / "posegraph.json").write_text(text, encoding="utf-8")
    replace_in(office / "world.toml", '"posegraph.g2o"', '"posegraph.json"')
    code, _, err = run(office, "roadmap", capsys=capsys)
    assert code == 1 and words in err
    assert "posegraph.json:" in err


@pytest.mark.parametrize("body", ["[" * 100_000 + "]" * 100_000, HUGE])
def test_graph_json_limits(office: Path, body: str, capsys: pytest.CaptureFixture[str]) -> None:
    (office / "g.json").write_text('{"format": "navlang.graph/2", "x": ' + body + "}")
    code, _, err = run(office, "compile", "--graph", "g.json", "-o", "x.json", capsys=capsys)
    assert code == 1 and "error[E040]: graph file" in err and "g.json:1:" in err


def test_a_huge_keyframe_is_refused_by_its_header(
    office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    def chunk(kind: bytes, data: bytes) -> bytes:
        return (
            struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
        )

    header = struct.pack(">IIBBBBB", 30000, 30000, 8, 0, 0, 0, 0)
    png = (
        b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"\0" * 30001))
    )
    (office / "keyframes" / "12" / "cam0.jpg").unlink()
    (office / "keyframes" / "12" / "cam0.png").write_bytes(png + chunk(b"IEND", b""))
    start = time.perf_counter()
    code, _, err = run(office, "pano", "build", "--keyframe", "12", "-o", "p.png", capsys=capsys)
    assert time.perf_counter() - start < 5  # decoding it would take seconds and gigabytes
    assert code == 1 and "is 30000×30000 but the rig says camera `cam0` is 960×600" in err


@pytest.mark.parametrize(
    ("k", "code", "words"), [("100", 0, "W341"), ("10000000", 1, "at most 1000")]
)
def test_k_is_bounded(
    office: Path, k: str, code: int, words: str, capsys: pytest.CaptureFixture[str]
) -> None:
    replace_in(office / "world.toml", "k = 5", f"k = {k}")
    found, _, err = run(office, "compile", "mcs1.nav", "-o", "x.json", capsys=capsys)
    assert found == code and words in err and "world.toml:14:5" in err


# --- wrong words -----------------------------------------------------------------------------


def test_a_frame_with_a_newline_is_refused(
    office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    replace_in(office / "world.toml", 'frame = "map"', 'frame = "map\\nwaypoints: {}"')
    code, _, err = run(
        office, "compile", "mcs1.nav", "--format", "nav2-yaml", "-o", "x.yaml", capsys=capsys
    )
    assert code == 1 and "`world.frame` must be a frame name" in err
    assert not (office / "x.yaml").exists()


@pytest.mark.parametrize(
    ("token", "words"),
    [
        ("1_0", "has `1_0` where a number belongs"),
        ("١٠", "U+0661 (arabic-indic digit one)"),
        ("１０", "U+FF11 (fullwidth digit one)"),
        ("10\u00a00", "U+00A0 (no-break space)"),
        ("10\x0b0", "U+000B"),
        ("9223372036854775808", "an id beyond ±2^53"),
    ],
)
def test_g2o_is_ascii(
    office: Path, token: str, words: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = office / "posegraph.g2o"
    path.write_text(f"VERTEX_SE2 {token} 0 0 0\n" + path.read_text(encoding="utf-8"))
    code, _, err = run(office, "roadmap", capsys=capsys)
    assert code == 1 and "error[E312]" in err and words in err and "posegraph.g2o:1:" in err


def test_a_huge_avoid_radius_says_it_is_too_large(
    office: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (office / "r.nav").write_text(f"start at door\navoid pillar within {HUGE} m\ngo to exit\n")
    code, _, err = run(office, "check", "r.nav", capsys=capsys)
    assert code == 1 and "avoid distance is too large" in err and "non-negative" not in err
    assert len(err) < 2000
