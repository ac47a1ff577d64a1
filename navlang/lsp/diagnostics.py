"""navlang diagnostics as LSP diagnostics: code with a link to its entry in docs/errors.md,
severity, the range in the negotiated encoding, the message with its label, notes and help, and
the secondary labels (often in the landmark file) as related information."""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from pathlib import Path

from lsprotocol import types
from pygls.uris import from_fs_path

from navlang.diagnostics import Diagnostic, Severity
from navlang.files import read_regular
from navlang.lsp.positions import span_range
from navlang.report import SNIPPET_LIMIT
from navlang.source import SourceFile, Span

SEVERITIES = {
    Severity.ERROR: types.DiagnosticSeverity.Error,
    Severity.WARNING: types.DiagnosticSeverity.Warning,
    Severity.NOTE: types.DiagnosticSeverity.Information,
}
# docs/errors.md of the checkout navlang runs from (an installed wheel has none: no link then).
ERRORS_MD = Path(__file__).resolve().parents[2] / "docs" / "errors.md"

Texts = Callable[[str], SourceFile | None]


@functools.cache
def code_href(code: str) -> str | None:
    """`file:///…/docs/errors.md#e201-unknown-landmark`: the heading's anchor as Markdown
    renderers make it (lower case, punctuation dropped, spaces to hyphens)."""
    from navlang.codes import all_codes

    found = all_codes().get(code)
    if found is None or not ERRORS_MD.is_file():
        return None
    heading = f"{code}: {found[1].title}".lower()
    anchor = re.sub(r"[^\w\- ]", "", heading).replace(" ", "-")
    return f"{from_fs_path(str(ERRORS_MD))}#{anchor}"


def file_texts() -> Texts:
    """Reads each file diagnostics point into once (the landmark file, `world.toml`), as
    navlang's readers read it: without a byte order mark, so the positions are those of an
    editor that opens it (editors take the BOM off too)."""

    @functools.cache
    def read(name: str) -> SourceFile | None:
        try:
            # Only a regular file under the snippet limit: a FIFO named there must not hang.
            data = read_regular(Path(name), SNIPPET_LIMIT)
            return SourceFile(name, data.decode("utf-8").removeprefix("\ufeff"))
        except (OSError, UnicodeDecodeError, ValueError):
            return None

    return read


def _location(
    span: Span, texts: Texts, encoding: str, uri: Callable[[str], str]
) -> types.Location | None:
    """Where a span is, in the text of its file (the open document's own, for its spans)."""
    source = texts(span.file)
    if source is None:
        return None
    return types.Location(uri(span.file), span_range(source, span, encoding))


def _file_uri(name: str) -> str:
    return from_fs_path(str(Path(name))) or name


def to_lsp(
    diagnostic: Diagnostic,
    program: SourceFile,
    texts: Texts,
    encoding: str,
    uri: Callable[[str], str] = _file_uri,
) -> types.Diagnostic:
    """One diagnostic of the document `program` (its text as the client has it). A problem in
    another file (a broken landmark file) sits on the document's first line and links to
    where it is. `uri` names a file as the client knows it."""
    primary = diagnostic.primary
    related: list[types.DiagnosticRelatedInformation] = []
    lines = [diagnostic.message]
    if primary is not None and primary.span.file == program.name:
        where = span_range(program, primary.span, encoding)
        if primary.message:
            lines[0] += f": {primary.message}"
    else:
        where = types.Range(types.Position(0, 0), types.Position(0, 0))
        if primary is not None:
            lines[0] += f" (in {primary.span.file}:{primary.span.at()})"
            there = _location(primary.span, texts, encoding, uri)
            if there is not None:
                related.append(types.DiagnosticRelatedInformation(there, primary.message or "here"))
        elif diagnostic.file is not None and diagnostic.file != program.name:
            lines[0] += f" (in {diagnostic.file})"
    for label in diagnostic.secondary:
        there = _location(label.span, texts, encoding, uri)
        if there is not None:
            related.append(types.DiagnosticRelatedInformation(there, label.message or "see here"))
    lines += [f"note: {note}" for note in diagnostic.notes]
    if diagnostic.help:
        lines.append(f"help: {diagnostic.help}")
    href = code_href(diagnostic.code)
    return types.Diagnostic(
        range=where,
        message="\n".join(lines),
        severity=SEVERITIES[diagnostic.severity],
        code=diagnostic.code,
        code_description=types.CodeDescription(href) if href else None,
        source="navlang",
        related_information=related or None,
    )
