"""Text -> `Program`, with every syntax error reported in the user's words.

A correct program takes lark's fast path. When lark rejects the text, the file is parsed a
second time token by token through lark's interactive parser, which is where the errors are
explained and the parser recovers: the bad statement is dropped (the parser state goes back to
a copy taken where the statement began) and parsing resumes at the next `;`, line end or `>`,
so one run reports every bad statement. Neither pass recurses, so nesting depth is only bounded
by `max_depth` (its own diagnostic).

Both passes record the comments their lexer meets (`grammar.comment_tokens`), so the result
knows every comment's span also when the program does not parse.
"""

from __future__ import annotations

import gc
import re
import unicodedata
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

from navlang.diagnostics import Diagnostic, error, suggestion_help
from navlang.lang._lalr import InteractiveParser, Token, Tree, UnexpectedInput, UnexpectedToken
from navlang.lang.ast import (
    KEYWORDS,
    Avoid,
    AvoidBlock,
    Budget,
    Command,
    Do,
    Duration,
    Loop,
    Name,
    Number,
    Program,
    Statement,
    Visit,
    Wait,
)
from navlang.lang.grammar import comment_tokens
from navlang.lang.grammar import parser as lark_parser
from navlang.lang.motion import Kind
from navlang.source import SourceFile, Span

MAX_SYNTAX_ERRORS = 100

_COMMANDS = {
    "start_at": Kind.START,
    "go_to": Kind.GOTO,
    "stop_at": Kind.STOP,
    "left_at": Kind.LEFT,
    "right_at": Kind.RIGHT,
}
_KEYWORD_TERMINALS = frozenset(k.upper() for k in KEYWORDS)
_NAME_TERMINALS = _KEYWORD_TERMINALS | {"NAME", "STRING", "OPEN_STRING"}
_STATEMENT_STARTS = (
    "start at",
    "go to",
    "stop at",
    "left at",
    "right at",
    "avoid",
    "wait",
    "do",
    "visit",
    "budget",
    "loop",
)
_SEPARATORS = frozenset({"_SEMI", "_NEWLINE"})
_SYNC = _SEPARATORS | {"CLOSE", "$END"}
# The first word of each statement (`_STATEMENT_STARTS`) as a terminal.
_STATEMENT_TERMINALS = frozenset(start.split()[0].upper() for start in _STATEMENT_STARTS)
_WORD_BREAKS = frozenset(' \t\r\n\f\v;,<>#"')
_GAPS = re.compile(r'"[^"\n]*"?|[ \t\f\r\v]+')


@dataclass(frozen=True)
class Parsed:
    """`program` is None when there is any syntax error (then `diagnostics` says why).
    `comments` are the spans of every comment of the text, in order, from its `#` to the end
    of its line (without a CR), whether or not the program parses; `program.comments` too."""

    program: Program | None
    diagnostics: tuple[Diagnostic, ...] = field(default=())
    comments: tuple[Span, ...] = field(default=())


def parse(source: SourceFile, *, max_depth: int = 200) -> Parsed:
    with without_gc(), comment_tokens() as found:
        parser = lark_parser()
        try:
            tree = parser.parse(source.text)
        except UnexpectedInput:
            found.clear()  # those before the error; the second pass lexes the whole text
            diagnostics = tuple(_Recovery(source, max_depth).run())
            return Parsed(None, diagnostics, _comment_spans(source, found))
        return _Builder(source, max_depth).build(tree, _comment_spans(source, found))


def line_comments(source: SourceFile, line: int) -> tuple[Span, ...]:
    """The comments on one line of `source` (none or one), found by lexing that line alone: no
    token runs past a line end, so the line lexes as it does within the whole text. For text
    with no parse at hand (an editor's newest version, a file over the size limit)."""
    if not 1 <= line <= source.line_count:
        return ()
    start = source.line_starts[line - 1]
    end = source.line_starts[line] if line < source.line_count else len(source.text)
    with comment_tokens() as found:
        for _ in lark_parser().lex(source.text[start:end]):
            pass
    return _comment_spans(source, found, start)


