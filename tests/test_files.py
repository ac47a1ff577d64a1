"""The rules of the one read path and the one write path (navlang/files.py).

Devices are made with `mknod` inside the test folder (root only; those cases skip otherwise),
never the machine's own: `/dev/null` replaced by a regular file would break the machine.
"""

from __future__ import annotations

import os
import stat
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from navlang import files
from navlang.files import ReadError, WriteError, read_regular, what_is, write_atomic

ROOT_ONLY = pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() != 0, reason="mknod needs root"
)


def device(folder: Path, name: str, major: int, minor: int) -> Path:
    """A character device node in the test folder (1,3 is a null device, 1,7 a full one)."""
    path = folder / name
    os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(major, minor))
    return path


class FifoReader:
    """A thread that opens a FIFO for reading (waiting in open() until a writer comes, as
    `cat pipe` does) and collects everything written to it."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.data = b""
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self) -> None:
        with self.path.open("rb") as handle:
            self.data = handle.read()

    def result(self) -> bytes:
        self.thread.join(timeout=10)
        return self.data


def write_when_read(path: Path, data: bytes) -> None:
    """write_atomic, once the reader thread is waiting in open() (a moment after it starts)."""
    for _ in range(200):
        try:
            write_atomic(path, data)
            return
        except WriteError as exc:
            assert "no process is reading" in str(exc)
            time.sleep(0.05)
    raise AssertionError("the reader never opened the FIFO")


@pytest.fixture
def fifo(tmp_path: Path) -> Iterator[Path]:
    path = tmp_path / "pipe"
    os.mkfifo(path)
    yield path


# --- writing --------------------------------------------------------------------------------


def test_new_file_gets_the_umask_mode_and_no_temporary_is_left(tmp_path: Path) -> None:
    target = tmp_path / "deep" / "out.json"
    write_atomic(target, "{}\n", parents=True)
    assert target.read_text(encoding="utf-8") == "{}\n"
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~umask
    assert [p.name for p in target.parent.iterdir()] == ["out.json"]


def test_an_edit_keeps_the_mode(tmp_path: Path) -> None:
    target = tmp_path / "secret.nav"
    target.write_text("old\n", encoding="utf-8")
    target.chmod(0o600)
    write_atomic(target, "new\n")
    assert target.read_text(encoding="utf-8") == "new\n"
    assert stat.S_IMODE(target.stat().st_mode) == 0o600


def test_a_symlink_is_followed_and_its_target_replaced(tmp_path: Path) -> None:
    shared = tmp_path / "shared"
    shared.mkdir()
    real = shared / "landmarks.yaml"
    real.write_text("old\n", encoding="utf-8")
    real.chmod(0o640)
    link = tmp_path / "landmarks.yaml"
    link.symlink_to(Path("shared") / "landmarks.yaml")
    write_atomic(link, "new\n")
    assert link.is_symlink(), "the link stays a link"
    assert real.read_text(encoding="utf-8") == "new\n"
    assert stat.S_IMODE(real.stat().st_mode) == 0o640
    assert sorted(p.name for p in shared.iterdir()) == ["landmarks.yaml"]


def test_a_dangling_symlink_creates_its_target(tmp_path: Path) -> None:
    link = tmp_path / "out.json"
    link.symlink_to("made.json")
    write_atomic(link, "x")
    assert link.is_symlink() and (tmp_path / "made.json").read_text(encoding="utf-8") == "x"


def test_a_missing_folder_is_made_only_when_asked(tmp_path: Path) -> None:
    with pytest.raises(WriteError, match=r"the folder \S*/nof2 does not exist"):
        write_atomic(tmp_path / "nof2" / "j.xml", "x")
    assert list(tmp_path.iterdir()) == []
    write_atomic(tmp_path / "nof2" / "deep" / "j.xml", "x", parents=True)
    assert (tmp_path / "nof2" / "deep" / "j.xml").read_text(encoding="utf-8") == "x"


def test_a_dangling_symlink_into_a_missing_folder_makes_no_folder(tmp_path: Path) -> None:
    link = tmp_path / "x.json"
    link.symlink_to(Path("nowhere") / "deep" / "x.json")
    with pytest.raises(WriteError, match=r"symlink to \S*/nowhere/deep/x.json, and the folder"):
        write_atomic(link, "x")
    assert [p.name for p in tmp_path.iterdir()] == ["x.json"]


def test_a_file_where_the_folder_should_be_is_named(tmp_path: Path) -> None:
    (tmp_path / "notes").write_text("mine\n", encoding="utf-8")
    with pytest.raises(WriteError, match=r"the folder \S*/notes is a regular file, not a folder$"):
        write_atomic(tmp_path / "notes" / "out.json", "x")


def test_unfollowed_a_symlink_at_the_name_is_replaced_not_written_through(
    tmp_path: Path,
) -> None:
    victim = tmp_path / "victim"
    victim.write_text("precious\n", encoding="utf-8")
    entry = tmp_path / "entry.bin"
    entry.symlink_to(victim)
    write_atomic(entry, "entry\n", follow_symlinks=False)
    assert victim.read_text(encoding="utf-8") == "precious\n"
    assert not entry.is_symlink() and entry.read_text(encoding="utf-8") == "entry\n"


def test_unfollowed_a_fifo_at_the_name_is_replaced_without_waiting(fifo: Path) -> None:
    write_atomic(fifo, "entry\n", follow_symlinks=False)
    assert stat.S_ISREG(os.lstat(fifo).st_mode)


def test_a_symlink_loop_is_a_write_error(tmp_path: Path) -> None:
    loop = tmp_path / "loop"
    loop.symlink_to("loop")
    with pytest.raises(WriteError, match="symlink loop"):
        write_atomic(loop, "x")


def test_a_hard_link_is_replaced_with_a_warning(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "a.nav"
    target.write_text("old\n", encoding="utf-8")
    other = tmp_path / "b.nav"
    os.link(target, other)
    write_atomic(target, "new\n")
    assert target.read_text(encoding="utf-8") == "new\n"
    assert other.read_text(encoding="utf-8") == "old\n"
    assert "1 other hard link" in capsys.readouterr().err


def test_a_folder_is_refused(tmp_path: Path) -> None:
    with pytest.raises(WriteError, match="is a folder"):
        write_atomic(tmp_path, "x")


def test_a_fifo_is_written_through_not_replaced(fifo: Path) -> None:
    reader = FifoReader(fifo)
    write_when_read(fifo, b"through the pipe\n")
    assert reader.result() == b"through the pipe\n"
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


def test_a_fifo_nobody_reads_is_an_error_not_a_hang(fifo: Path) -> None:
    with pytest.raises(WriteError, match="it is a FIFO that no process is reading"):
        write_atomic(fifo, "x")
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


@ROOT_ONLY
def test_a_character_device_is_written_through_not_replaced(tmp_path: Path) -> None:
    null = device(tmp_path, "null", 1, 3)
    write_atomic(null, "discarded\n")
    assert stat.S_ISCHR(os.stat(null).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["null"]


@ROOT_ONLY
def test_a_full_device_is_a_write_error(tmp_path: Path) -> None:
    full = device(tmp_path, "full", 1, 7)
    with pytest.raises(WriteError, match="no space left"):
        write_atomic(full, "x")
    assert stat.S_ISCHR(os.stat(full).st_mode)


def test_stale_temporaries_of_our_naming_are_removed(tmp_path: Path) -> None:
    old = time.time() - files.STALE_SECONDS - 60
    stale = tmp_path / ".mcs1.path.json.navlang-k2j_x9qa.tmp"
    fresh = tmp_path / ".mcs2.path.json.navlang-abcdefgh.tmp"
    # Users' own hidden files, of the shape navlang's temporaries had before the marker.
    theirs = [tmp_path / ".budget.20240101.tmp", tmp_path / ".notes.tmp"]
    for path in (stale, fresh, *theirs):
        path.write_text("left by a killed run", encoding="utf-8")
    for path in (stale, *theirs):
        os.utime(path, (old, old))
    write_atomic(tmp_path / "mcs3.path.json", "{}\n")
    assert all(path.exists() for path in theirs), "a file not of our naming is never touched"
    assert not stale.exists(), "an old temporary of ours goes"
    assert fresh.exists(), "a recent one may belong to a write under way"


def test_a_write_makes_its_temporary_of_the_naming_that_is_removed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen: list[str] = []
    real_fsync = os.fsync

    def fsync(fd: int) -> None:
        seen.extend(p.name for p in tmp_path.iterdir())
        real_fsync(fd)

    monkeypatch.setattr(files.os, "fsync", fsync)
    write_atomic(tmp_path / "mcs1.path.json", "{}\n")
    (temporary,) = seen
    assert files._OUR_TEMPORARY.fullmatch(temporary), temporary
    assert temporary.startswith(".mcs1.path.json.navlang-")


# --- reading --------------------------------------------------------------------------------


def test_a_regular_file_is_read(tmp_path: Path) -> None:
    path = tmp_path / "a.nav"
    path.write_bytes(b"start at door\n")
    assert read_regular(path, 100) == b"start at door\n"
    assert what_is(path) == "a regular file"


def test_a_file_over_the_limit_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "a.nav"
    path.write_bytes(b"x" * 101)
    with pytest.raises(ReadError) as caught:
        read_regular(path, 100)
    assert caught.value.kind == "size" and "larger than 100 bytes" in caught.value.reason


def test_a_symlink_to_a_file_is_read(tmp_path: Path) -> None:
    (tmp_path / "real.nav").write_bytes(b"x")
    (tmp_path / "link.nav").symlink_to("real.nav")
    assert read_regular(tmp_path / "link.nav", 10) == b"x"


@pytest.mark.parametrize(
    ("make", "kind", "words"),
    [
        (lambda p: p.mkdir(), "type", "is a folder"),
        (lambda p: os.mkfifo(p), "type", "is a FIFO (named pipe)"),
        (lambda p: p.symlink_to(p.name), "type", "is a symlink loop"),
        (lambda p: p.symlink_to("gone"), "missing", "is a symlink to `gone`, which does not"),
        (lambda p: None, "missing", "does not exist"),
    ],
    ids=["folder", "fifo", "symlink-loop", "dangling-symlink", "missing"],
)
def test_what_is_not_a_regular_file_is_named(tmp_path: Path, make, kind: str, words: str) -> None:
    path = tmp_path / "input"
    make(path)
    with pytest.raises(ReadError) as caught:
        read_regular(path, 1000)  # a FIFO would hang a plain open(): this returns at once
    assert caught.value.kind == kind
    assert caught.value.reason.startswith(words)


@ROOT_ONLY
def test_a_device_is_named_and_never_read(tmp_path: Path) -> None:
    zero = device(tmp_path, "zero", 1, 5)
    with pytest.raises(ReadError, match="is a character device"):
        read_regular(zero, 1000)
    assert what_is(zero) == "a character device"


def test_a_full_stdout_is_a_stdout_error(tmp_path: Path) -> None:
    class Full:
        def write(self, text: str) -> int:
            raise OSError(28, "No space left on device")

        def flush(self) -> None:
            raise OSError(28, "No space left on device")

    guarded = files.GuardedStream(Full())  # type: ignore[arg-type]
    with pytest.raises(files.StdoutError, match="cannot write to standard output"):
        guarded.write("x")


def test_a_name_with_a_nul_is_no_file(tmp_path: Path) -> None:
    # Fuzz finding 12: a graph JSON's `program` holding "\u0000" made os.stat raise ValueError.
    named = tmp_path / "a\x00b.nav"
    with pytest.raises(ReadError, match="NUL"):
        read_regular(named, 100)
    assert what_is(named) is None
