"""What every feature of the language server needs: the engine, URIs as paths, the negotiated
position encoding and the texts diagnostics point into."""

from __future__ import annotations

from pathlib import Path

from lsprotocol import types
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path

from navlang.lsp.diagnostics import Texts, file_texts
from navlang.source import SourceFile
from navlang.workspace.engine import Analysis, Workspace


class Context:
    def __init__(self, server: LanguageServer, engine: Workspace) -> None:
        self.server = server
        self.engine = engine
        # The URI the client opened each document as, by the file it is: through a symlinked
        # folder (macOS's `/tmp` is `/private/tmp`) it names a file the engine knows by its
        # real path, and only its own URI reaches the document it shows.
        self._uris: dict[Path, str] = {}

    def log_error(self, doing: str, exc: BaseException) -> None:
        """An internal error, told to the client's log; the server goes on."""
        import traceback

        trace = "".join(traceback.format_exception(exc)).rstrip()
        self.server.window_log_message(
            types.LogMessageParams(
                type=types.MessageType.Error,
                message=f"navlang: internal error while {doing}: {exc!r}\n{trace}",
            )
        )

    @property
    def encoding(self) -> str:
        chosen = self.server.workspace.position_encoding
        return str(chosen) if chosen else types.PositionEncodingKind.Utf16

    @staticmethod
    def path(uri: str) -> Path | None:
        """The file a `file:` URI names (None for other schemes)."""
        if not uri.startswith("file:"):
            return None
        found = to_fs_path(uri)
        return Path(found).resolve() if found else None

    def uri(self, path: Path | str) -> str:
        """The URI the client knows a file by: the one it opened the document as, else the
        file's own."""
        found = self._uris.get(Path(path))
        if found is None and self._uris:
            found = self._uris.get(Path(path).resolve())
        return found or from_fs_path(str(path)) or str(path)

    def opened(self, uri: str) -> None:
        """The client opened (or changed) the document `uri`."""
        path = self.path(uri)
        if path is not None:
            self._uris[path] = uri

    def closed(self, uri: str) -> None:
        path = self.path(uri)
        if path is not None and self._uris.get(path) == uri:
            del self._uris[path]

    def analysis(self, uri: str) -> Analysis | None:
        path = self.path(uri)
        return self.engine.analyse(path) if path is not None else None

    def source(self, uri: str) -> SourceFile | None:
        """The open document's text as the client has it (a byte order mark included), as the
        project's `SourceFile` named by its path: the text LSP positions are in
        (`navlang.lsp.positions` converts them to the spans of the analysis, which reads the
        text without its BOM)."""
        path = self.path(uri)
        document = self.engine.document(path) if path is not None else None
        return SourceFile(str(document.path), document.text) if document else None

    def editor_text(self, path: Path) -> tuple[str, int | None] | None:
        """The text and version of any file open in the editor (a program or a world file the
        client syncs), as pygls keeps it; None when the file is not open."""
        from urllib.parse import unquote

        document = self.server.workspace.text_documents.get(unquote(self.uri(path)))
        return (document.source, document.version) if document is not None else None

    def texts(self) -> Texts:
        """Open documents as the editor has them, other files from disk as navlang reads them
        (without a byte order mark, as editors show them)."""
        on_disk = file_texts()
        documents = {str(d.path): d.text for d in self.engine.documents()}

        def read(name: str) -> SourceFile | None:
            if name in documents:
                return SourceFile(name, documents[name])
            return on_disk(name)

        return read
