"""The typed syntax tree of a navlang program: frozen dataclasses, a span on every node.

Spans do not take part in equality, so `parse(fmt(x)) == parse(x)` compares meaning only.
Numbers keep their (normalised) text, so `2.0` stays distinguishable from `2` (a loop count
must be written as a whole number) and printing a tree gives back exactly its value.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, field

from navlang.lang.motion import Kind
from navlang.source import Span

# Words of the language. Any of them is still a landmark name where a name is expected.
KEYWORDS = (
    "start",
    "at",
    "go",
    "to",
    "stop",
    "left",
    "right",
    "avoid",
    "loop",
    "within",
    "m",
    "wait",
    "do",
    "visit",
    "budget",
    "s",
    "min",
)
_KEYWORD_SET = frozenset(KEYWORDS)
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*")


@dataclass(frozen=True)
class Name:
    """A landmark name as the program means it (without quotes)."""

    text: str
    span: Span = field(compare=False)


@dataclass(frozen=True)
class Number:
    """A number as written, normalised: no sign on zero, no leading zeros, no trailing zeros
    after the point (but a written point keeps one digit: `2.00` -> `2.0`)."""

    text: str
    span: Span = field(compare=False)

    @property
    def is_whole(self) -> bool:
        return "." not in self.text

    @property
    def value(self) -> float:
        return float(self.text)


@dataclass(frozen=True)
class Command:
    """`start at`, `go to`, `stop at`, `left at` or `right at` a landmark."""

    kind: Kind
    landmark: Name
    span: Span = field(compare=False)


@dataclass(frozen=True)
class Avoid:
    """`avoid L [within R [m]]`: applies to the next move. `radius` is None without `within`."""

    landmark: Name
    radius: Number | None
    span: Span = field(compare=False)


@dataclass(frozen=True)
class AvoidBlock:
    """`avoid L [within R [m]] < ... >`: applies to every move inside. `head` spans the words
    before `<`; `open`/`close` the brackets."""

    landmark: Name
    radius: Number | None
    body: tuple[Statement, ...]
    span: Span = field(compare=False)
    head: Span = field(compare=False)
    open: Span = field(compare=False)
    close: Span = field(compare=False)


@dataclass(frozen=True)
class Loop:
    """`loop N < ... >`. `count` is checked later (whole, at least 1)."""

    count: Number
    body: tuple[Statement, ...]
    span: Span = field(compare=False)
    head: Span = field(compare=False)
    open: Span = field(compare=False)
    close: Span = field(compare=False)


@dataclass(frozen=True)
class Duration:
    """A number of seconds or minutes as written (`5 s`, `1.5 min`)."""

    number: Number
    unit: str  # "s" | "min"
    span: Span = field(compare=False)

    @property
    def seconds(self) -> float:
        return self.number.value * (60.0 if self.unit == "min" else 1.0)

    @property
    def text(self) -> str:
        return f"{self.number.text} {self.unit}"


@dataclass(frozen=True)
class Wait:
    """`wait D`: the robot stays where it is for D."""

    duration: Duration
    span: Span = field(compare=False)


@dataclass(frozen=True)
class Do:
    """`do ACTION`: an action `world.toml` declares, run where the robot stands."""

    action: Name
    span: Span = field(compare=False)


@dataclass(frozen=True)
class Visit:
    """`visit a, b, c`: every landmark, in the order that makes the path shortest."""

    landmarks: tuple[Name, ...]
    span: Span = field(compare=False)


@dataclass(frozen=True)
class Budget:
    """`budget D`: the program's estimated duration must be at most D."""

    duration: Duration
    span: Span = field(compare=False)


Statement = Command | Avoid | AvoidBlock | Loop | Wait | Do | Visit | Budget


@dataclass(frozen=True)
class Program:
    """`comments`: the span of every comment, in order (the parser's `Parsed.comments`)."""

    statements: tuple[Statement, ...]
    span: Span = field(compare=False)
    comments: tuple[Span, ...] = field(default=(), compare=False)


def walk(statements: tuple[Statement, ...]) -> Iterator[tuple[Statement, int]]:
    """Every statement in source order with its block depth (0 = top level), without
    recursion so any nesting depth is safe."""
    stack: list[tuple[Iterator[Statement], int]] = [(iter(statements), 0)]
    while stack:
        items, depth = stack[-1]
        statement = next(items, None)
        if statement is None:
            stack.pop()
            continue
        yield statement, depth
        if isinstance(statement, AvoidBlock | Loop):
            stack.append((iter(statement.body), depth + 1))


def names(statements: tuple[Statement, ...]) -> Iterator[Name]:
    """Every landmark name used, in source order (action names are not landmarks)."""
    for statement, _ in walk(statements):
        if isinstance(statement, Visit):
            yield from statement.landmarks
        elif isinstance(statement, Command | Avoid | AvoidBlock):
            yield statement.landmark


def actions(statements: tuple[Statement, ...]) -> Iterator[Name]:
    """Every action name used by `do`, in source order."""
    for statement, _ in walk(statements):
        if isinstance(statement, Do):
            yield statement.action


def quote(name: str) -> str:
    """A landmark name as a program writes it: bare when it is an identifier and no keyword."""
    if _IDENTIFIER.fullmatch(name) and name not in _KEYWORD_SET:
        return name
    return f'"{name}"'


def head_text(statement: Statement) -> str:
    """A statement's words before any `<`, in canonical form (as `navlang fmt` writes them)."""
    if isinstance(statement, Command):
        return f"{statement.kind.value} {quote(statement.landmark.text)}"
    if isinstance(statement, Loop):
        return f"loop {statement.count.text}"
    if isinstance(statement, Wait | Budget):
        word = "wait" if isinstance(statement, Wait) else "budget"
        return f"{word} {statement.duration.text}"
    if isinstance(statement, Do):
        return f"do {quote(statement.action.text)}"
    if isinstance(statement, Visit):
        return "visit " + ", ".join(quote(n.text) for n in statement.landmarks)
    text = f"avoid {quote(statement.landmark.text)}"
    return f"{text} within {statement.radius.text} m" if statement.radius else text
