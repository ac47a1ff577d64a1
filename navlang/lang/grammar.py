"""The LALR parser for `grammar/navlang.lark`, without importing lark at run time.

Importing lark costs more than the rest of `navlang check`, so lark's standalone tool writes the
parser tables and lark's LALR runtime into `navlang/lang/_lalr.py`, which is committed and
shipped (`pytest --update-goldens` regenerates it; a test fails while it is stale). The module
records the grammar text it was built from. When `grammar/navlang.lark` has been edited since (a
developer's editable install), lark builds the tables of the edited grammar for the same runtime,
so the grammar file is always what parses.

The grammar ignores comments; lark's `lexer_callbacks` still hands the lexer's COMMENT tokens to
`_comment`, which keeps them for whoever records them (`comment_tokens`): the parser, whose
result carries every comment's span (`navlang fmt` keeps them, an editor knows where they are).
"""

from __future__ import annotations

import importlib.util
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from pathlib import Path
from typing import Any

from navlang.lang import _lalr

_OPTIONS: dict[str, Any] = {"parser": "lalr", "lexer": "basic", "maybe_placeholders": False}
_SHIFT = 0  # lark's serialised action codes: 0 shift (or goto), 1 reduce
_HEADER = (
    "# Generated from grammar/navlang.lark by lark's standalone tool (navlang/lang/grammar.py,\n"
    "# `generate`); do not edit. Regenerate with `pytest --update-goldens`.\n"
)


def grammar_text() -> str:
    # Beside the `navlang.grammar` package's __init__ (the top-level grammar/ folder in an
    # editable install, inside the package in a wheel). Not importlib.resources: it pulls in
    # zipfile, a few milliseconds of every `navlang check`.
    spec = importlib.util.find_spec("navlang.grammar")
    if spec is None or spec.origin is None:
        raise FileNotFoundError("the navlang.grammar package is not installed")
    return Path(spec.origin).with_name("navlang.lark").read_text(encoding="utf-8")


# Per thread: the workspace engine parses documents in several threads at once.
_recording = threading.local()


def _comment(token: _lalr.Token) -> _lalr.Token:
    found: list[_lalr.Token] | None = getattr(_recording, "comments", None)
    if found is not None:
        found.append(token)
    return token


_CALLBACKS = {"COMMENT": _comment}


@contextmanager
def comment_tokens() -> Iterator[list[_lalr.Token]]:
    """The COMMENT tokens `parser()`'s lexer meets in this thread while the block runs, in the
    order it meets them (a lexer stopped early has met only those before its stop)."""
    outer = getattr(_recording, "comments", None)
    found: list[_lalr.Token] = []
    _recording.comments = found
    try:
        yield found
    finally:
        _recording.comments = outer


@cache
def parser() -> _lalr.Lark:
    text = grammar_text()
    if text == _lalr.GRAMMAR:
        return _lalr.Lark_StandAlone(lexer_callbacks=_CALLBACKS)
    data, memo = _built(text).memo_serialize(_memo_types())
    return _lalr.Lark._load_from_dict(data, memo, lexer_callbacks=_CALLBACKS)


def generate(text: str) -> str:
    """The source of `_lalr.py` for `text`, the same bytes for the same grammar and lark."""
    from lark.tools.standalone import gen_standalone

    lines: list[str] = []

    def output(*parts: object) -> None:
        lines.append(" ".join(str(_canonical(part)) for part in parts))

    gen_standalone(_built(text), output=output)
    body = "\n".join(lines).rstrip("\n")
    for logged, silent in _SILENT_LOGGER:
        if logged not in body:  # a lark whose runtime reads otherwise: look again
            raise RuntimeError(f"lark's standalone runtime no longer has {logged!r}")
        body = body.replace(logged, silent, 1)
    return f"{_HEADER}{body}\nGRAMMAR = {text!r}\n"


# lark's runtime logs through `logging`, at level CRITICAL, which it never logs at: importing
# `logging` (and `string`'s templates with it) is 8 ms of `navlang check`'s start-up for
# nothing. The generated file gets a logger that drops every call instead.
_SILENT_LOGGER = (
    ("import logging\n", ""),
    (
        'logger: logging.Logger = logging.getLogger("lark")\n'
        "logger.addHandler(logging.StreamHandler())\n",
        "class _SilentLogger:\n"
        "    def __getattr__(self, name):\n"
        "        return lambda *args, **kwargs: None\n"
        "logger = _SilentLogger()\n",
    ),
    ("logger.setLevel(logging.CRITICAL)\n", ""),
)


def _canonical(part: object) -> object:
    """The serialised parser with its LALR table renumbered (see `canonical_table`)."""
    if not (isinstance(part, dict) and "parser" in part and "parser" in part["parser"]):
        return part
    frontend = part["parser"]
    return {**part, "parser": {**frontend, "parser": canonical_table(frontend["parser"])}}


def canonical_table(table: dict[str, Any]) -> dict[str, Any]:
    """Tokens numbered by name, states in the order a breadth-first walk from the start states
    meets them (shifts and gotos taken in token-name order).

    lark numbers both in set iteration order, which differs between runs even under one hash
    seed; a committed file that changed on every regeneration could not be reviewed.
    """
    names: dict[int, str] = table["tokens"]
    states: dict[int, dict[int, tuple[int, Any]]] = table["states"]
    token_id = {name: i for i, name in enumerate(sorted(names.values()))}
    order = [table["start_states"][start] for start in sorted(table["start_states"])]
    seen = set(order)
    for state in order:  # grows while it is walked
        for token in sorted(states[state], key=names.__getitem__):
            action, arg = states[state][token]
            if action == _SHIFT and arg not in seen:
                seen.add(arg)
                order.append(arg)
    order += sorted(set(states) - seen)
    new_id = {old: new for new, old in enumerate(order)}

    def renumbered(actions: dict[int, tuple[int, Any]]) -> dict[int, tuple[int, Any]]:
        moved = {
            token_id[names[token]]: (action, new_id[arg] if action == _SHIFT else arg)
            for token, (action, arg) in actions.items()
        }
        return dict(sorted(moved.items()))

    return {
        "tokens": {i: name for name, i in token_id.items()},
        "states": {new_id[old]: renumbered(states[old]) for old in order},
        "start_states": {k: new_id[v] for k, v in sorted(table["start_states"].items())},
        "end_states": {k: new_id[v] for k, v in sorted(table["end_states"].items())},
    }


def _built(text: str) -> Any:
    import lark

    return lark.Lark(text, **_OPTIONS)


def _memo_types() -> list[type]:
    from lark.grammar import Rule
    from lark.lexer import TerminalDef

    return [TerminalDef, Rule]
