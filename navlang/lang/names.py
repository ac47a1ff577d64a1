"""Name resolution against the world's landmark file and the actions `world.toml` declares."""

from __future__ import annotations

from dataclasses import dataclass

from navlang.diagnostics import Diagnostic, Label, did_you_mean, error, suggestion_help
from navlang.lang.ast import Program, actions, names, quote
from navlang.names import normal_name
from navlang.source import Span


@dataclass(frozen=True)
class LandmarkTable:
    """The landmarks in scope: name -> span of its entry in the landmark file `file`, keyed by
    the name's normal form (`navlang.names.normal_name`)."""

    file: str
    spans: dict[str, Span]


def resolve(program: Program, table: LandmarkTable) -> list[Diagnostic]:
    """An E201 for every use of a name the table does not define."""
    out: list[Diagnostic] = []
    for name in names(program.statements):
        if normal_name(name.text) in table.spans:
            continue
        close = did_you_mean(name.text, table.spans)
        if close:
            secondary = [Label(table.spans[c], f"`{c}` is defined here") for c in close]
        else:
            secondary = [
                Label(Span.whole_line(table.file, 1), "landmarks are defined in this file")
            ]
        out.append(
            error(
                "E201",
                f"unknown landmark `{name.text}`",
                name.span,
                "not in the landmark file",
                secondary=secondary,
                help=suggestion_help(name.text, table.spans)
                or f"add `{name.text}` to `{table.file}`, or use a landmark it defines",
            )
        )
    return out


@dataclass(frozen=True)
class ActionTable:
    """The actions in scope: NFC-normalised name -> span of its `[actions.NAME]` header in the
    world file `file`."""

    file: str
    spans: dict[str, Span]


def resolve_actions(program: Program, table: ActionTable) -> list[Diagnostic]:
    """An E210 for every `do` of an action the world does not declare."""
    out: list[Diagnostic] = []
    for name in actions(program.statements):
        text = normal_name(name.text)
        if text in table.spans:
            continue
        close = did_you_mean(text, table.spans)
        if close:
            secondary = [Label(table.spans[c], f"`{c}` is declared here") for c in close]
        else:
            secondary = [Label(Span.whole_line(table.file, 1), "actions are declared in this file")]
        out.append(
            error(
                "E210",
                f"unknown action `{name.text}`",
                name.span,
                "not declared in the world",
                secondary=secondary,
                help=suggestion_help(text, table.spans)
                or f"declare it in `{table.file}`: `[actions.{quote(name.text)}]` with `duration = "
                "SECONDS`",
            )
        )
    return out
