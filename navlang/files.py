"""The one read path and the one write path of every command and face.

Reading: only a regular file is read, never more than the caller's limit, and anything else
is named for what it is (a folder, a FIFO, a device, a symlink loop) rather than "does not
exist". A FIFO or a device is never opened for reading, so no read can hang or run forever.

Writing: a regular file (or a new path) is replaced atomically, so a reader or a crash never
sees half a file; the file keeps its mode and owner, a symlink is followed and its target
replaced atomically in the target's folder, and a file with other hard links is replaced with
a warning (the other names keep the old bytes). A character device or a FIFO is written
through, never renamed over: `-o /dev/null` must leave `/dev/null` a device. Missing folders
are made only when the caller asks (`--out-dir`, a cache folder), so a typo in a file name
does not scatter folders about. In a folder that others write into too (a shared cache) the
caller asks that nothing be followed: the name itself is replaced, so a symlink planted there
cannot redirect the write. Temporaries of our own naming (`.NAME.navlang-`, 8 random
characters, `.tmp`) that a killed run left behind are removed on a later write into that
folder.

Stdlib only, and no command-line types: the CLI, the language server and the studio all read
and write through here, and each turns `ReadError`/`WriteError` into its own kind of failure.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import stat
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

# A temporary left by a killed write is removed once it is this old: a live write from another
# process finishes in far less, so an old one can only be an orphan.
STALE_SECONDS = 15 * 60
# The marker tells our temporaries from a user's own hidden files (`.budget.20240101.tmp`),
# which the removal of stale temporaries must never touch.
_TEMPORARY_MARKER = "navlang-"
# What `mkstemp(prefix=f".NAME.{_TEMPORARY_MARKER}", suffix=".tmp")` makes: 8 characters of
# its alphabet.
_OUR_TEMPORARY = re.compile(r"\..+\." + _TEMPORARY_MARKER + r"[a-z0-9_]{8}\.tmp")
SYMLINK_LOOP = "symlink loop (the link points back at itself)"
# Folders already cleaned of stale temporaries by this process (one scan per folder per run).
_cleaned: set[str] = set()


class ReadError(OSError):
    """An input that was not read. `reason` completes "`NAME` …" in the user's words
    ("is a folder, not a file", "does not exist"); `kind` is what callers may report
    differently: "missing" (nothing there), "type" (not a regular file), "size" (over the
    limit) or "os" (the system refused, e.g. permission denied). It is an OSError, so code
    that reads files and handles OSError handles it too."""

    def __init__(self, reason: str, kind: str) -> None:
        super().__init__(reason)
        self.reason = reason
        self.kind = kind

    @property
    def missing(self) -> bool:
        return self.kind == "missing"


class WriteError(Exception):
    """A file could not be written; the message names it and says why."""


def kind_of(mode: int) -> str:
    """Words for a file type, as in "`x` is a FIFO (named pipe)"."""
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def size_words(n: int) -> str:
    for unit, name in ((2**30, "GB"), (2**20, "MB"), (2**10, "KB")):
        if n % unit == 0:
            return f"{n // unit} {name}"
    return f"{n} bytes"


def read_regular(path: Path, limit: int) -> bytes:
    """The bytes of `path` if it is a regular file (symlinks followed) of at most `limit`
    bytes; else `ReadError` saying what it is."""
    _regular_status(path)
    nonblocking = getattr(os, "O_NONBLOCK", 0)
    try:
        # Non-blocking, so that a FIFO swapped in since the check cannot hang the open.
        fd = os.open(path, os.O_RDONLY | nonblocking | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise _read_failure(path, exc) from None
    try:
        status = os.fstat(fd)
        if not stat.S_ISREG(status.st_mode):
            raise ReadError(f"is {kind_of(status.st_mode)}, not a regular file", "type")
        if status.st_size > limit:
            raise ReadError(_too_large(limit), "size")
        chunks: list[bytes] = []
        size = 0
        # Read to the limit, not to the size stat gave: the file may grow while it is read.
        while size <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > limit:
            raise ReadError(_too_large(limit), "size")
        return b"".join(chunks)
    except ReadError:
        raise
    except OSError as exc:
        raise _read_failure(path, exc) from None
    finally:
        os.close(fd)


def what_is(path: Path) -> str | None:
    """Words for what `path` is ("a regular file", "a folder", "a FIFO (named pipe)", "a
    symlink loop"), symlinks followed; None when nothing is there."""
    try:
        return "a regular file" if stat.S_ISREG(mode := os.stat(path).st_mode) else kind_of(mode)
    except ValueError:  # a NUL in the name: no file can be there
        return None
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            return "a symlink loop"
        if isinstance(exc, FileNotFoundError | NotADirectoryError):
            return None
        return "a path that cannot be examined"


def _regular_status(path: Path) -> os.stat_result:
    try:
        status = os.stat(path)
    except ValueError:
        # os.stat refuses a NUL in the name before asking the system; no file can be named so.
        raise ReadError("cannot be a file: its name holds a NUL character", "missing") from None
    except OSError as exc:
        raise _read_failure(path, exc) from None
    if not stat.S_ISREG(status.st_mode):
        what = kind_of(status.st_mode)
        raise ReadError(
            "is a folder, not a file" if what == "a folder" else f"is {what}, not a regular file",
            "type",
        )
    return status


def _too_large(limit: int) -> str:
    return f"is larger than {size_words(limit)}, the limit for this kind of file"


def _read_failure(path: Path, exc: OSError) -> ReadError:
    if exc.errno == errno.ELOOP:
        return ReadError(f"is a {SYMLINK_LOOP}", "type")
    if isinstance(exc, FileNotFoundError):
        if os.path.islink(path):
            target = os.readlink(path)
            return ReadError(f"is a symlink to `{target}`, which does not exist", "missing")
        return ReadError("does not exist", "missing")
    if isinstance(exc, NotADirectoryError):
        return ReadError("does not exist (a folder on its path is a file)", "missing")
    return ReadError(f"cannot be read: {(exc.strerror or str(exc)).lower()}", "os")


# --- writing ----------------------------------------------------------------------------


def _warn_on_stderr(message: str) -> None:
    sys.stderr.write(f"navlang: warning: {message}\n")


# Where write warnings (hard links) go; every face writes its logs to stderr.
warn: Callable[[str], None] = _warn_on_stderr


def write_atomic(
    path: Path, data: bytes | str, *, parents: bool = False, follow_symlinks: bool = True
) -> None:
    """Write `data` to `path` by the rules above; `WriteError` naming `path` on failure.
    `parents` makes missing folders. `follow_symlinks=False` replaces whatever is at the name
    (a symlink, a FIFO, a file) with a new file of the umask's mode, never writing through."""
    payload = data.encode("utf-8") if isinstance(data, str) else data
    try:
        status: os.stat_result | None = None
        target = path
        if follow_symlinks:
            target = _link_target(path)
            # Nothing there yet, or no folder to hold it (said below, naming the folder).
            with contextlib.suppress(FileNotFoundError, NotADirectoryError):
                status = os.stat(target)
        if status is not None and (stat.S_ISCHR(status.st_mode) or stat.S_ISFIFO(status.st_mode)):
            _write_through(target, payload, status.st_mode)
            return
        if status is not None and not stat.S_ISREG(status.st_mode):
            raise WriteError(f"cannot write {path}: it is {kind_of(status.st_mode)}")
        if status is not None and status.st_nlink > 1:
            warn(
                f"{path} has {status.st_nlink - 1} other hard link(s); they keep the old "
                "contents (the new file replaces this name only)"
            )
        directory = target.parent
        if parents:
            directory.mkdir(parents=True, exist_ok=True)
        elif problem := _folder_problem(directory):
            via = "" if target == path else f"it is a symlink to {target.as_posix()}, and "
            raise WriteError(
                f"cannot write {path}: {via}the folder {directory.as_posix()} {problem}"
            )
        _replace(target, payload, status)
    except OSError as exc:
        # The system's "No such file or directory" starts lower case mid-sentence; our own
        # words (a FIFO) keep their capitals.
        said = exc.strerror or str(exc)
        raise WriteError(f"cannot write {path}: {said[:1].lower()}{said[1:]}") from exc


def _folder_problem(directory: Path) -> str | None:
    what = what_is(directory)
    if what is None:
        return "does not exist; create it first"
    # One that cannot be examined fails the write itself, with the system's words.
    if what in ("a folder", "a path that cannot be examined"):
        return None
    return f"is {what}, not a folder"


def _link_target(path: Path) -> Path:
    """The file a chain of symlinks ends at (possibly not existing yet): an in-place edit
    writes there, so every name of a shared file sees it."""
    seen = 0
    while os.path.islink(path):
        seen += 1
        if seen > 40:
            raise OSError(errno.ELOOP, SYMLINK_LOOP)
        link = Path(os.readlink(path))
        path = link if link.is_absolute() else path.parent / link
    return path


def _write_through(target: Path, payload: bytes, mode: int) -> None:
    """Write into a device or FIFO as `cat > target` would, but never wait for a reader
    that is not there."""
    flags = os.O_WRONLY | getattr(os, "O_CLOEXEC", 0)
    if stat.S_ISFIFO(mode):
        flags |= getattr(os, "O_NONBLOCK", 0)
    try:
        fd = os.open(target, flags)
    except OSError as exc:
        if exc.errno == errno.ENXIO:
            raise OSError(exc.errno, "it is a FIFO that no process is reading") from None
        raise
    try:
        os.set_blocking(fd, True)
        view = memoryview(payload)
        while view:
            view = view[os.write(fd, view) :]
    finally:
        os.close(fd)


def _replace(target: Path, payload: bytes, status: os.stat_result | None) -> None:
    import tempfile  # with shutil, bz2, lzma and random: a few ms `navlang check` never needs

    directory = target.parent
    _remove_stale_temporaries(directory)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{target.name}.{_TEMPORARY_MARKER}", suffix=".tmp", dir=directory
    )
    try:
        if status is None:
            # mkstemp makes the file private; give it the mode a plain open() would have.
            os.fchmod(fd, 0o666 & ~_umask())
        else:
            _keep_owner(fd, status)
            os.fchmod(fd, stat.S_IMODE(status.st_mode))
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _keep_owner(fd: int, status: os.stat_result) -> None:
    fchown: Callable[[int, int, int], None] | None = getattr(os, "fchown", None)
    if fchown is None or (status.st_uid, status.st_gid) == (os.geteuid(), os.getegid()):
        return
    # Only root may give a file away; otherwise the file becomes ours, as any rewrite makes it.
    with contextlib.suppress(PermissionError):
        fchown(fd, status.st_uid, status.st_gid)


