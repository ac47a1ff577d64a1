"""`navlang fmt`: one canonical layout that keeps every comment and never changes meaning.

The style: one statement per line, blocks indented by four spaces with `>` on its own line,
names quoted only when they must be (not an identifier, or equal to a keyword), numbers
normalised, `within R m` always with its unit, at most one blank line where the source had
blank lines, a comment after code two spaces after it. A block written on one line stays on one
line (`loop 2 < go to a; go to b >`) when it holds only simple statements and no comments and
fits in 100 columns. Formatting its own output changes nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

from navlang.lang.ast import AvoidBlock, Loop, Program, Statement, head_text
from navlang.source import SourceFile

INDENT = "    "
WIDTH = 100


@dataclass
class _Line:
    """One output line, the source lines it came from and the offset where its code ends."""

    depth: int
    text: str
    first: int
    last: int
    end: int
    role: str = "statement"  # statement | open | close | comment
    comment: str = ""


@dataclass(frozen=True)
class _Comment:
    text: str
    line: int
    offset: int


def format_program(program: Program, source: SourceFile) -> str:
    """`program` as parsed from `source`, with the comments the parser recorded."""
    comments = [
        _Comment(source.text[c.start : c.end].rstrip(), c.line, c.start) for c in program.comments
    ]
    offsets = [c.offset for c in comments]
    lines = _layout(program, offsets)
    entries = _place_comments(lines, comments)
    out: list[str] = []
    previous: _Line | None = None
    for entry in entries:
        if (
            previous is not None
            and entry.first > previous.last + 1
            and previous.role != "open"
            and entry.role != "close"
        ):
            out.append("")
        text = INDENT * entry.depth + entry.text
        if entry.comment:
            text += "  " + entry.comment
        out.append(text)
        previous = entry
    return "".join(line + "\n" for line in out)


def _inline(block: AvoidBlock | Loop, depth: int, comments: list[int]) -> str | None:
    """The one-line form of a block, or None when it must be laid out over lines."""
    if block.span.line != block.span.end_line:
        return None
    if any(isinstance(s, AvoidBlock | Loop) for s in block.body):
        return None
    if any(block.span.start <= c < block.span.end for c in comments):
        return None
    body = "; ".join(head_text(s) for s in block.body)
    text = f"{head_text(block)} < {body} >" if body else f"{head_text(block)} < >"
    return text if len(INDENT * depth + text) <= WIDTH else None


def _layout(program: Program, comments: list[int]) -> list[_Line]:
    lines: list[_Line] = []
    stack: list[tuple[list[Statement], int, AvoidBlock | Loop | None]] = [
        (list(reversed(program.statements)), 0, None)
    ]
    while stack:
        pending, depth, block = stack[-1]
        if not pending:
            stack.pop()
            if block is not None:
                close = block.close
                lines.append(_Line(depth - 1, ">", close.line, close.line, close.end, "close"))
            continue
        statement = pending.pop()
        span = statement.span
        if not isinstance(statement, AvoidBlock | Loop):
            lines.append(_Line(depth, head_text(statement), span.line, span.end_line, span.end))
            continue
        one_line = _inline(statement, depth, comments)
        if one_line is not None:
            lines.append(_Line(depth, one_line, span.line, span.end_line, span.end))
            continue
        opened = statement.open
        head = f"{head_text(statement)} <"
        lines.append(_Line(depth, head, span.line, opened.line, opened.end, "open"))
        stack.append((list(reversed(statement.body)), depth + 1, statement))
    return lines


def _place_comments(lines: list[_Line], comments: list[_Comment]) -> list[_Line]:
    """A comment after code goes after the last output line that ends on its source line
    (one comment to a line); a comment on its own line goes before the next output line,
    indented like it (one level deeper when that line closes a block). Code can follow a
    comment on its line only past a bare CR, which is no line break here."""
    by_last: dict[int, _Line] = {}
    for line in lines:
        by_last[line.last] = line
    before: dict[int, list[_Line]] = {}
    tail: list[_Line] = []
    starts = [line.first for line in lines]
    cursor = 0
    for comment in comments:
        owner = by_last.get(comment.line)
        if owner is not None and owner.end <= comment.offset and not owner.comment:
            owner.comment = comment.text
            continue
        while cursor < len(lines) and starts[cursor] <= comment.line:
            cursor += 1
        entry = _Line(0, comment.text, comment.line, comment.line, comment.offset, "comment")
        if cursor == len(lines):
            tail.append(entry)
            continue
        nxt = lines[cursor]
        entry.depth = nxt.depth + (1 if nxt.role == "close" else 0)
        before.setdefault(cursor, []).append(entry)
    out: list[_Line] = []
    for index, line in enumerate(lines):
        out += before.get(index, [])
        out.append(line)
    return out + tail
