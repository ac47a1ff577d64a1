"""`navlang studio` as a process: the URL with the token is the first line on stdout, the
server answers it, Ctrl-C stops it cleanly; bad command lines exit 2."""

from __future__ import annotations

import signal
import subprocess
import sys
import urllib.request
from pathlib import Path

import pytest

COMMAND = [sys.executable, "-c", "import sys; from navlang.cli import main; sys.exit(main())"]


def test_prints_the_url_serves_it_and_stops_on_ctrl_c(world: Path) -> None:
    process = subprocess.Popen(
        [*COMMAND, "studio", str(world / "mcs1.nav"), "--no-browser"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert process.stdout is not None
        url = process.stdout.readline().strip()
        assert url.startswith("http://127.0.0.1:") and "/?token=" in url
        with urllib.request.urlopen(url, timeout=30) as response:
            assert response.status == 200 and b"navlang studio" in response.read()
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=30) == 0
        assert process.stderr is not None and "studio stopped" in process.stderr.read()
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--host", "0.0.0.0"], "--allow-remote"),
        (["--port", "70000"], "--port"),
    ],
)
def test_bad_command_lines_exit_2(world: Path, extra: list[str], message: str) -> None:
    done = subprocess.run(
        [*COMMAND, "studio", str(world), "--no-browser", *extra],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2 and message in done.stderr
    assert done.stdout == ""


def test_a_program_outside_the_world_folder_is_refused(world: Path, tmp_path: Path) -> None:
    outside = tmp_path / "away.nav"
    outside.write_text("start at door\n", encoding="utf-8")
    done = subprocess.run(
        [*COMMAND, "studio", str(outside), "--world", str(world), "--no-browser"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2 and "outside the world's folder" in done.stderr