def _comment_spans(source: SourceFile, tokens: list[Token], offset: int = 0) -> tuple[Span, ...]:
    """The spans of COMMENT tokens lexed from `source.text[offset:]`."""
    return tuple(
        source.span(offset + (t.start_pos or 0), offset + (t.end_pos or 0)) for t in tokens
    )


# The words before a landmark name at a statement's start (`visit` also takes `, name`s).
_BEFORE_NAME = {("START", "AT"), ("STOP", "AT"), ("LEFT", "AT"), ("RIGHT", "AT"), ("GO", "TO")}
_STATEMENT_BOUNDARY = _SEPARATORS | {"OPEN", "CLOSE"}


def landmark_uses(source: SourceFile) -> list[Name]:
    """The landmark names a program uses, found by its tokens alone: for a program that does
    not parse, so that an editor still finds (and renames) the uses in its sound statements.
    A name counts where it follows a command's words at a statement's start."""
    tokens = list(lark_parser().lex(source.text))
    types = [t.type for t in tokens]
    found: list[Name] = []
    for i in range(len(tokens)):
        if i > 0 and types[i - 1] not in _STATEMENT_BOUNDARY:
            continue
        if tuple(types[i : i + 2]) in _BEFORE_NAME:
            at = [i + 2]
        elif types[i] == "AVOID":
            at = [i + 1]
        elif types[i] == "VISIT":
            at = [i + 1]
            while at[-1] + 2 < len(tokens) and types[at[-1] + 1] == "_COMMA":
                at.append(at[-1] + 2)
        else:
            continue
        found += [
            Name(_name_text(tokens[j]), _token_span(source, tokens[j]))
            for j in at
            if j < len(tokens) and types[j] in _NAME_TERMINALS
        ]
    return found


