"""The example commands of docs/errors.md produce the code they document.

docs/errors.md is generated from the `CodeDoc` examples in navlang/*/codes.py, so the examples
are read from there (tests/test_codes.py keeps the page equal to them). An example is run here
when it is a command:

- a line whose command (before a `  # comment`) is `navlang ...` or a `&&` chain with a
  `navlang ...` step (`mkfifo pipe.nav && navlang check pipe.nav`); its other steps run in
  bash, `cd DIR` moves the test itself;
- or lines of a file with the command in a comment (`VERTEX_SE2 -1 0 0 0   # then navlang
  roadmap --export graph.geojson`): `SETUPS` says which file the lines are put in.

Each runs in a fresh copy of programs/office, with `/tmp` standing for a folder of the test's
own that has no world above it. The example's `navlang` command must exit with the code's
exit code (1 for an E code, 2 for the command line's own E90x, 0 for a W code), print the code
and no internal error.

`SETUPS` holds what an example needs beyond the office world and its own lines, each marked
with whether the example says so (`stated`: in its text or comment) or not; without an
unstated one the example, run as written in the office, fails or gives another code.
`FASTER` only saves time. `WRONG` lists the examples that do not produce their code even so:
strict xfails, to flip when the example in navlang/*/codes.py is corrected. `AS_ROOT` is
skipped for root, as the example's `chmod` takes nothing from root.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import shutil
import subprocess
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from navlang import cli
from navlang.codes import all_codes

ROOT = Path(__file__).resolve().parent.parent
OFFICE = ROOT / "programs" / "office"
COMMENT = re.compile(r"(?:^|\s+)#\s?(.*)$")
TMP = re.compile(r"(?<![\w./])/tmp(?=/|\s|$)")


@dataclass(frozen=True)
class Example:
    code: str
    steps: tuple[str, ...]  # shell steps, in order; exactly one is a navlang command
    content: str  # the example's other lines (a file's), when its command is in a comment


def split_comment(line: str) -> tuple[str, str]:
    found = COMMENT.search(line)
    return (line[: found.start()], found.group(1)) if found else (line, "")


def parse(code: str, example: str) -> Example | None:
    steps: list[str] = []
    content: list[str] = []
    from_comment: list[str] = []
    for line in example.strip("\n").splitlines():
        command, comment = split_comment(line)
        chain = [part.strip() for part in command.split("&&")]
        if any(part.startswith("navlang ") for part in chain):
            steps += chain
        else:
            if command.strip():
                content.append(command.rstrip())
            said = re.search(r"\bnavlang \S.*$", comment)
            if said:
                from_comment.append(said.group(0))
    if steps:
        assert not content, f"{code}: an example mixes commands with other lines"
        return Example(code, tuple(steps), "")
    if from_comment:
        return Example(code, tuple(from_comment), "\n".join(content) + "\n")
    return None


EXAMPLES = {
    code: found
    for code, (_, doc) in all_codes().items()
    if (found := parse(code, doc.example)) is not None
}

Prepare = Callable[[Path, Example, pytest.MonkeyPatch], None]


@dataclass(frozen=True)
class Setup:
    stated: bool  # whether the example says it needs this
    what: str
    prepare: Prepare


def _remove(name: str) -> Prepare:
    def prepare(world: Path, example: Example, monkeypatch: pytest.MonkeyPatch) -> None:
        os.remove(world / name)

    return prepare


def _copy(source: str, target: str) -> Prepare:
    def prepare(world: Path, example: Example, monkeypatch: pytest.MonkeyPatch) -> None:
        target_path = world / TMP.sub(str(world.parent / "tmp"), target)
        if (world / source).is_dir():
            shutil.copytree(world / source, target_path)
        else:
            shutil.copy(world / source, target_path)

    return prepare


def _append(name: str, text: str | None = None) -> Prepare:
    """Appends `text`, or the example's own lines when None."""

    def prepare(world: Path, example: Example, monkeypatch: pytest.MonkeyPatch) -> None:
        with (world / name).open("a", encoding="utf-8") as file:
            file.write(example.content if text is None else text)

    return prepare


