"""The one write path of every command and face: files are replaced atomically, so a reader (or
a crash) never sees a half-written file.

Stdlib only, and no command-line types: the CLI, the language server and the studio all write
through here, and each turns `WriteError` into its own kind of failure.
"""

from __future__ import annotations

import os
from pathlib import Path


class WriteError(Exception):
    """A file could not be written; the message names it and says why."""


def write_atomic(path: Path, data: bytes | str) -> None:
    """Write via a temporary file in the same folder and rename."""
    import tempfile  # with shutil, bz2, lzma and random: a few ms `navlang check` never needs

    payload = data.encode("utf-8") if isinstance(data, str) else data
    directory = path.parent if str(path.parent) else Path(".")
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
        try:
            # mkstemp makes the file private; give it the mode a plain open() would have.
            os.fchmod(fd, 0o666 & ~_umask())
            with os.fdopen(fd, "wb") as handle:
                handle.write(payload)
                handle.flush()
                os.fsync(handle.fileno())
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError as exc:
        raise WriteError(f"cannot write {path}: {exc.strerror or exc}") from exc


def _umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current
