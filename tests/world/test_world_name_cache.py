"""The landmark-name cache: the same answer as reading the file, and never stale or fatal."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from navlang.diagnostics import DiagnosticError
from navlang.world import landmarks, name_cache
from navlang.world.landmarks import read_landmark_file
from navlang.world.name_cache import landmark_names
from tests.conftest import ROOT

GOOD = """landmarks:
  door:
    keyframe: 12
  "exit sign": {node: 3}
  pillar:
    keyframe: 0
"""


@pytest.fixture
def cache(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("NAVLANG_CACHE_DIR", str(folder))
    return folder


@pytest.fixture
def landmark_file(tmp_path: Path) -> Path:
    path = tmp_path / "world" / "landmarks.yaml"
    path.parent.mkdir()
    path.write_text(GOOD, encoding="utf-8")
    return path


def _no_yaml(monkeypatch: pytest.MonkeyPatch) -> None:
    def fail(*args: object) -> None:
        raise AssertionError("the landmark file was read with ruamel.yaml")

    monkeypatch.setattr(landmarks, "parse_landmark_file", fail)


def test_a_second_read_comes_from_the_cache_and_agrees(
    cache: Path, landmark_file: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    first = landmark_names(landmark_file)
    [entry] = cache.iterdir()
    assert entry.name.startswith("landmarks-") and entry.suffix == ".json"
    found = read_landmark_file(landmark_file)
    assert first == (found.display, found.spans)
    assert list(first[1]) == ["door", "exit sign", "pillar"]
    _no_yaml(monkeypatch)
    assert landmark_names(landmark_file) == first


def test_spans_name_the_file_as_this_run_gives_it(
    cache: Path, landmark_file: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    landmark_names(landmark_file)
    monkeypatch.chdir(landmark_file.parent)
    _no_yaml(monkeypatch)
    display, spans = landmark_names(Path("landmarks.yaml"))
    assert display == "landmarks.yaml" and spans["door"].file == "landmarks.yaml"


def test_an_edited_file_is_read_again(cache: Path, landmark_file: Path) -> None:
    landmark_names(landmark_file)
    landmark_file.write_text(GOOD.replace("pillar", "column"), encoding="utf-8")
    assert list(landmark_names(landmark_file)[1]) == ["door", "exit sign", "column"]


def test_edited_reader_code_is_not_trusted(
    cache: Path, landmark_file: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    landmark_names(landmark_file)
    monkeypatch.setattr(name_cache, "_code_digest", lambda: "another reader")
    calls: list[Path] = []
    real = landmarks.parse_landmark_file

    def counting(path: Path, display: str, text: str) -> landmarks.LandmarkFile:
        calls.append(path)
        return real(path, display, text)

    monkeypatch.setattr(landmarks, "parse_landmark_file", counting)
    landmark_names(landmark_file)
    assert calls == [landmark_file]


def test_without_the_readers_source_nothing_is_cached(
    cache: Path, landmark_file: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def unreadable() -> str:
        raise FileNotFoundError("landmarks.py")

    monkeypatch.setattr(name_cache, "_code_digest", unreadable)
    assert "door" in landmark_names(landmark_file)[1]
    assert not cache.exists()


def test_a_file_with_problems_is_never_cached(cache: Path, landmark_file: Path) -> None:
    landmark_file.write_text(GOOD + "  door:\n    keyframe: 1\n", encoding="utf-8")
    for _ in range(2):
        with pytest.raises(DiagnosticError) as caught:
            landmark_names(landmark_file)
        assert [d.code for d in caught.value.diagnostics] == ["E331"]
    assert not cache.exists() or not any(cache.iterdir())


@pytest.mark.parametrize(
    "damage",
    [
        "",
        "not json",
        "[1, 2]",
        '{"format": "navlang.landmark-names/1"}',
        "KEY_WITH_BAD_NAMES",
        "\udcff",
    ],
)
def test_a_damaged_entry_is_read_around_and_rewritten(
    cache: Path, landmark_file: Path, damage: str
) -> None:
    expected = landmark_names(landmark_file)
    [entry] = cache.iterdir()
    if damage == "KEY_WITH_BAD_NAMES":
        damage = entry.read_text(encoding="utf-8").replace('"door", 2', '"door", "2"')
        assert damage != entry.read_text(encoding="utf-8")
    entry.write_bytes(damage.encode("utf-8", "surrogateescape"))
    assert landmark_names(landmark_file) == expected
    key = name_cache._entry(landmark_file, landmark_file.read_text(encoding="utf-8"))[1]
    assert name_cache._load(entry, key, expected[0]) == (expected[1], [])


def test_an_unwritable_or_disabled_cache_still_reads(
    monkeypatch: pytest.MonkeyPatch, landmark_file: Path, tmp_path: Path
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("NAVLANG_CACHE_DIR", str(blocker / "cache"))
    assert "door" in landmark_names(landmark_file)[1]
    monkeypatch.setenv("NAVLANG_CACHE_DIR", "")
    assert name_cache.cache_dir() is None
    assert "door" in landmark_names(landmark_file)[1]
    assert sorted(os.listdir(tmp_path)) == ["file", "world"]


def test_a_warm_check_in_a_world_does_not_import_ruamel(tmp_path: Path) -> None:
    """And its report is the same as the cold run's (the shipped office world)."""
    program = tmp_path / "typo.nav"
    program.write_text("start at door\ngo to pilar\n", encoding="utf-8")
    office = ROOT / "programs" / "office"
    script = (
        "import sys\n"
        "from navlang.cli import main\n"
        f"code = main(['check', 'typo.nav', '--world', {str(office)!r}])\n"
        "print(code, 'ruamel.yaml' in sys.modules, file=sys.stderr)\n"
    )
    env = {**os.environ, "NAVLANG_CACHE_DIR": str(tmp_path / "cache"), "NO_COLOR": "1"}
    runs = [
        subprocess.run(
            [sys.executable, "-c", script], capture_output=True, text=True, env=env, cwd=tmp_path
        )
        for _ in range(2)
    ]
    cold, warm = (run.stderr.splitlines() for run in runs)
    assert cold[-1] == "1 True" and warm[-1] == "1 False", runs
    assert cold[:-1] == warm[:-1] and "did you mean `pillar`?" in runs[0].stderr
