"""What stands at a place in a program, and where a landmark is used: the questions an editor
asks, answered on the AST in the project's own positions (1-based lines, code-point columns)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from navlang.compile.path import CompiledPath, Segment
from navlang.lang.ast import AvoidBlock, Loop, Name, Program, Statement, names, walk
from navlang.lang.parser import landmark_uses, parse
from navlang.names import normal_name
from navlang.source import SourceFile, Span


@dataclass(frozen=True)
class Occurrence:
    """One use of a landmark name in a program (the span covers any quotes)."""

    path: Path
    span: Span


def contains(span: Span, line: int, column: int) -> bool:
    """`span` holds the position, its end included (a cursor just after a word is on it)."""
    if (line, column) < (span.line, span.column):
        return False
    return (line, column) <= (span.end_line, span.end_column)


def name_at(program: Program, line: int, column: int) -> Name | None:
    for name in names(program.statements):
        if contains(name.span, line, column):
            return name
    return None


def statement_at(program: Program, line: int, column: int) -> Statement | None:
    """The innermost statement whose words (a block's head, not its body) hold the position."""
    for statement, _ in walk(program.statements):
        head = statement.head if isinstance(statement, AvoidBlock | Loop) else statement.span
        if contains(head, line, column):
            return statement
    return None


def segments_of(compiled: CompiledPath | None, statement: Statement) -> list[Segment]:
    """The executed segments a statement produced (one per loop iteration), in order."""
    if compiled is None:
        return []
    start = (statement.span.line, statement.span.column)
    return [s for s in compiled.segments if (s.line, s.column) == start]


def occurrences(programs: list[tuple[Path, str]], name: str) -> list[Occurrence]:
    """Every use of `name` (compared after NFC normalisation) in the given programs, in order,
    in the programs' positions (the text read as the front end reads it: without a byte order
    mark). A program with syntax errors has no tree: its uses are found by its tokens."""
    wanted = normal_name(name)
    found: list[Occurrence] = []
    for path, text in programs:
        source = SourceFile(str(path), text.removeprefix("\ufeff"))
        program = parse(source).program
        used = names(program.statements) if program is not None else landmark_uses(source)
        found += [Occurrence(path, n.span) for n in used if normal_name(n.text) == wanted]
    return found
