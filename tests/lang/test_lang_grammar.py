"""The generated parser module: current with the grammar file, and the grammar file always wins."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator

import pytest

from navlang.lang import grammar
from navlang.lang.parser import parse
from navlang.source import SourceFile
from tests.conftest import ROOT, Golden

GENERATE = (
    "import sys\n"
    "from navlang.lang.grammar import generate, grammar_text\n"
    "sys.stdout.write(generate(grammar_text()))\n"
)


@pytest.fixture
def fresh_parser() -> Iterator[None]:
    grammar.parser.cache_clear()
    yield
    grammar.parser.cache_clear()


def test_the_grammar_ships_as_a_package_resource() -> None:
    assert grammar.grammar_text().startswith("// navlang v2")


def test_generated_parser_is_current(golden: Golden) -> None:
    golden.check(ROOT / "navlang" / "lang" / "_lalr.py", grammar.generate(grammar.grammar_text()))


def test_generation_does_not_depend_on_the_hash_seed_or_the_run() -> None:
    outputs = {
        subprocess.run(
            [sys.executable, "-c", GENERATE],
            capture_output=True,
            env={**os.environ, "PYTHONHASHSEED": seed},
            check=True,
        ).stdout
        for seed in ("0", "1", "random")
    }
    assert len(outputs) == 1


def test_canonical_table_keeps_the_automaton() -> None:
    # Two numberings of one automaton: start 5 -a-> 9 -b-> 5, reduce on c in 9.
    table = {
        "tokens": {0: "b", 1: "a", 2: "c"},
        "states": {9: {0: (0, 5), 2: (1, "r")}, 5: {1: (0, 9)}},
        "start_states": {"start": 5},
        "end_states": {"start": 9},
    }
    assert grammar.canonical_table(table) == {
        "tokens": {0: "a", 1: "b", 2: "c"},
        "states": {0: {0: (0, 1)}, 1: {1: (0, 0), 2: (1, "r")}},
        "start_states": {"start": 0},
        "end_states": {"start": 1},
    }


def test_an_edited_grammar_parses_without_regenerating(
    fresh_parser: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    edited = grammar.grammar_text().replace('M: "m"', 'M: "metres"')
    assert edited != grammar.grammar_text()
    monkeypatch.setattr(grammar, "grammar_text", lambda: edited)
    source = "start at door\navoid sign within 2 metres  # still recorded\ngo to exit\n"
    parsed = parse(SourceFile("p.nav", source))
    assert parsed.program is not None, parsed.diagnostics
    assert [(c.line, c.column) for c in parsed.program.comments] == [(2, 29)]
    assert parse(SourceFile("p.nav", "start at a\navoid b within 2 m\n")).program is None