def _remove_stale_temporaries(directory: Path) -> None:
    key = os.path.abspath(directory)
    if key in _cleaned:
        return
    _cleaned.add(key)
    cutoff = time.time() - STALE_SECONDS
    uid = os.geteuid() if hasattr(os, "geteuid") else None
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return
    for entry in entries:
        if not _OUR_TEMPORARY.fullmatch(entry.name):
            continue
        try:
            status = entry.stat(follow_symlinks=False)
            mine = uid is None or status.st_uid == uid
            if stat.S_ISREG(status.st_mode) and mine and status.st_mtime < cutoff:
                os.unlink(entry.path)
        except OSError:
            continue  # another process removed or renamed it first


def _umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current


# --- standard output --------------------------------------------------------------------


class StdoutError(WriteError):
    """Standard output could not be written (a full disk, a closed pipe)."""


class GuardedStream:
    """A text stream whose write failures are `StdoutError`, so a full stdout is "cannot
    write to standard output", not an internal error."""

    def __init__(self, stream: TextIO) -> None:
        self._stream = stream
        self.written = False

    def write(self, text: str) -> int:
        self.written = self.written or bool(text)
        try:
            return self._stream.write(text)
        except OSError as exc:
            raise _stdout_failure(self._stream, exc) from exc

    def flush(self) -> None:
        try:
            self._stream.flush()
        except OSError as exc:
            raise _stdout_failure(self._stream, exc) from exc

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


def _stdout_failure(stream: TextIO, exc: OSError) -> StdoutError:
    # Nothing more can reach the reader; point the descriptor at the null device so the
    # interpreter's own flush at exit does not fail a second time with a traceback.
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, stream.fileno())
        os.close(null)
    except (OSError, ValueError, AttributeError):
        pass
    return StdoutError(f"cannot write to standard output: {(exc.strerror or str(exc)).lower()}")
