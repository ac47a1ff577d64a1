"""The shared diagnostic model: spans, sorting, dedup, capping, suggestions."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from navlang.diagnostics import DiagnosticError, Sink, did_you_mean, error, suggestion_help, warning
from navlang.source import SourceFile


def test_positions_count_code_points_and_lines_from_one() -> None:
    source = SourceFile("a.nav", "go to é\nstart at 門\n")
    assert source.position(0) == (1, 1)
    assert source.position(7) == (1, 8)
    assert source.position(8) == (2, 1)
    assert source.position(18) == (2, 11)
    span = source.span(8, 16)
    assert (span.line, span.column, span.end_line, span.end_column) == (2, 1, 2, 9)
    assert source.line_text(2) == "start at 門"
    assert source.line_text(3) == ""
    assert source.line_text(99) == ""


def test_crlf_line_text_drops_carriage_return() -> None:
    assert SourceFile("a.nav", "go to a\r\nstop at b").line_text(1) == "go to a"


@given(st.text(max_size=200), st.data())
def test_offset_round_trips_through_line_and_column(text: str, data: st.DataObject) -> None:
    source = SourceFile("x", text)
    offset = data.draw(st.integers(0, len(text)))
    line, column = source.position(offset)
    assert source.line_starts[line - 1] + column - 1 == offset


def test_sink_sorts_by_position_then_severity_and_dedups() -> None:
    source = SourceFile("p.nav", "a\nb\nc\n")
    later = error("E100", "later", source.span(4, 5))
    early_warning = warning("W100", "early warning", source.span(0, 1))
    early_error = error("E101", "early error", source.span(0, 1))
    sink = Sink()
    sink.extend([later, early_warning, early_error, later])
    assert [d.code for d in sink] == ["E101", "W100", "E100"]
    assert sink.error_count() == 2 and sink.warning_count() == 1
    assert len(sink) == 3


def test_sink_caps_and_reports_how_many_were_left_out() -> None:
    sink = Sink(limit=2)
    for i in range(5):
        sink.add(error("E100", f"problem {i}", file="f"))
    shown, omitted = sink.capped()
    assert len(shown) == 2 and omitted == 3


def test_raise_if_errors_carries_all_diagnostics() -> None:
    sink = Sink()
    sink.add(warning("W100", "only a warning", file="f"))
    sink.raise_if_errors()
    sink.add(error("E100", "broken", file="f"))
    try:
        sink.raise_if_errors()
    except DiagnosticError as exc:
        assert [d.code for d in exc.diagnostics] == ["E100", "W100"]
    else:  # pragma: no cover
        raise AssertionError("expected DiagnosticError")


def test_did_you_mean_only_offers_names_in_scope() -> None:
    names = ["pillar", "pillow", "door", "exit"]
    assert did_you_mean("pill", names) == ["pillar", "pillow"]
    assert did_you_mean("pilar", names) == ["pillar"]
    assert did_you_mean("zzz", names) == []
    assert suggestion_help("dor", names) == "did you mean `door`?"
    assert suggestion_help("pill", names) == "did you mean `pillar` or `pillow`?"
    assert suggestion_help("zzz", names) is None