@contextmanager
def without_gc() -> Iterator[None]:
    """The cyclic garbage collector paused. Parsing allocates several objects per token
    (tokens, trees, spans, nodes), none of them in cycles, and the collector's passes over the
    growing heap took half the time of parsing a large program."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def normalise_number(text: str) -> str:
    negative = text.startswith("-")
    whole, dot, fraction = text.lstrip("-").partition(".")
    out = whole.lstrip("0") or "0"
    if dot:
        out += "." + (fraction.rstrip("0") or "0")
    if negative and out.strip("0.") != "":
        out = "-" + out
    return out


def _token_span(source: SourceFile, token: Token) -> Span:
    """The token's span from lark's own line and column counts (code points, 1-based)."""
    start = token.start_pos or 0
    if token.type == "OPEN_STRING" and str(token).endswith("\r"):
        return source.span(start, start + len(token) - 1)
    if token.type == "_NEWLINE":
        # The end of the line's text, on that line: a CR before the LF is no part of it, and
        # a span over the line break itself would end on the next line.
        while start > 0 and source.text[start - 1] == "\r":
            start -= 1
        return source.span(start, start)
    if token.line is None or token.end_line is None or token.type == "$END":
        return source.span(start, token.end_pos if token.end_pos is not None else start)
    return Span(
        source.name,
        token.line,
        token.column or 1,
        token.end_line,
        token.end_column or 1,
        start,
        token.end_pos or start,
    )


def _join(first: Span, last: Span) -> Span:
    """From the start of `first` to the end of `last` (same file)."""
    return Span(
        first.file, first.line, first.column, last.end_line, last.end_column, first.start, last.end
    )


def _token_problem(source: SourceFile, token: Token) -> Diagnostic | None:
    """Tokens the grammar accepts as names but that are errors: an unclosed or empty quote."""
    if token.type == "OPEN_STRING":
        return error(
            "E005",
            'unclosed `"`: a quoted name must end on the same line',
            _token_span(source, token),
            'this `"` is never closed',
            help='add the closing `"`',
        )
    if token.type == "STRING" and str(token) == '""':
        return error(
            "E006", "empty landmark name", _token_span(source, token), "this name is empty"
        )
    return None


def _name_text(token: Token) -> str:
    text = str(token)
    if token.type == "STRING":
        return text[1:-1]
    if token.type == "OPEN_STRING":
        return text[1:].rstrip("\r")
    return text


# --- the fast path: lark's tree -> Program, iteratively -------------------------------------


class _Frame:
    __slots__ = ("children", "depth", "out", "tree")

    def __init__(
        self,
        tree: Tree[Token] | None,
        children: Iterator[Tree[Token] | Token],
        out: list[Statement],
        depth: int,
    ) -> None:
        self.tree, self.children, self.out, self.depth = tree, children, out, depth


class _Builder:
    def __init__(self, source: SourceFile, max_depth: int) -> None:
        self.source = source
        self.max_depth = max_depth
        self.problems: list[Diagnostic] = []

    def build(self, tree: Tree[Token], comments: tuple[Span, ...]) -> Parsed:
        top: list[Statement] = []
        frames = [_Frame(None, iter(tree.children), top, 0)]
        while frames:
            frame = frames[-1]
            child = next(frame.children, None)
            if child is None:
                frames.pop()
                if frame.tree is not None:
                    frames[-1].out.append(self._block(frame.tree, tuple(frame.out)))
                continue
            assert isinstance(child, Tree)
            if child.data in ("loop", "avoid_block"):
                block = child.children[-1]
                assert isinstance(block, Tree)
                if frame.depth >= self.max_depth:
                    opener = block.children[0]
                    assert isinstance(opener, Token)
                    too_deep = _too_deep(self.source, opener, self.max_depth)
                    return Parsed(None, (too_deep,), comments)
                frames.append(_Frame(child, iter(block.children[1:-1]), [], frame.depth + 1))
            else:
                frame.out.append(self._simple(child))
        if self.problems:
            return Parsed(None, tuple(self.problems), comments)
        whole = self.source.span(0, len(self.source.text))
        return Parsed(Program(tuple(top), whole, comments), comments=comments)

    def _span(self, first: Token, last: Token) -> Span:
        return _join(_token_span(self.source, first), _token_span(self.source, last))

    def _name(self, tree: Tree[Token]) -> Name:
        token = tree.children[0]
        assert isinstance(token, Token)
        problem = _token_problem(self.source, token)
        if problem:
            self.problems.append(problem)
        return Name(_name_text(token), _token_span(self.source, token))

    def _number(self, token: Token) -> Number:
        return Number(normalise_number(str(token)), _token_span(self.source, token))

    def _radius(self, children: list[Tree[Token] | Token]) -> tuple[Number | None, Token | None]:
        """The radius and the last token of an `avoid` head."""
        for child in children:
            if isinstance(child, Tree) and child.data == "radius":
                number, last = child.children[1], child.children[-1]
                assert isinstance(number, Token) and isinstance(last, Token)
                return self._number(number), last
        return None, None

    def _duration(self, tree: Tree[Token]) -> Duration:
        number, unit = tree.children
        assert isinstance(number, Token) and isinstance(unit, Token)
        return Duration(self._number(number), str(unit), self._span(number, unit))

    def _simple(self, tree: Tree[Token]) -> Statement:
        first = tree.children[0]
        assert isinstance(first, Token)
        start = _token_span(self.source, first)
        if tree.data in ("wait", "budget"):
            duration_tree = tree.children[1]
            assert isinstance(duration_tree, Tree)
            duration = self._duration(duration_tree)
            kind = Wait if tree.data == "wait" else Budget
            return kind(duration, _join(start, duration.span))
        if tree.data == "visit":
            listed = []
            for child in tree.children[1:]:
                assert isinstance(child, Tree)
                listed.append(self._name(child))
            return Visit(tuple(listed), _join(start, listed[-1].span))
        if tree.data == "do":
            action_tree = tree.children[1]
            assert isinstance(action_tree, Tree)
            action = self._name(action_tree)
            return Do(action, _join(start, action.span))
        name_tree = tree.children[-1] if tree.data != "avoid" else tree.children[1]
        assert isinstance(first, Token) and isinstance(name_tree, Tree)
        name = self._name(name_tree)
        if tree.data == "avoid":
            radius, last = self._radius(tree.children)
            end = _token_span(self.source, last) if last else name.span
            return Avoid(name, radius, _join(start, end))
        return Command(_COMMANDS[str(tree.data)], name, _join(start, name.span))

    def _block(self, tree: Tree[Token], body: tuple[Statement, ...]) -> Statement:
        first = tree.children[0]
        block = tree.children[-1]
        assert isinstance(first, Token) and isinstance(block, Tree)
        opener, closer = block.children[0], block.children[-1]
        assert isinstance(opener, Token) and isinstance(closer, Token)
        span = self._span(first, closer)
        open_span = _token_span(self.source, opener)
        close_span = _token_span(self.source, closer)
        if tree.data == "loop":
            count = tree.children[1]
            assert isinstance(count, Token)
            head = self._span(first, count)
            return Loop(self._number(count), body, span, head, open_span, close_span)
        name_tree = tree.children[1]
        assert isinstance(name_tree, Tree)
        name = self._name(name_tree)
        radius, last = self._radius(tree.children)
        head_end = _token_span(self.source, last) if last else name.span
        head = _join(_token_span(self.source, first), head_end)
        return AvoidBlock(name, radius, body, span, head, open_span, close_span)


def _too_deep(source: SourceFile, opener: Token, max_depth: int) -> Diagnostic:
    return error(
        "E021",
        f"blocks are nested more than {max_depth} levels deep",
        _token_span(source, opener),
        f"this `<` opens level {max_depth + 1}",
        help="flatten the program: nesting this deep is almost certainly generated by mistake",
    )


# --- the error path ---------------------------------------------------------------------------


class _Recovery:
    """Feeds tokens one by one, explains each error and resumes at the next sync token."""

    def __init__(self, source: SourceFile, max_depth: int) -> None:
        self.source = source
        self.max_depth = max_depth
        self.diagnostics: list[Diagnostic] = []
        self.syntax_errors = 0

    def run(self) -> list[Diagnostic]:
        tokens = iter(lark_parser().lex(self.source.text))
        diagnostics = self._run(tokens)
        for _ in tokens:  # lexed to the end after an early stop, for the comments there
            pass
        return diagnostics

    def _run(self, tokens: Iterator[Token]) -> list[Diagnostic]:
        ip = lark_parser().parse_interactive("")
        # `snapshot` is the parser state where the current statement began; `partial` holds
        # the tokens of that statement so far. Both are stacked per open block.
        snapshot = ip.copy(deepcopy_values=False)
        partial: list[Token] = []
        opens: list[tuple[Token, InteractiveParser, list[Token]]] = []
        last: Token | None = None
        pending: Token | None = None
        while True:
            token = pending if pending is not None else next(tokens, None)
            pending = None
            if token is None:
                self._end(ip, partial, opens, last)
                return self.diagnostics
            last = token
            problem = _token_problem(self.source, token)
            if problem:
                self.diagnostics.append(problem)
            if token.type == "OPEN" and len(opens) >= self.max_depth:
                self.diagnostics.append(_too_deep(self.source, token, self.max_depth))
                return self.diagnostics
            try:
                ip.feed_token(token)
            except UnexpectedToken:
                if not self._explain(ip, token, partial, bool(opens)):
                    return self.diagnostics
                sync = self._skip(token, tokens)
                ip = snapshot.copy(deepcopy_values=False)
                partial = []
                if sync is None:
                    self._end(ip, partial, opens, last)
                    return self.diagnostics
                last = sync
                if sync.type == "CLOSE" and not opens:
                    if sync is not token and not self._stray_close(sync):
                        return self.diagnostics
                    continue
                pending = sync
                continue
            if token.type in _SEPARATORS:
                snapshot, partial = ip.copy(deepcopy_values=False), []
            elif token.type == "OPEN":
                opens.append((token, snapshot, [*partial, token]))
                snapshot, partial = ip.copy(deepcopy_values=False), []
            elif token.type == "CLOSE":
                _, snapshot, head = opens.pop()
                partial = [*head, token]
            else:
                partial.append(token)

    def _count(self) -> bool:
        """Count one syntax error; False once the limit is reached (then stop)."""
        self.syntax_errors += 1
        if self.syntax_errors <= MAX_SYNTAX_ERRORS:
            return True
        self.diagnostics.append(
            error(
                "E009",
                f"too many syntax errors: stopped after {MAX_SYNTAX_ERRORS}",
                file=self.source.name,
                help="fix the first errors and run again",
            )
        )
        return False

    def _skip(self, bad: Token, tokens: Iterator[Token]) -> Token | None:
        """The first sync token from `bad` on that is not inside a block opened on the way."""
        depth = 0
        token: Token | None = bad
        while token is not None:
            if token.type == "OPEN":
                depth += 1
            elif token.type == "CLOSE" and depth > 0:
                depth -= 1
            elif token.type in _SYNC and depth == 0:
                return token
            token = next(tokens, None)
        return None

    def _stray_close(self, token: Token) -> bool:
        """Report a `>` outside any block; False once the error limit is reached."""
        if not self._count():
            return False
        self.diagnostics.append(
            error(
                "E003",
                "unmatched `>`",
                _token_span(self.source, token),
                "no block is open here",
                help="remove it, or open the block with `loop N <` or `avoid L <`",
            )
        )
        return True

    def _explain(
        self, ip: InteractiveParser, token: Token, partial: list[Token], in_block: bool
    ) -> bool:
        if token.type == "CLOSE" and not in_block:
            return self._stray_close(token)
        if not self._count():
            return False
        self.diagnostics.append(self._syntax_error(ip.accepts(), token, partial))
        return True

    def _syntax_error(self, expected: set[str], token: Token, partial: list[Token]) -> Diagnostic:
        span = _token_span(self.source, token)
        if token.type == "BAD_CHARACTER":
            char = str(token)[0]
            word = _word_around(self.source.text, span.start)
            # A combining accent (`e` + U+0301) shows on the letter before it, not alone.
            mark = unicodedata.combining(char) != 0
            shown = _shown_character(char, mark)
            return error(
                "E004",
                f"unexpected character {shown}",
                self.source.span(span.start, span.start + 1),
                "not part of any word of the language",
                help=_character_help(char, mark, word),
            )
        found = _describe(token)
        if not partial:
            return error(
                "E001",
                f"expected a statement, found {found}",
                span,
                "expected a statement",
                help="a block's `<` goes on the line of its `loop N` or `avoid L`: `avoid sign <`"
                if token.type == "OPEN"
                else _statement_help(token),
            )
        wanted = _expected_words(expected, partial[-1])
        context = self._context(partial)
        return error(
            "E001",
            f"expected {wanted} after `{context}`, found {found}",
            span,
            f"expected {wanted}",
            help=_help(expected, token, partial, self.source.text),
        )

    def _context(self, partial: list[Token]) -> str:
        first, last = partial[0], partial[-1]
        start, end = first.start_pos or 0, _token_span(self.source, last).end
        text = self.source.text[start:end]
        if "\n" in text or len(text) > 40:
            return str(last)
        # Tabs and runs of spaces between the words as one space (quoted names as written).
        return _GAPS.sub(lambda m: m.group() if m.group()[0] == '"' else " ", text)

    def _end(
        self,
        ip: InteractiveParser,
        partial: list[Token],
        opens: list[tuple[Token, InteractiveParser, list[Token]]],
        last: Token | None,
    ) -> None:
        try:
            ip.feed_eof(last)
            return
        except UnexpectedToken:
            pass
        end = Token(
            "$END", "", len(self.source.text), 0, 0, 0, len(self.source.text), len(self.source.text)
        )
        expected = ip.accepts()
        complete = bool(expected & (_SYNC - {"$END"}))
        if partial and not complete and self._count():
            self.diagnostics.append(self._syntax_error(expected, end, partial))
        for opener, _, _ in opens:
            if not self._count():
                return
            where = _token_span(self.source, opener)
            self.diagnostics.append(
                error(
                    "E002",
                    f"unclosed `<` opened at {where.at()}",
                    where,
                    "this `<` is never closed",
                    help="add `>` where the block ends",
                )
            )


def _word_around(text: str, offset: int) -> str:
    start = end = offset
    while start > 0 and text[start - 1] not in _WORD_BREAKS:
        start -= 1
    while end < len(text) and text[end] not in _WORD_BREAKS:
        end += 1
    return text[start:end]


def _describe(token: Token) -> str:
    if token.type == "_NEWLINE":
        return "the end of the line"
    if token.type == "$END":
        return "the end of the file"
    return f"`{token}`"


def _expected_words(expected: set[str], previous: Token) -> str:
    words: list[str] = []
    if expected & _NAME_TERMINALS and "NAME" in expected:
        words.append("an action name" if previous.type == "DO" else "a landmark name")
    if "NUMBER" in expected:
        if previous.type == "LOOP":
            words.append("a repeat count")
        elif previous.type == "WITHIN":
            words.append("a distance in metres")
        elif previous.type in ("WAIT", "BUDGET"):
            words.append("a duration (`5 s`, `1.5 min`)")
        else:
            words.append("a number")
    if "NAME" not in expected:
        words += [f"`{k}`" for k in KEYWORDS if k.upper() in expected]
    if "_COMMA" in expected:
        words.append("`,`")
    if "OPEN" in expected:
        words.append("`<`")
    if expected & _SEPARATORS:
        words.append("`;` or a new line")
    if "CLOSE" in expected:
        words.append("`>`")
    if not words:
        words.append("the end of the file")
    if len(words) == 1:
        return words[0]
    return ", ".join(words[:-1]) + " or " + words[-1]


def _invisible(char: str) -> bool:
    """A character a terminal shows as nothing, as a space, or by reordering what follows
    (a no-break space, a zero-width space, a right-to-left override)."""
    return unicodedata.category(char) in ("Zs", "Zl", "Zp", "Cf", "Cc", "Co", "Cn")


def _shown_character(char: str, mark: bool) -> str:
    if mark:
        return f"U+{ord(char):04X} (a combining mark)"
    if _invisible(char):
        name = unicodedata.name(char, "").lower()
        return f"U+{ord(char):04X}" + (f" ({name})" if name else "")
    return f"`{char}`"


def _character_help(char: str, mark: bool, word: str) -> str | None:
    if char in "{}":
        return "blocks are written between `<` and `>`: `loop 2 < … >`"
    if unicodedata.category(char) == "Zs":
        return "replace it with a plain space"
    if _invisible(char):
        return "delete it: it is invisible, or changes how the text around it is shown"
    if char.isalpha() or mark:
        return f'write a name with other characters in double quotes: `"{word}"`'
    return None


def _statement_help(token: Token) -> str:
    # `Go to`, `START AT`: the words are right, only their case is not.
    typed = [s for s in _STATEMENT_STARTS if s.split()[0] == str(token).lower()]
    if token.type == "NAME" and typed:
        return f"keywords are lower case: `{typed[0]}`"
    close = None
    if token.type == "NAME":
        swapped = [s for s in _STATEMENT_STARTS if _swapped(str(token), s.split()[0])]
        close = f"did you mean `{swapped[0]}`?" if swapped else None
        close = close or suggestion_help(str(token), _STATEMENT_STARTS)
    listed = ", ".join(f"`{s}`" for s in _STATEMENT_STARTS[:-1])
    return close or f"a statement begins with {listed} or `{_STATEMENT_STARTS[-1]}`"


def _swapped(word: str, keyword: str) -> bool:
    """`word` is `keyword` with two neighbouring letters swapped (`ot` for `to`), a typo
    the similarity ratio misses in short words."""
    if len(word) != len(keyword) or word == keyword:
        return False
    diff = [i for i, (a, b) in enumerate(zip(word, keyword, strict=True)) if a != b]
    return (
        len(diff) == 2
        and diff[1] == diff[0] + 1
        and word[diff[0]] == keyword[diff[1]]
        and word[diff[1]] == keyword[diff[0]]
    )


# Statements whose first two words are a command (`go to`), not a word and a name.
_TWO_WORDS = frozenset({"START", "GO", "STOP", "LEFT", "RIGHT"})
_EXPONENT = re.compile(r"-?[0-9]+(\.[0-9]+)?[eE][+-]?[0-9]+")


def _exponent_help(word: str) -> str | None:
    """Help for a number written with an exponent (`1e3`), which the lexer reads as the number
    `1` and the word `e3`."""
    if not _EXPONENT.fullmatch(word):
        return None
    from decimal import Decimal  # only for this help: keep it off `navlang check`'s start-up

    help = "write the number without an exponent"
    mantissa, _, exponent = word.lower().partition("e")
    if abs(int(exponent)) > 20:
        return help
    plain = format(Decimal(mantissa).scaleb(int(exponent)).normalize(), "f")
    return f"{help}: `{plain}`"


def _two_words_help(previous: Token, token: Token, text: str) -> str:
    """Help for a name followed by another word on its line."""
    gap = text[previous.end_pos or 0 : token.start_pos or 0]
    if "\r" in gap:
        return (
            "this line ends with a bare CR, which is no line break here: save the file with "
            "LF or CRLF line endings"
        )
    if token.type in _STATEMENT_TERMINALS:
        return f"end the statement before `{token}` with `;` or a line break"
    if not gap:  # `"a"b`, or `a"` (a stray closing quote opens a name that is empty)
        joined = _name_text(previous) + _name_text(token)
        return f'write the name inside one pair of quotes: `"{joined}"`'
    return f'quote a name that contains spaces: `"{_name_text(previous)} {_name_text(token)}"`'


def _help(expected: set[str], token: Token, partial: list[Token], text: str) -> str | None:
    previous = partial[-1]
    keyword = str(token).upper()
    if token.type == "NAME" and keyword in expected and keyword in _KEYWORD_TERMINALS:
        return f"keywords are lower case: `{str(token).lower()}`"
    if previous.type == "NUMBER" and token.type == "NAME" and previous.end_pos == token.start_pos:
        exponent = _exponent_help(_word_around(text, previous.start_pos or 0))
        if exponent:
            return exponent
    keywords = [k for k in KEYWORDS if k.upper() in expected]
    if token.type == "NAME" and "NAME" not in expected and keywords:
        # `go too`, `go ot`, `avoid sign withn 2`: a keyword the statement takes here, misspelt.
        swapped = [k for k in keywords if _swapped(str(token), k)]
        close = suggestion_help(str(token), keywords) or (
            f"did you mean `{swapped[0]}`?" if swapped else None
        )
        if close:
            return close
    if token.type == "_COMMA" and partial[0].type != "VISIT":
        words = " ".join(str(t) for t in partial[: 2 if partial[0].type in _TWO_WORDS else 1])
        what = "action" if partial[0].type == "DO" else "landmark"
        help = f"`{words}` takes one {what}: write one `{words}` statement for each"
        if partial[0].type == "GO":
            help += ", or `visit` them all in the shortest order (`visit a, b, c`)"
        return help
    if "NAME" in expected and token.type == "NUMBER":
        # The whole word: `3rd` is lexed as the number 3 and then a name.
        word = _word_around(text, token.start_pos or 0)
        return f'quote a name that starts with a digit: `"{word}"`'
    if (
        token.type in _NAME_TERMINALS
        and previous.type in _NAME_TERMINALS
        and previous.end_line == token.line
        and expected & _SEPARATORS
    ):
        return _two_words_help(previous, token, text)
    if token.type == "OPEN" and expected & _SEPARATORS:
        return "only `loop N` and `avoid L` take a block"
    if expected & {"S", "MIN"} and "NAME" not in expected:
        return f"a duration needs its unit: `{previous} s` or `{previous} min`"
    return None
