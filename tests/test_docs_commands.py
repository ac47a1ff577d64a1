"""Every command example in the README and docs/ runs, so the docs cannot rot.

An example is a fenced block whose first line is `cd <folder>` and whose other lines are
`navlang ...` commands. The blocks of one document run in order in one copy of `programs/`
(later blocks may read what earlier ones wrote); `/tmp/` in a command means the test's own
folder. A command must exit 0 unless its line ends with `# exit N`.
"""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest

from navlang import cli

ROOT = Path(__file__).resolve().parent.parent

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```[a-z]*\n(.*?)^```", re.S | re.M)
EXPECT = re.compile(r"\s+#\s*exit\s+(\d+)\s*$")


def examples(doc: Path) -> list[tuple[str, list[str]]]:
    found = []
    for block in BLOCK.findall(doc.read_text(encoding="utf-8")):
        lines = block.strip().splitlines() or [""]
        commands = lines[1:]
        is_example = lines[0].startswith("cd ") and commands
        if is_example and all(line.startswith("navlang ") for line in commands):
            found.append((lines[0][3:].strip(), commands))
    return found


DOCS_WITH_EXAMPLES = [doc for doc in DOCS if examples(doc)]


def test_the_readme_tour_is_run() -> None:
    assert ROOT / "README.md" in DOCS_WITH_EXAMPLES


@pytest.mark.parametrize("doc", DOCS_WITH_EXAMPLES, ids=lambda p: p.name)
def test_doc_examples_run(
    doc: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    work = tmp_path / "repo"
    shutil.copytree(ROOT / "programs", work / "programs")
    out = tmp_path / "out"
    out.mkdir()
    for folder, lines in examples(doc):
        monkeypatch.chdir(work / folder)
        for line in lines:
            match = EXPECT.search(line)
            expected = int(match.group(1)) if match else 0
            command = EXPECT.sub("", line).replace("/tmp/", f"{out}/")
            code = cli.main(shlex.split(command)[1:])
            captured = capsys.readouterr()
            assert code == expected, f"{doc.name}: `{line}` exited {code}\n{captured.err}"
