"""The command examples of the README and docs/ run, and print what the docs show.

Three kinds of fenced block are run, in document order, in one copy of `programs/` per
document (later blocks may read what earlier ones wrote):

- A **command block**: its first line is `cd FOLDER`, its other lines are `navlang ...`
  commands. What they print is not compared.
- A **transcript**: its first line is `$ cd FOLDER`, its other lines are `$ navlang ...`
  commands, each followed by the lines it prints: stderr and stdout together, in the order a
  terminal shows them, without colour (navlang colours only a terminal). A command that prints
  nothing is followed directly by the next `$` line.
- An **output block named in the prose**: a block of output whose command the text around it
  names, for a document that does not write it as a transcript; `PROSE_OUTPUTS` lists each
  with its folder and command, and its lines are compared as a transcript's.

`FOLDER` is relative to the repository root. A command must exit 0 unless its line ends with
`# exit N`. `/tmp/` in a command is the test's own folder, and that folder is written `/tmp/`
again in what the command prints. The only other tolerance is elision: a line that is exactly
`...` stands for one or more printed lines the document leaves out. Everything else must be
equal, line for line and character for character: none of these commands prints a time, a
count of CPUs or an absolute path of its own, so there is nothing more to tolerate (a line
that did vary would have to be left out with `...`).

A block that looks like navlang output (a diagnostic's `error[E...]:` header, a `wrote ...`
line) or that directly follows a command block, without being compared, fails
`test_every_shown_output_is_compared`.

Not run here: the README's first block (`pip install ... && navlang compile ...`, `pytest`),
which CI runs itself (`test_the_readme_first_line_prints_one_summary_line` checks what it says
that line prints); the README's "Your own data" commands (tests/test_readme_own_data.py);
docs/formats.md's picture commands, run from the repository root (tests/render redraws the
pictures and compares them); usage synopses such as `navlang pano build --keyframe K [...]`;
and docs/errors.md's examples (tests/test_docs_errors.py).
"""

from __future__ import annotations

import contextlib
import difflib
import io
import re
import shlex
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest

from navlang import cli

ROOT = Path(__file__).resolve().parent.parent

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
# docs/errors.md is generated from navlang/*/codes.py; its blocks are examples of input.
NOT_OUTPUT = {"errors.md"}
BLOCK = re.compile(r"^```[a-z]*\n(.*?)^```", re.S | re.M)
EXPECT = re.compile(r"\s+#\s*exit\s+(\d+)\s*$")
ELISION = "..."
LOOKS_LIKE_OUTPUT = re.compile(r"^(?:(?:error|warning)\[[EW]\d{3}\]: |wrote \S)", re.M)


@dataclass(frozen=True)
class ProseOutput:
    """An output block whose command is named in the prose around it."""

    copy: str  # a folder outside programs/ that the command needs, copied beside it
    folder: str
    command: str
    named: str  # what the prose says the output comes from (it must say it)


# (document, first line of the block) -> how it is printed.
PROSE_OUTPUTS = {
    (
        "language.md",
        "line  command                   iteration  from → to        metres  seconds  cumulative",
    ): ProseOutput(
        copy="tests/golden/compile/world",
        folder="tests/golden/compile/world/programs",
        command="navlang explain round2.nav",
        named="tests/golden/compile/world/programs/round2.nav",
    ),
}


@dataclass(frozen=True)
class Step:
    where: str  # doc:line, for messages
    folder: str
    command: str
    shown: tuple[str, ...] | None  # None: what it prints is not compared


@dataclass(frozen=True)
class Block:
    line: int  # of the opening fence
    end: int  # of the closing fence
    lines: tuple[str, ...]


def blocks(doc: Path) -> list[Block]:
    text = doc.read_text(encoding="utf-8")
    found = []
    for match in BLOCK.finditer(text):
        first = text.count("\n", 0, match.start()) + 1
        lines = tuple(match.group(1).split("\n")[:-1])
        found.append(Block(first, first + len(lines) + 1, lines))
    return found


def is_command_block(block: Block) -> bool:
    lines = block.lines
    return (
        len(lines) > 1
        and lines[0].startswith("cd ")
        and all(line.startswith("navlang ") for line in lines[1:])
    )


def is_transcript(block: Block) -> bool:
    return bool(block.lines) and block.lines[0].startswith("$ cd ")


def prose_output(doc: Path, block: Block) -> ProseOutput | None:
    return PROSE_OUTPUTS.get((doc.name, block.lines[0])) if block.lines else None


def transcript_steps(doc: Path, block: Block) -> list[Step]:
    folder = block.lines[0][len("$ cd ") :].strip()
    steps: list[tuple[int, str, list[str]]] = []
    for number, line in enumerate(block.lines[1:], start=block.line + 2):
        if line.startswith("$ "):
            assert line.startswith("$ navlang "), f"{doc.name}:{number}: not a navlang command"
            steps.append((number, line[2:], []))
        else:
            assert steps, f"{doc.name}:{number}: output after `$ cd`, before any command"
            steps[-1][2].append(line)
    return [Step(f"{doc.name}:{n}", folder, command, tuple(shown)) for n, command, shown in steps]


def examples(doc: Path) -> list[Step]:
    """The commands the document shows, in its order, with the output it shows for them."""
    found: list[Step] = []
    for block in blocks(doc):
        if is_transcript(block):
            found += transcript_steps(doc, block)
        elif is_command_block(block):
            folder = block.lines[0][3:].strip()
            for number, line in enumerate(block.lines[1:], start=block.line + 2):
                found.append(Step(f"{doc.name}:{number}", folder, line, None))
        elif (prose := prose_output(doc, block)) is not None:
            found.append(Step(f"{doc.name}:{block.line}", prose.folder, prose.command, block.lines))
    return found


