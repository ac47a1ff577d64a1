"""The one diagnostic model shared by every stage, and the sink that collects diagnostics.

Stages never print and never exit: they return values plus diagnostics, or raise
`DiagnosticError` when they cannot go on. Only the CLI turns diagnostics into text and exit codes.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from functools import partial

from navlang.source import Span


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"

    @property
    def rank(self) -> int:
        return {"error": 0, "warning": 1, "note": 2}[self.value]


@dataclass(frozen=True, slots=True)
class Label:
    span: Span
    message: str = ""


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """A problem in the user's terms.

    `message` is lowercase with no final period and names in backticks. `file` is set for
    problems with a whole file (missing, unreadable) that have no span to point at.
    """

    code: str
    severity: Severity
    message: str
    primary: Label | None = None
    secondary: tuple[Label, ...] = ()
    notes: tuple[str, ...] = ()
    help: str | None = None
    file: str | None = None

    @property
    def path(self) -> str | None:
        return self.primary.span.file if self.primary else self.file

    def plain_text(self) -> str:
        """The message, then each note and the help on lines of their own: the text of a
        GitHub annotation or a SARIF result, where there is no room for snippets."""
        lines = [self.message, *(f"note: {note}" for note in self.notes)]
        if self.help:
            lines.append(f"help: {self.help}")
        return "\n".join(lines)

    def sort_key(self) -> tuple[str, int, int, int, str, str]:
        span = self.primary.span if self.primary else None
        return (
            self.path or "",
            span.line if span else 0,
            span.column if span else 0,
            self.severity.rank,
            self.code,
            self.message,
        )


def diagnostic(
    severity: Severity,
    code: str,
    message: str,
    span: Span | None = None,
    label: str = "",
    *,
    secondary: Sequence[Label] = (),
    notes: Sequence[str] = (),
    help: str | None = None,
    file: str | None = None,
) -> Diagnostic:
    primary = Label(span, label) if span else None
    return Diagnostic(code, severity, message, primary, tuple(secondary), tuple(notes), help, file)


error = partial(diagnostic, Severity.ERROR)
warning = partial(diagnostic, Severity.WARNING)


class DiagnosticError(Exception):
    """Raised by a stage that cannot continue; carries everything it found so far."""

    def __init__(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics = tuple(diagnostics)
        super().__init__("; ".join(d.message for d in self.diagnostics))

    def __reduce__(self) -> tuple[type[DiagnosticError], tuple[tuple[Diagnostic, ...]]]:
        # Pickled (a worker process's outcome) by its diagnostics, not by the joined message.
        return DiagnosticError, (self.diagnostics,)


@dataclass
class Sink:
    """Collects diagnostics; iteration gives them sorted, deduplicated and capped."""

    limit: int = 200
    _items: list[Diagnostic] = field(default_factory=list)

    def add(self, diagnostic: Diagnostic) -> None:
        self._items.append(diagnostic)

    def extend(self, diagnostics: Iterable[Diagnostic]) -> None:
        self._items.extend(diagnostics)

    @property
    def has_errors(self) -> bool:
        return any(d.severity is Severity.ERROR for d in self._items)

    def error_count(self) -> int:
        return sum(1 for d in self.sorted() if d.severity is Severity.ERROR)

    def warning_count(self) -> int:
        return sum(1 for d in self.sorted() if d.severity is Severity.WARNING)

    def sorted(self) -> list[Diagnostic]:
        unique = list(dict.fromkeys(self._items))
        unique.sort(key=Diagnostic.sort_key)
        return unique

    def capped(self) -> tuple[list[Diagnostic], int]:
        """The diagnostics to show and how many were left out by the cap."""
        items = self.sorted()
        return items[: self.limit], max(0, len(items) - self.limit)

    def __iter__(self) -> Iterator[Diagnostic]:
        return iter(self.capped()[0])

    def __len__(self) -> int:
        return len(self.sorted())

    def raise_if_errors(self) -> None:
        if self.has_errors:
            raise DiagnosticError(self.sorted())


def did_you_mean(name: str, candidates: Iterable[str], limit: int = 3) -> list[str]:
    """Close matches among names in scope, best first, ties broken by name."""
    import difflib  # only when a name is unknown: keep it off every start-up

    target = name.lower()
    scored = []
    for candidate in set(candidates):
        matcher = difflib.SequenceMatcher(None, target, candidate.lower())
        if matcher.real_quick_ratio() >= 0.6 and matcher.quick_ratio() >= 0.6:
            score = matcher.ratio()
            if score >= 0.6:
                scored.append((-score, candidate))
    return [candidate for _, candidate in sorted(scored)[:limit]]


def suggestion_help(name: str, candidates: Iterable[str]) -> str | None:
    """`did you mean `x`?` text, or None when nothing is close."""
    close = did_you_mean(name, candidates)
    if not close:
        return None
    if len(close) == 1:
        return f"did you mean `{close[0]}`?"
    return "did you mean " + ", ".join(f"`{c}`" for c in close[:-1]) + f" or `{close[-1]}`?"


@dataclass(frozen=True, slots=True)
class CodeDoc:
    """What one diagnostic code means, for `docs/errors.md` (generated from these)."""

    title: str
    explanation: str
    example: str
