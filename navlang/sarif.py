"""SARIF 2.1.0 for GitHub code scanning (DECISIONS Round 2: SARIF locations).

- Artifact URIs are relative to the repository root (the nearest folder upward from the
  current one holding `.git`, else the current folder), percent-encoded as RFC 3986
  `uri-reference`s, with `uriBaseId: "%SRCROOT%"` and the root in `originalUriBaseIds`, so a
  result lands on the right file whatever folder the command ran in. A file outside the root
  gets an absolute `file:` URI.
- A problem that names no file (a usage error, no world found) is a notification of the run's
  invocation, not a result: code scanning refuses a result without a location.
- Columns are code points (`columnKind: unicodeCodePoints`); `endColumn` is exclusive, as
  SARIF defines it.
- Each rule carries its `docs/errors.md` entry (short and full description, help, an anchor
  into that page) and its default level.
- `partialFingerprints["navlang/v1"]` is a hash of the code, the file and the text the
  diagnostic points at (its message when there is no source), then `:N` for the N-th result
  with that hash: inserting or removing lines elsewhere leaves it unchanged, so code scanning
  keeps an alert open across unrelated edits instead of closing and reopening it.

Standard library only, like the other renderers: the front end stays light.
"""

from __future__ import annotations

import hashlib
import json
import os
import unicodedata
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol
from urllib.parse import quote

from navlang.diagnostics import CodeDoc, Diagnostic, Label, Severity
from navlang.report import utf8_text
from navlang.source import SourceFile

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
ROOT_ID = "%SRCROOT%"
FINGERPRINT = "navlang/v1"
# Where the project and its diagnostic reference live: `informationUri` and every rule's
# `helpUri` (an anchor into the page generated from the code registries).
HOMEPAGE = "https://github.com/navlang/navlang"
ERRORS_PAGE = f"{HOMEPAGE}/blob/main/docs/errors.md"


class Texts(Protocol):
    """Source text by file name (`navlang.report.Sources`, or a plain dict)."""

    def get(self, name: str, /) -> SourceFile | None: ...


@dataclass(frozen=True)
class Tool:
    """What SARIF says about navlang itself, and the repository root URIs are relative to."""

    version: str
    root: Path
    rules: Mapping[str, CodeDoc]


def repository_root(start: Path) -> Path:
    """The nearest folder from `start` upward holding `.git` (a folder, or a file in a
    worktree or submodule), else `start`."""
    start = Path(os.path.abspath(start))
    for folder in (start, *start.parents):
        if (folder / ".git").exists():
            return folder
    return start


def github_anchor(heading: str) -> str:
    """The fragment GitHub gives a Markdown heading: lower case, punctuation other than `-`
    and `_` dropped, spaces turned into `-`."""
    kept = (
        c
        for c in heading.lower()
        if c.isalnum() or c in " -_" or unicodedata.category(c) in ("Mn", "Mc", "Me", "Pc")
    )
    return "".join(kept).replace(" ", "-")


def rule_uri(code: str, doc: CodeDoc) -> str:
    """The `docs/errors.md` entry of `code` (its heading is `### CODE: title`)."""
    return f"{ERRORS_PAGE}#{quote(github_anchor(f'{code}: {doc.title}'))}"


def artifact_location(file: str, root: Path) -> dict[str, object]:
    """`file` (as a diagnostic names it: relative to the current folder, or absolute)."""
    absolute = Path(os.path.abspath(file))
    try:
        inside = absolute.relative_to(root)
    except ValueError:
        return {"uri": absolute.as_uri()}
    # The file system's bytes, not the str: a name that is not UTF-8 holds surrogate escapes,
    # which have no UTF-8 encoding, and its bytes are what names the file.
    return {"uri": quote(os.fsencode(inside.as_posix()), safe="/"), "uriBaseId": ROOT_ID}


def _location(label: Label, root: Path) -> dict[str, object]:
    s = label.span
    location: dict[str, object] = {
        "physicalLocation": {
            "artifactLocation": artifact_location(s.file, root),
            "region": {
                "startLine": s.line,
                "startColumn": s.column,
                "endLine": s.end_line,
                "endColumn": max(s.end_column, 1),
            },
        }
    }
    if label.message:
        location["message"] = {"text": label.message}
    return location