DOCS_WITH_EXAMPLES = [doc for doc in DOCS if examples(doc)]


def run(command: str, out: Path) -> tuple[int, str]:
    """Exit code and everything the command prints, as a terminal would show it."""
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed), contextlib.redirect_stderr(printed):
        try:
            code = cli.main(shlex.split(command.replace("/tmp/", f"{out}/"))[1:])
        except SystemExit as exc:  # argparse's own usage errors
            code = exc.code if isinstance(exc.code, int) else 2
    text = printed.getvalue().replace(f"{out}/", "/tmp/")
    return code, text


def printed_lines(text: str) -> list[str]:
    return text.removesuffix("\n").split("\n") if text else []


def matches(shown: tuple[str, ...], printed: list[str]) -> bool:
    pattern = "".join(r"(?:.*\n)+" if line == ELISION else re.escape(line + "\n") for line in shown)
    return re.fullmatch(pattern, "".join(line + "\n" for line in printed)) is not None


def test_matching_tolerates_only_elision() -> None:
    assert matches(("a", "...", "d"), ["a", "b", "c", "d"])
    assert not matches(("a", "...", "d"), ["a", "d"])  # `...` leaves out at least one line
    assert not matches(("a", "d"), ["a", "d "])
    assert not matches(("a",), ["a", "b"])
    assert matches((), [])
    assert printed_lines("") == [] and printed_lines("x\n\ny\n") == ["x", "", "y"]


def test_the_readme_tour_is_run_and_compared() -> None:
    assert ROOT / "README.md" in DOCS_WITH_EXAMPLES
    shown = [step for step in examples(ROOT / "README.md") if step.shown is not None]
    assert {"navlang check .", "navlang explain rounds.nav"} <= {s.command for s in shown}


@pytest.mark.parametrize("doc", DOCS_WITH_EXAMPLES, ids=lambda p: p.name)
def test_doc_examples_print_what_they_show(
    doc: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    work = tmp_path / "repo"
    shutil.copytree(ROOT / "programs", work / "programs")
    for (name, _), prose in PROSE_OUTPUTS.items():
        if name == doc.name:
            shutil.copytree(ROOT / prose.copy, work / prose.copy)
    out = tmp_path / "out"
    out.mkdir()
    # A user's cache folder, as navlang has by default (conftest turns it off): `landmark find`
    # then describes each keyframe image once per document, not once per command.
    monkeypatch.setenv("NAVLANG_CACHE_DIR", str(tmp_path / "cache"))
    for step in examples(doc):
        match = EXPECT.search(step.command)
        expected = int(match.group(1)) if match else 0
        monkeypatch.chdir(work / step.folder)
        code, text = run(EXPECT.sub("", step.command), out)
        assert code == expected, f"{step.where}: `{step.command}` exited {code}\n{text}"
        if step.shown is not None and not matches(step.shown, printed_lines(text)):
            diff = "\n".join(
                difflib.unified_diff(
                    list(step.shown),
                    printed_lines(text),
                    "shown",
                    "printed",
                    lineterm="",
                )
            )
            pytest.fail(f"{step.where}: `{step.command}` prints otherwise:\n{diff}", False)


def test_every_shown_output_is_compared() -> None:
    for doc in DOCS:
        if doc.name in NOT_OUTPUT:
            continue
        text = doc.read_text(encoding="utf-8").split("\n")
        previous: Block | None = None
        for block in blocks(doc):
            compared = is_transcript(block) or prose_output(doc, block) is not None
            if not compared and not is_command_block(block):
                where = f"{doc.name}:{block.line}"
                looks = LOOKS_LIKE_OUTPUT.search("\n".join(block.lines))
                assert not looks, f"{where} shows navlang output: write it as a transcript"
                follows = previous is not None and is_command_block(previous)
                between = text[previous.end : block.line - 1] if previous else []
                assert not (follows and not "".join(between).strip()), (
                    f"{where} follows a command block: write the two as one transcript"
                )
            previous = block


def test_every_prose_output_is_in_its_document() -> None:
    for (name, first), prose in PROSE_OUTPUTS.items():
        doc = next(d for d in DOCS if d.name == name)
        assert any(b.lines and b.lines[0] == first for b in blocks(doc)), (name, first)
        assert prose.named in doc.read_text(encoding="utf-8"), (name, prose.named)


def test_the_readme_first_line_prints_one_summary_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # "compiles a shipped sample program into `programs/office/mcs1.path.json`, printing a
    # one-line summary of the path it wrote": the committed file, unchanged.
    (first,) = [b for b in blocks(ROOT / "README.md") if b.lines[0].startswith("pip install")]
    command = first.lines[0].split(" && ")[1]
    assert command == "navlang compile programs/office/mcs1.nav"
    shutil.copytree(ROOT / "programs", tmp_path / "programs")
    monkeypatch.chdir(tmp_path)
    code, text = run(command, tmp_path / "out")
    assert code == 0
    (line,) = printed_lines(text)
    assert line.startswith("wrote programs/office/mcs1.path.json: "), line
    written = (tmp_path / "programs/office/mcs1.path.json").read_bytes()
    assert written == (ROOT / "programs/office/mcs1.path.json").read_bytes()