def _add_entries(world: Path, example: Example, monkeypatch: pytest.MonkeyPatch) -> None:
    header, entries = example.content.split("\n", 1)
    assert header == "landmarks:", example
    with (world / "landmarks.yaml").open("a", encoding="utf-8") as file:
        file.write(entries)


def _world_of_its_own(world: Path, example: Example, monkeypatch: pytest.MonkeyPatch) -> None:
    # The example's lines are the whole pose graph; the office's landmarks and map name
    # vertices and places it does not have.
    (world / "world.toml").write_text('[world]\nposegraph = "posegraph.g2o"\n', encoding="utf-8")
    (world / "posegraph.g2o").write_text(example.content, encoding="utf-8")


def _one_forward_camera(world: Path, example: Example, monkeypatch: pytest.MonkeyPatch) -> None:
    rig = (world / "rig.yaml").read_text(encoding="utf-8")
    (world / "rig.yaml").write_text(rig.split("  - name: cam1")[0], encoding="utf-8")


def _no_label_font(world: Path, example: Example, monkeypatch: pytest.MonkeyPatch) -> None:
    from navlang.pano import labels

    fallback = (labels.label_font()[0], False)  # OpenCV's built-in face, as without the package
    monkeypatch.setattr(labels, "label_font", lambda: fallback)


def _no_feature_pool(world: Path, example: Example, monkeypatch: pytest.MonkeyPatch) -> None:
    # 36 images would start a pool of `spawn` processes (seconds of start-up); the search finds
    # the same without it (docs/panorama.md).
    from navlang.pano import image_features

    monkeypatch.setattr(image_features, "POOL_FROM", 10**9)


KEYFRAME_3 = Setup(
    False,
    "keyframe 3 has camera images: the office renders only its landmarks' keyframes (5, 12, "
    "17, 22, 37); keyframe 12's are copied, as only the rig's geometry decides these boxes",
    _copy("keyframes/12", "keyframes/3"),
)

SETUPS: dict[str, tuple[Setup, ...]] = {
    "E091": (
        Setup(
            False,
            "the office's committed mcs1.path.json is removed, or `mkdir` fails on it",
            _remove("mcs1.path.json"),
        ),
    ),
    "E092": (Setup(False, "new.nav exists (a copy of mcs1.nav)", _copy("mcs1.nav", "new.nav")),),
    "E403": (
        Setup(
            True, "the example's line is added to the office's pose graph", _append("posegraph.g2o")
        ),
    ),
    "E404": (
        Setup(
            True,
            "the example's line is the whole pose graph of a world naming nothing else",
            _world_of_its_own,
        ),
    ),
    "E514": (
        Setup(
            False, "/tmp/lost.nav exists (a copy of mcs1.nav)", _copy("mcs1.nav", "/tmp/lost.nav")
        ),
    ),
    "E602": (
        Setup(
            True,
            "the missing image: the office's camera 0 is `cam0`, not `front`, so "
            "keyframes/12/cam0.jpg is removed",
            _remove("keyframes/12/cam0.jpg"),
        ),
    ),
    "E610": (KEYFRAME_3,),
    "E611": (KEYFRAME_3,),
    "E612": (
        Setup(True, "a rig of camera 0 alone (the office's first camera)", _one_forward_camera),
        Setup(
            False,
            "the landmark file has no entries: the office's landmarks are seen by cameras 1 "
            "and 5, which that rig does not have (E336)",
            lambda world, example, monkeypatch: (world / "landmarks.yaml").write_text(
                "landmarks: {}\n", encoding="utf-8"
            ),
        ),
        KEYFRAME_3,
    ),
    "E613": (KEYFRAME_3,),
    "W610": (KEYFRAME_3,),
    "W620": (
        Setup(True, "an install without the font (navlang falls back to OpenCV's)", _no_label_font),
        Setup(
            False,
            "a landmark `ロボット` exists (the door's crop under that name)",
            _append(
                "landmarks.yaml",
                "  ロボット: {keyframe: 37, camera: 1, bbox: [188, 0, 229, 600]}\n",
            ),
        ),
    ),
    "W630": (
        Setup(
            True,
            "a landmark `wall` whose crop is plain: 40 x 40 px of wall, keyframe 12, camera 2",
            _append(
                "landmarks.yaml", "  wall: {keyframe: 12, camera: 2, bbox: [100, 100, 40, 40]}\n"
            ),
        ),
    ),
    "W631": (
        Setup(
            True,
            "the same door in two places: keyframe 37's images copied to keyframe 7, 10.95 m away",
            _copy("keyframes/37", "keyframes/7"),
        ),
    ),
    "W632": (
        Setup(
            True,
            "the example's entry (its lines under `landmarks:`) is added to the office's",
            _add_entries,
        ),
    ),
}

