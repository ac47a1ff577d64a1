"""The editor's questions answered by the engine: names at a position, comments, uses across
programs, renames as text edits, landmark facts, and the searches kept between checks."""

from __future__ import annotations

from pathlib import Path

from workspace_worlds import opened, write_world

from navlang.source import SourceFile
from navlang.workspace.engine import Workspace
from navlang.workspace.facts import landmark_facts
from navlang.workspace.lookup import name_at, occurrences, segments_of, statement_at
from navlang.workspace.rename import rename_landmark
from navlang.workspace.routes import RouteCache
from navlang.world.landmarks import read_landmark_file

PROGRAM = 'start at dock\nloop 2 <\n    go to "café"\n    go to gate\n>\n'


def apply(text: str, edits: list[tuple[int, int, str]]) -> str:
    for start, end, new in sorted(edits, reverse=True):
        text = text[:start] + new + text[end:]
    return text


def test_positions_name_the_innermost_statement_and_its_segments(tmp_path: Path) -> None:
    workspace, program = opened(tmp_path, PROGRAM, 1)
    analysis = workspace.analyse(program)
    assert analysis is not None and analysis.program is not None
    name = name_at(analysis.program, 3, 12)
    assert name is not None and name.text == "café"
    assert name_at(analysis.program, 3, 5) is None
    statement = statement_at(analysis.program, 3, 5)
    assert statement is not None and statement.span.line == 3
    loop = statement_at(analysis.program, 2, 1)
    assert loop is not None and loop.span.line == 2
    segments = segments_of(analysis.compiled, statement)
    assert [s.iterations for s in segments] == [(1,), (2,)]
    assert segments_of(analysis.compiled, loop) == []


def test_the_comment_at_a_position_with_and_without_an_analysis(tmp_path: Path) -> None:
    # A syntax error (`go to` without a name) and CRLF line ends.
    text = 'start at dock\r\ngo to  # why "\r\ngo to "a#b" # c\u2028d\r\n'
    workspace, program = opened(tmp_path, text, 1)

    def at(line: int, before: str) -> tuple[int, int] | None:
        found = workspace.comment_at(program, line, len(before) + 1)
        return (found.column, found.end_column) if found is not None else None

    def answers() -> list[tuple[int, int] | None]:
        return [
            at(2, "go to  "),  # right before the `#`: code
            at(2, "go to  #"),
            at(2, 'go to  # why "'),  # the line's end, before the CR
            at(3, 'go to "a#'),  # inside a quoted name
            at(3, 'go to "a#b" # c\u2028'),  # U+2028 is no line break
        ]

    expected = [None, (8, 15), (8, 15), None, (13, 18)]
    assert answers() == expected  # no analysis yet: the line is lexed
    analysis = workspace.analyse(program)
    assert analysis is not None and analysis.program is None and analysis.comments is not None
    assert answers() == expected  # the analysis's comments
    assert workspace.comment_at(tmp_path / "closed.nav", 1, 2) is None
    # Text that is no program (a NUL byte) has no parse: its lines are lexed.
    workspace.change(program, "start at dock\0 # c\n", 2)
    analysis = workspace.analyse(program)
    assert analysis is not None and analysis.source is None and analysis.comments is None
    assert at(1, "start at dock\0 #") == (16, 19)


def test_uses_are_found_after_nfc_normalisation(tmp_path: Path) -> None:
    decomposed = "cafe\u0301"
    programs = [
        (tmp_path / "a.nav", 'go to "café"\ngo to "' + decomposed + '"\n'),
        (tmp_path / "b.nav", "go to gate\n"),
        (tmp_path / "broken.nav", 'go to "café" <\nloop 2 <\n  avoid "café"\n'),  # no tree
    ]
    found = occurrences(programs, "café")
    assert [(o.path.name, o.span.line, o.span.column) for o in found] == [
        ("a.nav", 1, 7),
        ("a.nav", 2, 7),
        ("broken.nav", 1, 7),  # found by its tokens
        ("broken.nav", 3, 9),
    ]


def test_uses_in_a_program_that_starts_with_a_byte_order_mark(tmp_path: Path) -> None:
    """The text is read as the front end reads it: the first statement's name is a use, at
    the column after the BOM (it used to be a bad character that hid the statement)."""
    programs = [(tmp_path / "a.nav", "\ufeffstart at dock\ngo to dock\n")]
    found = occurrences(programs, "dock")
    assert [(o.span.line, o.span.column) for o in found] == [(1, 10), (2, 7)]


def test_the_go_first_fix_keeps_the_files_line_ends(tmp_path: Path) -> None:
    from navlang.workspace.fixes import fixes

    text = "start at dock\r\ngo to gate\r\n  left at dock\r\nstop at gate\r\n"
    workspace, program = opened(tmp_path, text, 1)
    analysis = workspace.analyse(program)
    assert analysis is not None
    [turn] = [d for d in analysis.diagnostics if d.code == "E504"]
    [fix] = fixes(analysis, turn)
    assert fix.text == "  go to dock\r\n" and (fix.span.line, fix.span.column) == (3, 1)


