"""The VS Code extension's TextMate grammar, run by VS Code's own engine (vscode-textmate with
vscode-oniguruma, under node): every shipped program is tokenised and the scopes of its
keywords, landmark names, numbers, comments and quoted names are checked against what navlang's
parser finds at those places. And the options its client is started with, by running its
`activate` under node with stand-ins for VS Code."""

from __future__ import annotations

import dataclasses
import json
import shutil
import subprocess
from pathlib import Path

import pytest

from navlang.lang.ast import Name, Number, walk
from navlang.lang.parser import parse
from navlang.source import SourceFile

ROOT = Path(__file__).resolve().parents[1]
TEST = ROOT / "editors" / "vscode" / "test"
# The shipped programs, and one with every kind of token (quoted names, visit, do, durations).
SAMPLE = TEST / "sample.nav"
PROGRAMS = [*sorted((ROOT / "programs").rglob("*.nav")), SAMPLE]
KEYWORD = "keyword.control.navlang"
BARE_NAMES = ("variable.other.landmark", "entity.name.function.action")
Token = tuple[int, int, int, list[str]]


def need_node() -> None:
    if shutil.which("node") is None:
        pytest.skip("node is not installed (CI has it)")


@pytest.fixture(scope="module")
def tokens() -> dict[Path, list[Token]]:
    need_node()
    assert (TEST / "node_modules").is_dir(), "run `npm ci` in editors/vscode/test (.ci/run does)"
    done = subprocess.run(
        ["node", str(TEST / "tokenize.js"), *map(str, PROGRAMS)],
        capture_output=True,
        text=True,
        check=True,
        timeout=120,
    )
    return {Path(k): [tuple(t) for t in v] for k, v in json.loads(done.stdout).items()}  # type: ignore[misc]


def scopes_at(tokens: list[Token], line: int, column: int) -> list[str]:
    """The scopes of the token holding the 1-based code-point column."""
    for at, start, end, scopes in tokens:
        if at == line and start < column <= end:
            return scopes
    return []


def fields(statement: object) -> list[object]:
    return [getattr(statement, f.name) for f in dataclasses.fields(statement)]  # type: ignore[arg-type]


def test_every_program_is_tokenised(tokens: dict[Path, list[Token]]) -> None:
    assert sorted(tokens) == sorted(PROGRAMS) and len(PROGRAMS) >= 9


@pytest.mark.parametrize("program", PROGRAMS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_scopes_match_the_parser(program: Path, tokens: dict[Path, list[Token]]) -> None:
    source = SourceFile(str(program), program.read_text(encoding="utf-8"))
    tree = parse(source).program
    assert tree is not None
    found = tokens[program]
    seen = {"keyword": 0, "name": 0, "number": 0, "comment": 0}
    for statement, _ in walk(tree.statements):
        span = statement.span
        assert KEYWORD in scopes_at(found, span.line, span.column), statement
        seen["keyword"] += 1
        for value in fields(statement):
            for item in value if isinstance(value, tuple) else (value,):
                if isinstance(item, Name):
                    quoted = source.text[item.span.start] == '"'
                    # A bare name is a landmark's, or (after `do`) an action's.
                    want = ("string.quoted.double",) if quoted else BARE_NAMES
                    for column in range(item.span.column, item.span.end_column):
                        assert any(
                            s.startswith(want) for s in scopes_at(found, item.span.line, column)
                        ), (item, column)
                    seen["name"] += 1
                elif isinstance(item, Number):
                    scopes = scopes_at(found, item.span.line, item.span.column)
                    assert "constant.numeric.navlang" in scopes, item
                    seen["number"] += 1
    for number, line in enumerate(source.text.splitlines(), 1):
        hash_at = _comment_start(line)
        if hash_at is not None:
            scopes = scopes_at(found, number, hash_at + 1)
            assert "comment.line.number-sign.navlang" in scopes, (number, line)
            assert scopes_at(found, number, len(line)) == scopes
            seen["comment"] += 1
    assert seen["keyword"] and seen["name"], seen


def _comment_start(line: str) -> int | None:
    """0-based column of a `#` that starts a comment (not inside a quoted name)."""
    quoted = False
    for index, character in enumerate(line):
        if character == '"':
            quoted = not quoted
        elif character == "#" and not quoted:
            return index
    return None


def test_every_kind_of_token_occurs_in_the_shipped_programs(
    tokens: dict[Path, list[Token]],
) -> None:
    every = {s for found in tokens.values() for *_, scopes in found for s in scopes}
    for scope in (
        KEYWORD,
        "variable.other.landmark.navlang",
        "constant.numeric.navlang",
        "comment.line.number-sign.navlang",
        "punctuation.section.block.begin.navlang",
    ):
        assert scope in every


def test_the_sample_colours_names_actions_and_units(tokens: dict[Path, list[Token]]) -> None:
    found = tokens[SAMPLE]
    lines = SAMPLE.read_text(encoding="utf-8").splitlines()

    def at(line: int, word: str) -> list[str]:
        return scopes_at(found, line, lines[line - 1].index(word) + 1)

    assert "variable.other.landmark.navlang" in at(4, "loop")  # a keyword as a name
    assert "string.quoted.double.navlang" in at(5, "🚀")
    assert "keyword.other.unit.navlang" in at(5, " m") or "keyword.other.unit.navlang" in at(5, "m")
    assert "string.quoted.double.navlang" in at(6, "café")
    assert "punctuation.separator.comma.navlang" in at(6, ",")
    assert "entity.name.function.action.navlang" in at(7, "photo")
    assert "keyword.other.unit.navlang" in at(8, "min")
    assert "constant.numeric.navlang" in at(8, "1.5")


def test_the_client_registers_the_servers_features_for_navlang_documents_only() -> None:
    """Every provider (formatting, completion, code actions, ...) is registered for the client's
    document selector, so a YAML entry there made VS Code offer navlang as a YAML formatter; the
    server asks for the landmark files it needs (tests/lsp)."""
    need_node()
    done = subprocess.run(
        ["node", str(TEST / "client_options.js")],
        capture_output=True,
        text=True,
        check=True,
        timeout=60,
    )
    options = json.loads(done.stdout)
    assert options["documentSelector"] == [{"scheme": "file", "language": "navlang"}]
    assert options["synchronize"]["fileEvents"]["glob"].startswith("**/{world.toml,*.yaml")
