"""The grammar ships inside the wheel, and an installed wheel parses programs on its own."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_wheel_carries_the_grammar_and_parses_from_its_install(tmp_path: Path) -> None:
    wheels = tmp_path / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", str(ROOT), "-w", str(wheels)],
        check=True,
        capture_output=True,
    )
    (wheel,) = wheels.glob("navlang-*.whl")
    assert "navlang/grammar/navlang.lark" in zipfile.ZipFile(wheel).namelist()

    target = tmp_path / "site"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "-q",
            "--no-deps",
            "--target",
            str(target),
            str(wheel),
        ],
        check=True,
        capture_output=True,
    )
    probe = (
        "import navlang, sys\n"
        "from navlang.lang.pipeline import front_end\n"
        "from navlang.source import SourceFile\n"
        "result = front_end(SourceFile('p.nav', 'start at a; go to b; stop at a\\n'))\n"
        "print(navlang.__file__)\n"
        "print(len(result.graph.nodes), [d.code for d in result.diagnostics])\n"
    )
    env = {**os.environ, "PYTHONPATH": str(target)}
    out = subprocess.run(
        [sys.executable, "-c", probe],
        check=True,
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
    ).stdout.splitlines()
    assert out[0].startswith(str(target)), out
    assert out[1] == "3 []"
