"""Parser, reader, limits and the graph file: the parts golden files do not pin down."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import networkx as nx
import pytest

from navlang.diagnostics import DiagnosticError
from navlang.lang.ast import AvoidBlock, Command, Loop
from navlang.lang.dot import to_dot
from navlang.lang.formatter import format_program
from navlang.lang.graph_json import dump_graph, load_graph
from navlang.lang.motion import Kind
from navlang.lang.parser import line_comments, normalise_number, parse
from navlang.lang.pipeline import front_end
from navlang.lang.reader import read_source
from navlang.source import SourceFile, Span


def _program(text: str):  # type: ignore[no-untyped-def]
    result = parse(SourceFile("p.nav", text))
    assert result.program is not None, [d.message for d in result.diagnostics]
    return result.program


def test_spans_are_code_points_and_one_based() -> None:
    program = _program('start at door\n  go to "café bar"  # c\n')
    go = program.statements[1]
    assert isinstance(go, Command) and go.kind is Kind.GOTO
    assert (go.span.line, go.span.column, go.span.end_column) == (2, 3, 19)
    assert (go.landmark.text, go.landmark.span.column) == ("café bar", 9)


def test_spans_do_not_take_part_in_equality() -> None:
    assert _program("start at a\ngo to b\n") == _program("start  at a ;   go to   b")


def _comments(spans: tuple[Span, ...], text: str) -> list[tuple[int, int, int, int, str]]:
    return [(c.line, c.column, c.end_line, c.end_column, text[c.start : c.end]) for c in spans]


def test_comments_are_recorded_as_spans_to_the_line_end() -> None:
    text = '# top\r\nstart at "a # b"  # café 🚀 \r\ngo to c#d\u2028e\n\tgo to "x#\n#'
    parsed = parse(SourceFile("p.nav", text))
    found = [
        (1, 1, 1, 6, "# top"),  # the CR before the LF is no part of it
        (2, 19, 2, 28, "# café 🚀 "),  # code points: the rocket is one column
        (3, 8, 3, 12, "#d\u2028e"),  # U+2028 is no line break
        (5, 1, 5, 2, "#"),
    ]
    # A `#` in a quoted name, closed or not, is no comment (the open quote is an error).
    assert parsed.program is None and [d.code for d in parsed.diagnostics] == ["E005"]
    assert _comments(parsed.comments, text) == found
    program = _program(text.replace('"x#', '"x"'))
    assert _comments(program.comments, text) == found
    assert program == _program('start at "a # b"\ngo to c\ngo to x\n')  # no part of meaning


def test_comments_are_recorded_when_the_program_does_not_parse() -> None:
    # The fast path fails at `go to ;`; the error path lexes the whole text again.
    text = "# one\nstart at a\ngo to ;  # two\nloop 2 < # three\n"
    parsed = parse(SourceFile("p.nav", text))
    assert [d.code for d in parsed.diagnostics] == ["E001", "E002"]
    assert [text[c.start : c.end] for c in parsed.comments] == ["# one", "# two", "# three"]
    front = front_end(SourceFile("p.nav", text))
    assert front.program is None and front.comments == parsed.comments
    # Stopped early (at the error limit, or too deep): the rest is still lexed for comments.
    stopped = "start at a\n" + ">\n" * 150 + "# last\n"
    assert [c.line for c in parse(SourceFile("p.nav", stopped)).comments] == [152]
    deep = "start at a\n" + "loop 2 < " * 201 + "go to\n# last\n"
    assert [d.code for d in parse(SourceFile("p.nav", deep)).diagnostics] == ["E021"]
    assert [c.line for c in parse(SourceFile("p.nav", deep)).comments] == [3]
    # Text over the size limit is not parsed: its comments are unknown, not none.
    assert front_end(SourceFile("p.nav", "# big\n"), max_bytes=3).comments is None


def test_one_line_lexes_to_the_comments_the_parse_finds_there() -> None:
    text = 'start at "a # b"  # c\r\ngo to\n\n  # d\u2028e\n"#'
    source = SourceFile("p.nav", text)
    parsed = parse(source)
    by_line = [line_comments(source, line) for line in range(1, source.line_count + 1)]
    assert [c for found in by_line for c in found] == list(parsed.comments)
    assert [len(found) for found in by_line] == [1, 0, 0, 1, 0]
    assert line_comments(source, 0) == line_comments(source, 6) == ()


def test_fmt_keeps_two_comments_on_a_line_a_bare_cr_splits() -> None:
    # A bare CR is no line break: `# y` is a second comment on the line of `go to a`.
    text = "start at a # x\r# y\n"
    formatted = format_program(_program(text), SourceFile("p.nav", text))
    assert formatted == "start at a  # x\n# y\n"


def test_keywords_are_names_where_a_name_is_expected() -> None:
    program = _program("start at loop\nloop 2 < go to loop; avoid loop within 1 < go to m > >\n")
    loop = program.statements[1]
    assert isinstance(loop, Loop) and isinstance(loop.body[1], AvoidBlock)
    assert loop.body[1].landmark.text == "loop"


@pytest.mark.parametrize(
    ("written", "normal"),
    [("007", "7"), ("2.50", "2.5"), ("2.00", "2.0"), ("0", "0"), ("-0", "0"), ("-0.50", "-0.5")],
)
def test_numbers_are_normalised_keeping_whole_or_not(written: str, normal: str) -> None:
    assert normalise_number(written) == normal


def test_nesting_to_the_limit_works_and_beyond_gives_e021_without_recursion() -> None:
    def nested(depth: int) -> str:
        return "start at a\n" + "loop 2 < " * depth + "go to b" + " >" * depth + "\n"

    assert parse(SourceFile("p.nav", nested(200))).program is not None
    codes = [d.code for d in parse(SourceFile("p.nav", nested(201))).diagnostics]
    assert codes == ["E021"]
    # With the limit lifted, 1000 levels parse, check, lower and format without recursion.
    result = front_end(SourceFile("p.nav", nested(1000)), max_depth=5000, max_steps=10**9)
    assert [d.code for d in result.diagnostics] == ["E022"]
    broken = nested(1000).replace("go to b", "go to")
    codes = [d.code for d in parse(SourceFile("p.nav", broken), max_depth=5000).diagnostics]
    assert codes == ["E001"]
    assert sys.getrecursionlimit() <= 10_000


def test_recovery_reports_each_bad_statement_once() -> None:
    text = "start at a\ngo to\nloop 2 < go ; go to b; right at >\ngo to c d\navoid\n"
    diagnostics = parse(SourceFile("p.nav", text)).diagnostics
    assert [(d.code, d.primary.span.line) for d in diagnostics if d.primary] == [
        ("E001", 2),
        ("E001", 3),
        ("E001", 3),
        ("E001", 4),
        ("E001", 5),
    ]
    assert all("_" not in d.message and "Token" not in d.message for d in diagnostics)


def test_reader_limits_and_encodings(tmp_path: Path) -> None:
    big = tmp_path / "big.nav"
    big.write_bytes(b"go to a\n" * 600_000)
    with pytest.raises(DiagnosticError) as caught:
        read_source(big, "big.nav")
    assert [d.code for d in caught.value.diagnostics] == ["E020"]
    assert read_source(big, "big.nav", max_bytes=8 * 600_000).text.startswith("go to a")
    bom = tmp_path / "bom.nav"
    bom.write_bytes("\ufeffstart at a\n".encode())
    assert read_source(bom, "bom.nav").text == "start at a\n"
    with pytest.raises(OSError):
        read_source(tmp_path / "missing.nav", "missing.nav")


def _graph_text() -> str:
    program = "start at a\nloop 2 < go to b; avoid c within 1.5 < go to d > >\nstop at a\n"
    result = front_end(SourceFile("progs/p.nav", program))
    assert result.graph is not None
    return dump_graph(result.graph)


def test_graph_json_round_trips_and_resolves_the_program_path() -> None:
    text = _graph_text()
    graph = load_graph(text, "progs/p.graph.json")
    assert dump_graph(graph) == text.replace('"progs/p.nav"', '"progs/progs/p.nav"')
    same = load_graph(text, "p.graph.json")
    assert dump_graph(same) == text
    assert same.node(1).count == 2 and same.node(1).kind is Kind.LOOP
    assert same.node(4).loops == (1,) and same.node(5).scope == 3


@pytest.mark.parametrize(
    ("edit", "code", "words"),
    [
        (lambda t: t[:-10], "E040", "not valid JSON"),
        (lambda t: t.replace("navlang.graph/2", "navlang.graph/9"), "E042", "navlang.graph/9"),
        (lambda t: t.replace('"kind": "loop"', '"kind": "spin"'), "E041", "$.nodes[1].kind"),
        (lambda t: t.replace('"target": 2', '"target": 99'), "E041", "names no node: 99"),
        (lambda t: t.replace('"count": 2', '"count": "2"'), "E041", "$.nodes[1].count"),
        (lambda t: t.replace('"op": "<="', '"op": "<>"'), "E041", "not a comparison"),
        (lambda t: json.dumps(json.loads(t) | {"entry": 42}), "E041", "$.entry"),
        (lambda t: "[]", "E041", "JSON object"),
    ],
)
def test_bad_graph_files_are_diagnostics(edit, code: str, words: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(DiagnosticError) as caught:
        load_graph(edit(_graph_text()), "p.graph.json")
    found = caught.value.diagnostics
    assert found[0].code == code and words in found[0].message, found[0].message


def test_json_syntax_errors_point_at_the_position() -> None:
    with pytest.raises(DiagnosticError) as caught:
        load_graph('{\n  "format": "navlang.graph/1",\n  "nodes": [,]\n}\n', "g.json")
    span = caught.value.diagnostics[0].primary.span  # type: ignore[union-attr]
    assert (span.line, span.column) == (3, 13)


def test_graph_structure_matches_a_networkx_reference() -> None:
    graph = load_graph(_graph_text(), "p.graph.json")
    reference = nx.DiGraph()
    reference.add_nodes_from(n.id for n in graph.nodes)
    reference.add_edges_from((e.source, e.target) for e in graph.edges)
    assert graph.entry is not None
    assert nx.descendants(reference, graph.entry) | {graph.entry} == set(reference)
    assert {tuple(c) for c in nx.simple_cycles(reference)} == {(1, 2, 3, 4, 5)}
    dot = to_dot(graph)
    assert dot.startswith('digraph "progs/p.nav" {') and dot.count(" -> ") == len(graph.edges)
    assert 'n1 -> n2 [label="visits(n1) <= 2"];' in dot


def test_graph_content_errors_point_at_the_value() -> None:
    text = _graph_text().replace('"count": 2', '"count": "two"')
    with pytest.raises(DiagnosticError) as caught:
        load_graph(text, "p.graph.json")
    [problem] = caught.value.diagnostics
    span = problem.primary.span  # type: ignore[union-attr]
    line = text.splitlines()[span.line - 1]
    assert line[span.column - 1 : span.end_column - 1] == '"two"'


def test_a_graph_with_very_many_problems_is_reported_quickly() -> None:
    graph = json.loads(_graph_text())
    graph["nodes"] = [{"id": i} for i in range(5000)]
    with pytest.raises(DiagnosticError) as caught:
        load_graph(json.dumps(graph), "p.graph.json")
    assert len(caught.value.diagnostics) == 100


def test_error_limit_stops_the_parser_once() -> None:
    diagnostics = parse(SourceFile("p.nav", "start at a\n" + ">\n" * 300)).diagnostics
    codes = [d.code for d in diagnostics]
    assert codes.count("E003") == 100 and codes.count("E009") == 1


@pytest.mark.parametrize("newline", ["\n", "\r\n"])
@pytest.mark.parametrize(
    ("text", "column"), [("start at door{nl}go to{nl}go to exit{nl}", 6), ("wait 5{nl}", 7)]
)
def test_the_end_of_a_line_is_pointed_at_on_that_line(newline: str, text: str, column: int) -> None:
    # Not over the line break (which ends on the next line), and a CR is no part of the text.
    program = text.format(nl=newline)
    (found,) = [d for d in front_end(SourceFile("p.nav", program)).diagnostics if d.code == "E001"]
    assert found.primary is not None
    span = found.primary.span
    line = program[: span.start].count("\n") + 1
    assert (span.line, span.column, span.end_line, span.end_column) == (line, column, line, column)


@pytest.mark.parametrize(
    ("text", "help_text"),
    [
        ("go to 3rd\n", 'quote a name that starts with a digit: `"3rd"`'),
        ("go to exit\tgo to door\n", "end the statement before `go` with `;` or a line break"),
        ("start at door\rgo to exit\r", "this line ends with a bare CR"),
        ('go to "a"b\n', 'write the name inside one pair of quotes: `"ab"`'),
        ('go to "loading" bay\n', 'quote a name that contains spaces: `"loading bay"`'),
        ("go to loading bay\n", 'quote a name that contains spaces: `"loading bay"`'),
    ],
)
def test_the_help_of_a_word_too_many_is_the_fix_it_needs(text: str, help_text: str) -> None:
    found = front_end(SourceFile("p.nav", f"start at door\n{text}")).diagnostics
    assert found and found[0].code == "E001"
    assert found[0].help is not None and found[0].help.startswith(help_text), found[0].help


def test_a_block_opened_on_the_next_line_gets_the_rule() -> None:
    text = "start at door\navoid sign\n< go to exit >\n"
    found = front_end(SourceFile("p.nav", text)).diagnostics
    assert found[0].code == "E001" and found[0].help is not None
    assert found[0].help.startswith("a block's `<` goes on the line of its `loop N` or `avoid L`")


@pytest.mark.parametrize(
    ("text", "help_text"),
    [
        ("go too exit\n", "did you mean `to`?"),
        ("go ot exit\n", "did you mean `to`?"),  # two letters swapped
        ("og to exit\n", "did you mean `go to`?"),
        ("start ta exit\n", "did you mean `at`?"),
        ("start att exit\n", "did you mean `at`?"),
        ("avoid sign withn 2 < go to exit >\n", "did you mean `within`?"),
        ("avoid sign with 2 m\ngo to exit\n", "did you mean `within`?"),
        ("wait 5 mins\n", "did you mean `min`?"),
        ("wait 5 secs\n", "a duration needs its unit: `5 s` or `5 min`"),
        # A word that is no keyword's misspelling is still a second word of a name.
        ("avoid loading bay\ngo to exit\n", 'quote a name that contains spaces: `"loading bay"`'),
    ],
)
def test_a_misspelt_keyword_gets_the_keyword(text: str, help_text: str) -> None:
    found = front_end(SourceFile("p.nav", f"start at door\n{text}")).diagnostics
    assert found and found[0].code == "E001"
    assert found[0].help == help_text


@pytest.mark.parametrize(
    ("text", "help_text"),
    [
        # A stray closing quote: the name in one pair of quotes, not `"exit""`.
        ('go to exit"\n', 'write the name inside one pair of quotes: `"exit"`'),
        ('go to "loading"bay"\n', 'write the name inside one pair of quotes: `"loadingbay"`'),
        # A number with an exponent is read as a number and a word.
        ("loop 1e3 < go to exit >\n", "write the number without an exponent: `1000`"),
        ("wait 2.5e-1 s\n", "write the number without an exponent: `0.25`"),
        ("avoid sign within 1E2 m\ngo to exit\n", "write the number without an exponent: `100`"),
        ("wait 1e400 s\n", "write the number without an exponent"),
        ("go to exit, door\n", "`go to` takes one landmark"),
    ],
)
def test_the_help_says_what_was_meant(text: str, help_text: str) -> None:
    found = front_end(SourceFile("p.nav", f"start at door\n{text}")).diagnostics
    assert found and found[0].code == "E001"
    assert found[0].help is not None and found[0].help.startswith(help_text), found[0].help


@pytest.mark.parametrize(
    ("text", "quoted"),
    [
        ("go\t\tto \t exit door\n", "go to exit"),
        ('go  to\t"loading  bay" door\n', 'go to "loading  bay"'),  # a name as written
    ],
)
def test_the_statement_quoted_in_a_message_has_its_spaces_as_one(text: str, quoted: str) -> None:
    [found] = front_end(SourceFile("p.nav", f"start at door\n{text}")).diagnostics
    assert found.message == f"expected `;` or a new line after `{quoted}`, found `door`"


def test_visit_lists_a_name_once_after_nfc_normalisation() -> None:
    text = 'start at door\nvisit "caf\u00e9", exit, "cafe\u0301"\n'
    found = front_end(SourceFile("p.nav", text)).diagnostics
    assert [d.code for d in found] == ["E123"]
    assert found[0].primary is not None and found[0].primary.span.column == 21