# Not needs of the examples: what only makes them faster, without changing what they print.
FASTER: dict[str, Prepare] = {"W631": _no_feature_pool}

# The example is wrong, in navlang/*/codes.py: these flip to passing when it is fixed.
WRONG: dict[str, str] = {}
AS_ROOT = {"E093": "root reads a file whatever its mode, so `chmod 000` takes nothing away"}


def expected_exit(code: str) -> int:
    if code.startswith("W"):
        return 0
    return 2 if code.startswith("E90") else 1


def params() -> list[object]:
    found = []
    for code in EXAMPLES:
        marks = []
        if code in WRONG:
            marks.append(pytest.mark.xfail(strict=True, reason=WRONG[code]))
        if code in AS_ROOT:
            marks.append(pytest.mark.skipif(os.geteuid() == 0, reason=AS_ROOT[code]))
        found.append(pytest.param(code, marks=marks, id=code))
    return found


def test_the_command_examples_are_found() -> None:
    assert len(EXAMPLES) >= 25
    assert EXAMPLES["E060"].steps == ("mkfifo pipe.nav", "navlang check pipe.nav")
    assert EXAMPLES["E403"].steps == ("navlang roadmap --export graph.geojson",)
    assert EXAMPLES["E403"].content == "VERTEX_SE2 -1 0 0 0\n"
    assert set(SETUPS) | set(FASTER) | set(WRONG) | set(AS_ROOT) <= set(EXAMPLES)
    for example in EXAMPLES.values():
        assert [s.startswith("navlang ") for s in example.steps].count(True) == 1, example
        assert not example.content or example.code in SETUPS, f"{example.code}: which file?"


def run_navlang(command: str) -> tuple[int, str]:
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed), contextlib.redirect_stderr(printed):
        try:
            code = cli.main(shlex.split(command)[1:])
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 2
    return code, printed.getvalue()


@pytest.mark.parametrize("code", params())
def test_an_example_produces_its_code(
    code: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    example = EXAMPLES[code]
    world = tmp_path / "office"
    shutil.copytree(OFFICE, world)
    stand_in = tmp_path / "tmp"
    stand_in.mkdir()
    for setup in SETUPS.get(code, ()):
        setup.prepare(world, example, monkeypatch)
    if code in FASTER:
        FASTER[code](world, example, monkeypatch)
    monkeypatch.chdir(world)
    result: tuple[int, str] | None = None
    for step in example.steps:
        step = TMP.sub(str(stand_in), step)
        if step.startswith("cd "):
            monkeypatch.chdir(step[3:].strip())
        elif step.startswith("navlang "):
            result = run_navlang(step)
        else:
            done = subprocess.run(["bash", "-c", step], capture_output=True, text=True, timeout=60)
            assert done.returncode == 0, f"{code}: `{step}` failed: {done.stderr}"
    assert result is not None
    exit_code, printed = result
    assert "internal error" not in printed and "Traceback" not in printed, printed
    assert re.search(rf"\b{code}\b", printed), f"{code} not printed:\n{printed}"
    assert exit_code == expected_exit(code), f"{code}: exit {exit_code}\n{printed}"
