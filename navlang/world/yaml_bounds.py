"""The one YAML reader of every world file (landmarks, rig, map YAML), with bounds.

YAML anchors and aliases let a few hundred bytes stand for billions of nodes ("billion
laughs"); every walk over such a tree, and every message quoting a value from it, would pay
for them. So aliases may stand for at most `MAX_ALIAS_NODES` nodes in all (each node counted
once per alias that reaches it, computed once per node while composing), an alias may not
point into the node it sits in (that would be a cycle), nesting stops at `MAX_DEPTH`, and an
integer longer than Python's 4300-digit limit is a YAML error at its position, not a crash,
as is a merge key (`<<`), whose keys have no place in the file to point at.
Each breach is a `MarkedYAMLError`. `yaml_problem` turns any error of these readers into what
is wrong and where, so every reader reports it with file and line, including a character YAML
refuses (a control character), which ruamel gives as an offset rather than a mark.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.composer import Composer, ComposerError
from ruamel.yaml.constructor import ConstructorError, RoundTripConstructor
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.events import AliasEvent
from ruamel.yaml.nodes import MappingNode, SequenceNode
from ruamel.yaml.reader import ReaderError
from ruamel.yaml.scanner import RoundTripScanner, ScannerError

from navlang.textlimits import MAX_DEPTH, MAX_DIGITS

MERGE = "tag:yaml.org,2002:merge"
# Far beyond a real file's use of aliases (a shared camera model, a default entry).
MAX_ALIAS_NODES = 100_000


class BoundedComposer(Composer):
    """ruamel's composer, counting what aliases expand to."""

    def __init__(self, loader: Any = None) -> None:
        super().__init__(loader)
        # id(node) -> nodes it stands for, aliases expanded; set once the node is complete.
        self._weights: dict[int, int] = {}
        self._expanded = 0

    def compose_document(self) -> Any:
        self._weights = {}
        self._expanded = 0
        return super().compose_document()

    def compose_node(self, parent: Any, index: Any) -> Any:
        alias = self.parser.peek_event() if self.parser.check_event(AliasEvent) else None
        if alias is None and self.depth >= MAX_DEPTH:
            raise ComposerError(
                None,
                None,
                f"values are nested more than {MAX_DEPTH} levels deep",
                self.parser.peek_event().start_mark,
            )
        node = super().compose_node(parent, index)
        if alias is not None:
            weight = self._weights.get(id(node))
            if weight is None:
                raise ComposerError(
                    None, None, f"alias *{alias.anchor} is inside its own anchor", alias.start_mark
                )
            self._expanded += weight
            if self._expanded > MAX_ALIAS_NODES:
                raise ComposerError(
                    None,
                    None,
                    f"aliases expand to more than {MAX_ALIAS_NODES} values",
                    alias.start_mark,
                )
            return node
        self._weights[id(node)] = 1 + sum(self._weights[id(child)] for child in _children(node))
        if isinstance(node, MappingNode):
            for key, _ in node.value:
                if key.tag == MERGE:
                    # Merged keys have no place in the file of their own, so no message or
                    # edit could point at them, and an edit would not know where to write.
                    raise ComposerError(
                        None,
                        None,
                        "a merge key (`<<`) is not read here: write the keys out in the entry",
                        key.start_mark,
                    )
        return node


def _children(node: Any) -> list[Any]:
    if isinstance(node, MappingNode):
        return [part for pair in node.value for part in pair]
    if isinstance(node, SequenceNode):
        return list(node.value)
    return []


class BoundedScanner(RoundTripScanner):
    """ruamel's scanner, stopping at the MAX_DEPTH-th open `[` or `{`: past a few thousand
    of them its simple-key bookkeeping takes seconds, before the composer sees any node."""

    def fetch_flow_collection_start(self, TokenClass: Any, to_push: str) -> None:
        if len(self.flow_context) >= MAX_DEPTH:
            raise ScannerError(
                None,
                None,
                f"values are nested more than {MAX_DEPTH} levels deep",
                self.reader.get_mark(),
            )
        super().fetch_flow_collection_start(TokenClass, to_push)


class BoundedConstructor(RoundTripConstructor):
    def construct_yaml_int(self, node: Any) -> Any:
        if sum(char.isdigit() for char in str(node.value)) > MAX_DIGITS:
            raise ConstructorError(
                None, None, f"a number with more than {MAX_DIGITS} digits", node.start_mark
            )
        return super().construct_yaml_int(node)


BoundedConstructor.add_constructor("tag:yaml.org,2002:int", BoundedConstructor.construct_yaml_int)


def bounded_yaml(*, preserve_quotes: bool = True) -> YAML:
    """A round-trip YAML reader (comments and key order kept) with the bounds above."""
    yaml = YAML(typ="rt")
    yaml.Scanner = BoundedScanner
    yaml.Composer = BoundedComposer
    yaml.Constructor = BoundedConstructor
    yaml.preserve_quotes = preserve_quotes
    return yaml


@dataclass(frozen=True)
class YamlProblem:
    """Why a YAML text cannot be read: what is wrong, and where (0-based line and column),
    when the error says."""

    problem: str
    line: int | None = None
    column: int = 0


def yaml_problem(exc: YAMLError, text: str) -> YamlProblem:
    """What `exc`, raised reading `text`, says is wrong and where."""
    if isinstance(exc, MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        problem = (exc.problem or exc.context or "cannot parse").strip()
        return YamlProblem(problem, mark.line, mark.column) if mark else YamlProblem(problem)
    if isinstance(exc, ReaderError) and isinstance(exc.character, int):
        # A string reader's position is the character's offset in the text.
        before = text[: max(0, min(exc.position, len(text)))]
        line = before.count("\n")
        column = len(before) - (before.rfind("\n") + 1)
        return YamlProblem(f"character U+{exc.character:04X} is not allowed in YAML", line, column)
    return YamlProblem(str(exc).strip() or type(exc).__name__)
