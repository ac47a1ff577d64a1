"""Hypothesis properties: fmt keeps meaning and is idempotent; the front end never raises on
arbitrary text or bytes; the lowered graph executes like the program reads; the comments the
parser records are comments, and lexing one line finds the same."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from navlang.diagnostics import DiagnosticError
from navlang.lang.ast import KEYWORDS, Avoid, AvoidBlock, Command, Loop, Program, Statement
from navlang.lang.ast import names as names_of
from navlang.lang.formatter import format_program
from navlang.lang.lower import lower
from navlang.lang.motion import MotionGraph
from navlang.lang.parser import landmark_uses, line_comments, parse
from navlang.lang.pipeline import front_end
from navlang.lang.reader import decode
from navlang.source import SourceFile

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])

identifiers = st.from_regex(r"[A-Za-z_][A-Za-z0-9_\-]{0,8}", fullmatch=True)
quoted = st.text(
    st.characters(blacklist_characters='"\n\r', blacklist_categories=("Cs",)),
    min_size=1,
    max_size=8,
).map(lambda s: f'"{s}"')
names = st.one_of(identifiers, st.sampled_from(KEYWORDS), quoted)
numbers = st.from_regex(r"0{0,2}[0-9]{1,3}(\.[0-9]{1,3})?", fullmatch=True)
counts = st.from_regex(r"0{0,1}[1-3]", fullmatch=True)
spaces = st.sampled_from([" ", "  ", "\t"])
comments = st.one_of(st.just(""), st.from_regex(r"#[ a-z;<>#\"]{0,10}", fullmatch=True))


@st.composite
def separators(draw: st.DrawFn) -> str:
    comment = draw(comments)
    base = draw(st.sampled_from(["\n", ";", "\n\n", " ; ", ";\n", "\n\n\n"]))
    return (f"  {comment}\n" if comment else "") + base


def simple() -> st.SearchStrategy[str]:
    command = st.tuples(
        st.sampled_from(["start at", "go to", "stop at", "left at", "right at"]), names
    ).map(" ".join)
    radius = st.one_of(
        st.just(""),
        st.tuples(numbers, st.sampled_from(["", " m"])).map(lambda t: f" within {t[0]}{t[1]}"),
    )
    avoid = st.tuples(names, radius).map(lambda t: f"avoid {t[0]}{t[1]}")
    return st.one_of(command, avoid)


@st.composite
def statement_lists(draw: st.DrawFn, depth: int = 0) -> str:
    items = []
    for _ in range(draw(st.integers(0, 4))):
        if depth < 3 and draw(st.integers(0, 4)) == 0:
            head = draw(
                st.one_of(
                    counts.map(lambda c: f"loop {c}"),
                    simple().filter(lambda s: s.startswith("avoid")),
                )
            )
            body = draw(statement_lists(depth + 1))
            gap = draw(spaces)
            items.append(f"{head}{gap}<{draw(separators()) if body else ' '}{body}{gap}>")
        else:
            items.append(draw(simple()))
    out = ""
    for item in items:
        out += item + draw(separators())
    return out


def _parse(text: str) -> Program:
    result = parse(SourceFile("p.nav", text))
    assert result.program is not None, [d.message for d in result.diagnostics]
    return result.program


@FAST
@given(statement_lists())
def test_fmt_keeps_meaning_and_is_idempotent(text: str) -> None:
    program = _parse(text)
    formatted = format_program(program, SourceFile("p.nav", text))
    again = _parse(formatted)
    assert again == program
    assert format_program(again, SourceFile("p.nav", formatted)) == formatted


@FAST
@given(st.text(max_size=300))
def test_front_end_never_raises_on_text(text: str) -> None:
    result = front_end(SourceFile("p.nav", text))
    assert (result.program is None) == any(d.code < "E100" for d in result.diagnostics)


@FAST
@given(st.binary(max_size=300))
def test_reading_bytes_gives_only_diagnostics(data: bytes) -> None:
    try:
        source = decode(data, "p.nav")
    except DiagnosticError as exc:
        assert {d.code for d in exc.diagnostics} <= {"E010", "E011"}
        return
    front_end(source)


@FAST
@given(st.lists(st.sampled_from(["go to", "loop 2", "<", ">", ";", "\n", "a", '"', "$", "#"])))
def test_front_end_never_raises_on_token_soup(words: list[str]) -> None:
    front_end(SourceFile("p.nav", " ".join(words)))


def test_ten_megabytes_is_refused_quickly() -> None:
    text = "go to pillar\n" * (10 * 2**20 // 13 + 1)
    result = front_end(SourceFile("big.nav", text))
    assert [d.code for d in result.diagnostics] == ["E020"]


def _expand(statements: tuple[Statement, ...]) -> list[str]:
    """What the program does, read directly off the tree (the reference)."""
    out: list[str] = []
    for s in statements:
        if isinstance(s, Command):
            out.append(f"{s.kind.value} {s.landmark.text}")
        elif isinstance(s, Avoid):
            out.append(f"avoid {s.landmark.text}")
        elif isinstance(s, Loop):
            for _ in range(int(s.count.text)):
                out += _expand(s.body)
        elif isinstance(s, AvoidBlock):
            out += [f"begin {s.landmark.text}", *_expand(s.body), "end"]
    return out


def _execute(graph: MotionGraph) -> list[str]:
    """Run the graph by the visit-count rules of `navlang.lang.motion`."""
    visits: dict[int, int] = {}
    out: list[str] = []
    node_id = graph.entry
    while node_id is not None and len(out) < 10_000:
        visits[node_id] = visits.get(node_id, 0) + 1
        node = graph.node(node_id)
        if node.kind.value in ("avoid_begin",):
            out.append(f"begin {node.landmark}")
        elif node.kind.value == "avoid_end":
            out.append("end")
        elif node.kind.value == "avoid":
            out.append(f"avoid {node.landmark}")
        elif node.kind.value != "loop":
            out.append(f"{node.kind.value} {node.landmark}")
        taken = None
        for edge in graph.out_edges(node_id):
            c = edge.condition
            if c is None or c.op.holds(visits.get(c.node, 0), c.value):
                taken = edge
                break
        if taken is None:
            break
        for reset in taken.resets:
            visits[reset] = 0
        node_id = taken.target
    return out


@FAST
@given(statement_lists())
def test_lowered_graph_runs_like_the_program(text: str) -> None:
    program = _parse(text)
    assert _execute(lower(program)) == _expand(program.statements)


@FAST
@given(statement_lists(), st.lists(names, max_size=3))
def test_the_token_scan_finds_the_names_the_parser_finds(text: str, visited: list[str]) -> None:
    """Editors find uses in a program that does not parse by its tokens; on one that does,
    the scan and the tree agree, name for name and span for span."""
    if visited:
        text += "visit " + ", ".join(visited) + "\n"
    source = SourceFile("p.nav", text)
    tree = [(n.text, n.span) for n in names_of(_parse(text).statements)]
    assert [(n.text, n.span) for n in landmark_uses(source)] == tree


@FAST
@given(statement_lists())
def test_recorded_comments_start_with_a_hash_and_lie_outside_quoted_names(text: str) -> None:
    """The generated comments hold `#`, `"`, `;`, `<` and `>`, and quoted names `#`."""
    source = SourceFile("p.nav", text)
    program = _parse(text)
    spans = [n.span for n in names_of(program.statements)]
    for comment in program.comments:
        assert text[comment.start : comment.end].startswith("#")
        assert text[comment.end : comment.end + 1] in ("", "\n")  # it runs to the line end
        assert not any(n.start < comment.end and comment.start < n.end for n in spans)
    # Every `#` outside the quoted names starts a comment or lies in one.
    hashes = {i for i, c in enumerate(text) if c == "#"}
    quoted = {i for n in spans for i in range(n.start, n.end)}
    covered = {i for c in program.comments for i in range(c.start, c.end)}
    assert hashes - quoted <= covered
    assert [c for line in range(1, source.line_count + 1) for c in line_comments(source, line)] == [
        *program.comments
    ]


@FAST
@given(st.text(st.sampled_from('go to a"#;<>\n\r\u2028 \t'), max_size=80))
def test_a_broken_program_records_the_comments_its_lines_hold(text: str) -> None:
    """Parsed or not, the recorded comments are those lexing each line alone finds."""
    source = SourceFile("p.nav", text)
    parsed = parse(source)
    by_line = [c for line in range(1, source.line_count + 1) for c in line_comments(source, line)]
    assert list(parsed.comments) == by_line
    assert all(text[c.start] == "#" and "\n" not in text[c.start : c.end] for c in by_line)