def _rule(code: str, doc: CodeDoc | None) -> dict[str, object]:
    level = "error" if code.startswith("E") else "warning"
    if doc is None:  # every emitted code is registered (a test checks); stay valid anyway
        return {"id": code, "defaultConfiguration": {"level": level}}
    example = doc.example.strip("\n")
    help_text = doc.explanation.strip() + (f"\n\nExample:\n{example}" if example else "")
    help_markdown = doc.explanation.strip() + (
        f"\n\nExample:\n\n```\n{example}\n```" if example else ""
    )
    return {
        "id": code,
        "shortDescription": {"text": doc.title},
        "fullDescription": {"text": doc.explanation.strip()},
        "help": {"text": help_text, "markdown": help_markdown},
        "helpUri": rule_uri(code, doc),
        "defaultConfiguration": {"level": level},
    }


def _pointed_text(d: Diagnostic, sources: Texts) -> str:
    """What the diagnostic points at, as written (without its position), for fingerprints."""
    if d.primary is None:
        return d.message
    span = d.primary.span
    source = sources.get(span.file)
    text = source.line_text(span.line) if source is not None else ""
    if not text:
        return d.message
    end = span.end_column if span.end_line == span.line else len(text) + 1
    return text[span.column - 1 : end - 1].strip() or text.strip()


def _fingerprints(diagnostics: Sequence[Diagnostic], sources: Texts, root: Path) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for d in diagnostics:
        where = str(artifact_location(d.path, root)["uri"]) if d.path else ""
        key = "\0".join((d.code, where, " ".join(_pointed_text(d, sources).split())))
        # A message may name a file whose name is not UTF-8 (surrogate escapes in the str).
        digest = hashlib.sha256(key.encode("utf-8", "surrogatepass")).hexdigest()[:32]
        out.append(f"{digest}:{seen.get(digest, 0)}")
        seen[digest] = seen.get(digest, 0) + 1
    return out


def render_sarif(diagnostics: Sequence[Diagnostic], tool: Tool, sources: Texts) -> str:
    """One SARIF log with one run. `sources` maps file names to their text (None for files
    whose text is not shown)."""
    root = tool.root
    # Code scanning refuses a result without a location ("expected at least one location"),
    # so a problem with no file (a usage error, no world found) is a notification of the run.
    unplaced = [d for d in diagnostics if not d.primary and not d.file]
    placed = [d for d in diagnostics if d.primary or d.file]
    rule_ids = sorted({d.code for d in placed})
    results = []
    for d, fingerprint in zip(placed, _fingerprints(placed, sources, root), strict=True):
        result: dict[str, object] = {
            "ruleId": d.code,
            "ruleIndex": rule_ids.index(d.code),
            "level": _level(d),
            "message": {"text": d.plain_text()},
        }
        if d.primary:
            result["locations"] = [_location(d.primary, root)]
        elif d.file:
            result["locations"] = [
                {"physicalLocation": {"artifactLocation": artifact_location(d.file, root)}}
            ]
        if d.secondary:
            result["relatedLocations"] = [
                {"id": i, **_location(label, root)} for i, label in enumerate(d.secondary)
            ]
        result["partialFingerprints"] = {FINGERPRINT: fingerprint}
        results.append(result)
    run: dict[str, object] = {
        "tool": {
            "driver": {
                "name": "navlang",
                "version": tool.version,
                "semanticVersion": tool.version,
                "informationUri": HOMEPAGE,
                "rules": [_rule(code, tool.rules.get(code)) for code in rule_ids],
            }
        },
        "originalUriBaseIds": {
            ROOT_ID: {
                "uri": root.as_uri() + ("" if root.as_uri().endswith("/") else "/"),
                "description": {"text": "the repository root"},
            }
        },
        "columnKind": "unicodeCodePoints",
        "results": results,
    }
    if unplaced:
        run["invocations"] = [_invocation(unplaced)]
    log = {
        "$schema": SCHEMA,
        "version": "2.1.0",
        "runs": [run],
    }
    # The artifact URIs name such a file exactly; its messages show U+FFFD.
    return utf8_text(json.dumps(log, indent=2, ensure_ascii=False) + "\n")


def _level(d: Diagnostic) -> str:
    return "note" if d.severity is Severity.NOTE else d.severity.value


def _invocation(unplaced: Sequence[Diagnostic]) -> dict[str, object]:
    """The run's invocation: it did not succeed when one of its placeless problems is an error
    (SARIF: finding problems in the inputs is success, being unable to look is not)."""
    return {
        "executionSuccessful": not any(d.severity is Severity.ERROR for d in unplaced),
        "toolExecutionNotifications": [
            {
                "descriptor": {"id": d.code},
                "level": _level(d),
                "message": {"text": d.plain_text()},
            }
            for d in unplaced
        ],
    }