def test_rename_edits_programs_and_every_way_of_writing_the_key(tmp_path: Path) -> None:
    world = write_world(tmp_path, {"dock": 0, "a b": 1, "it's": 2, "gate": 3})
    landmarks = tmp_path / "landmarks.yaml"
    text = landmarks.read_text(encoding="utf-8").replace('"it\'s"', "'it''s'")
    landmarks.write_text(text, encoding="utf-8")
    workspace = Workspace()
    state = workspace.world_at(world)
    program = 'start at "a b"\ngo to "it\'s"  # quoted\nstop at dock\n'
    programs = [(tmp_path / "p.nav", program)]
    for old, new, key in (("a b", "gate2", "gate2"), ("it's", "new one", '"new one"')):
        result = rename_landmark(state, programs, old, new)
        assert result.refused is None
        by_file: dict[Path, list[tuple[int, int, str]]] = {}
        for edit in result.edits:
            by_file.setdefault(edit.path, []).append((edit.span.start, edit.span.end, edit.text))
        renamed = apply(program, by_file[tmp_path / "p.nav"])
        assert f"{'start at' if old == 'a b' else 'go to'} {key}" in renamed
        assert "# quoted" in renamed
        yaml = apply(text, by_file[landmarks])
        assert f"  {key}:  # {old}" in yaml  # the comment after the key is kept
    assert rename_landmark(state, programs, "dock", "gate").refused == (
        f"a landmark `gate` already exists in `{landmarks}`"
    )
    assert "cannot be a landmark name" in str(
        rename_landmark(state, programs, "dock", 'a"b').refused
    )
    assert rename_landmark(state, programs, "nowhere", "x").refused == (
        "`nowhere` is not a landmark of this world"
    )


def test_rename_to_a_word_yaml_reads_as_another_type_quotes_the_key(tmp_path: Path) -> None:
    """Unquoted, `true` would be a boolean key and `12` a number: the file would then fail
    to read (E332) for every program of the world."""
    world = write_world(tmp_path, {"dock": 0, "gate": 3})
    landmarks = tmp_path / "landmarks.yaml"
    programs = [(tmp_path / "p.nav", "start at dock\n")]
    old = "dock"
    for new in ("true", "12", "yes", "~", "0x1F", "2024-01-01", "dock2"):
        state = Workspace().world_at(world)
        result = rename_landmark(state, programs, old, new)
        assert result.refused is None
        [key] = [e for e in result.edits if e.path == landmarks]
        assert key.text == (new if new == "dock2" else f'"{new}"')
        text = landmarks.read_text(encoding="utf-8")
        landmarks.write_text(apply(text, [(key.span.start, key.span.end, key.text)]), "utf-8")
        assert read_landmark_file(landmarks).names == [new, "gate"]
        old = new


def test_landmark_facts_need_the_loaded_world(tmp_path: Path) -> None:
    workspace, program = opened(tmp_path, "start at dock\n", 1)
    state = workspace.world_of(program)
    assert state is not None and landmark_facts(state) == {}
    loaded = workspace.loaded_world(program)
    assert loaded is state
    facts = landmark_facts(state)
    assert facts["倉庫"].node == 11 and facts["倉庫"].position == (11.0, 0.0, 0.0)
    assert facts["🚀 pad"].component == 0
    definition = facts["gate"].definition
    assert definition is not None
    line = SourceFile("l", (tmp_path / "landmarks.yaml").read_text(encoding="utf-8")).line_text(
        definition.line
    )
    assert line.strip().startswith("gate:")


def test_searches_kept_between_checks_give_the_same_paths(tmp_path: Path) -> None:
    write_world(tmp_path)
    program = tmp_path / "a.nav"
    first = 'start at dock\ngo to "倉庫"\navoid gate within 1 m\ngo to "🚀 pad"\n'
    fresh = Workspace()
    fresh.open(program, first, 1)
    expected = fresh.analyse(program)
    workspace = Workspace()
    for version, text in enumerate([first, first.replace("1 m", "2 m"), first], 1):
        workspace.change(program, text, version)
        analysis = workspace.analyse(program)
        assert analysis is not None and analysis.compiled is not None
    assert expected is not None and expected.compiled is not None
    assert analysis.compiled.waypoints == expected.compiled.waypoints
    assert analysis.compiled.segments == expected.compiled.segments
    state = workspace.world_of(program)
    assert state is not None and isinstance(state.memo["routes"], RouteCache)
    assert len(state.memo["routes"]) >= 3


def test_the_route_cache_is_bounded_least_recently_used_first() -> None:
    cache = RouteCache(size=2)
    cache[(0, 1, b"")] = None
    cache[(0, 2, b"")] = None
    assert (0, 1, b"") in cache and cache[(0, 1, b"")] is None  # used: now the newest
    cache[(0, 3, b"")] = None
    assert sorted(cache) == [(0, 1, b""), (0, 3, b"")]
    del cache[(0, 1, b"")]
    assert len(cache) == 1
