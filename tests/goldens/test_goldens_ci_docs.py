"""docs/ci.md's GitHub Actions examples, read as YAML and checked against the real parsers
(the matrix against the shard options, every option against navlang's and the plugin's); they
are not run."""

from __future__ import annotations

import io
import re
import shlex
import subprocess
import sys
import textwrap
from pathlib import Path

from ruamel.yaml import YAML

from navlang.cli import build_parser
from navlang.goldens.shard import parse_shard

DOC = Path(__file__).resolve().parents[2] / "docs" / "ci.md"


def yaml_blocks() -> list[object]:
    text = DOC.read_text(encoding="utf-8")
    blocks = re.findall(r"```yaml\n(.*?)```", text, flags=re.S)
    return [YAML(typ="safe").load(io.StringIO(textwrap.dedent(b))) for b in blocks]


def expand(command: str, shard: int) -> list[str]:
    return shlex.split(command.replace("${{ matrix.shard }}", str(shard)))


def test_the_workflow_runs_every_shard_of_the_matrix_once() -> None:
    workflow, plugin_steps = yaml_blocks()
    assert isinstance(workflow, dict) and isinstance(plugin_steps, list)
    job = workflow["jobs"]["golden"]
    shards = job["strategy"]["matrix"]["shard"]
    runs = [step["run"] for step in job["steps"] if "run" in step]
    (command,) = [r for r in runs if r.startswith("navlang test")]
    seen = set()
    for shard in shards:
        args = build_parser("test").parse_args(expand(command, shard)[1:])
        k, n = parse_shard(args.shard)
        assert n == len(shards) and args.cache_dir and args.junit_xml
        seen.add(k)
    assert seen == set(range(1, len(shards) + 1))
    uploads = [s for s in job["steps"] if s.get("uses", "").startswith("actions/upload-artifact")]
    assert uploads[0]["with"]["path"] == "navlang-${{ matrix.shard }}.xml"


def test_the_plugin_example_uses_options_that_exist() -> None:
    _, plugin_steps = yaml_blocks()
    assert isinstance(plugin_steps, list)
    (command,) = [s["run"] for s in plugin_steps if s["run"].startswith("pytest --navlang")]
    words = expand(command, 3)
    shard = words[words.index("--navlang-shard") + 1]
    assert parse_shard(shard) == (3, 4)
    options = {w.split("=")[0] for w in words if w.startswith("-")}
    shown = subprocess.run(
        [sys.executable, "-m", "pytest", "--help"], capture_output=True, text=True, timeout=300
    ).stdout
    for option in options:
        assert re.search(rf"(^|[\s,]){re.escape(option)}[\s=,]", shown, flags=re.M), option
