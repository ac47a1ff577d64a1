"""`navlang lsp`: the language server over stdio, a thin face over the workspace engine.

Every handler runs through `guarded`: an internal error in one request is logged to the client
(`window/logMessage`) and answered with nothing, and the server keeps running.
"""

from __future__ import annotations

import functools
import os
import sys
from collections.abc import Callable, Generator, Sequence
from concurrent.futures import Future
from functools import partial
from pathlib import Path
from typing import Any, BinaryIO, TextIO, TypeVar, cast

from lsprotocol import types
from pygls.capabilities import get_capability
from pygls.exceptions import JsonRpcException
from pygls.lsp.server import LanguageServer
from pygls.protocol import LanguageServerProtocol
from pygls.protocol.language_server import lsp_method
from pygls.workspace import TextDocument
from pygls.workspace import Workspace as PyglsWorkspace

from navlang import __version__
from navlang.lsp import completion, edits, hover, navigation, outline
from navlang.lsp.checker import Checker
from navlang.lsp.context import Context
from navlang.lsp.positions import lsp_lines
from navlang.workspace.engine import BUDGET, Workspace

PROGRAM_SUFFIX = ".nav"
# Files whose change on disk may change a program's diagnostics (watched on the client).
WATCHED = (
    "**/world.toml",
    "**/*.yaml",
    "**/*.yml",
    "**/*.g2o",
    "**/*.json",
    "**/*.txt",
    "**/*.pgm",
)
# Landmark files the client is asked to send as the editor has them, so a rename edits their
# unsaved text. Asked for by the server, not put in the client's document selector: a client
# offers every feature (formatting, completion, ...) for the documents it selects.
LANDMARK_FILES = [types.TextDocumentFilterPattern(pattern="**/landmarks.yaml", scheme="file")]

Result = TypeVar("Result")


def guarded(
    context: Context, doing: str, default: Any = None
) -> Callable[[Callable[..., Result]], Callable[..., Result]]:
    def wrap(handler: Callable[..., Result]) -> Callable[..., Result]:
        # pygls passes only `params` to a handler whose one parameter is not the server.
        @functools.wraps(handler)
        def run(params: Any) -> Result:
            try:
                return handler(params)
            except JsonRpcException:
                raise  # a refusal meant for the client (a rename onto a taken name)
            except Exception as exc:
                context.log_error(doing, exc)
                return default

        return run

    return wrap


def build(
    world: Path | None = None, max_steps: int = BUDGET, max_waypoints: int = BUDGET
) -> LanguageServer:
    server = LanguageServer(
        "navlang",
        __version__,
        text_document_sync_kind=types.TextDocumentSyncKind.Incremental,
        protocol_cls=_Protocol,
    )
    context = Context(server, Workspace(world, max_steps=max_steps, max_waypoints=max_waypoints))
    checker = Checker(context)
    engine = context.engine

    def program(uri: str) -> Path | None:
        path = context.path(uri)
        return path if path is not None and path.suffix == PROGRAM_SUFFIX else None

    def sync(uri: str) -> None:
        path = program(uri)
        if path is None:
            return
        document = server.workspace.get_text_document(uri)
        engine.change(path, document.source, document.version or 0)
        checker.request(path)

    def recheck(paths: list[Path]) -> None:
        for path in sorted(engine.files_changed(paths)):
            checker.request(path)

    @server.feature(types.INITIALIZED)
    @guarded(context, "starting")
    def initialized(params: types.InitializedParams) -> None:
        capabilities = server.client_capabilities
        registrations = []
        if get_capability(
            capabilities, "workspace.did_change_watched_files.dynamic_registration", False
        ):
            watchers = [types.FileSystemWatcher(glob_pattern=g) for g in WATCHED]
            registrations.append(
                types.Registration(
                    id="navlang-world-files",
                    method=types.WORKSPACE_DID_CHANGE_WATCHED_FILES,
                    register_options=types.DidChangeWatchedFilesRegistrationOptions(watchers),
                )
            )
        if get_capability(
            capabilities, "text_document.synchronization.dynamic_registration", False
        ):
            registrations += _landmark_sync()
        if registrations:
            server.client_register_capability(types.RegistrationParams(registrations))

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    @guarded(context, "opening a document")
    def did_open(params: types.DidOpenTextDocumentParams) -> None:
        context.opened(params.text_document.uri)
        sync(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    @guarded(context, "taking an edit")
    def did_change(params: types.DidChangeTextDocumentParams) -> None:
        sync(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    @guarded(context, "closing a document")
    def did_close(params: types.DidCloseTextDocumentParams) -> None:
        path = program(params.text_document.uri)
        if path is not None:
            engine.close(path)
            checker.clear(path)
        context.closed(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    @guarded(context, "taking a save")
    def did_save(params: types.DidSaveTextDocumentParams) -> None:
        path = context.path(params.text_document.uri)
        if path is not None and path.suffix != PROGRAM_SUFFIX:
            recheck([path])  # a world file saved in the editor

    @server.feature(types.WORKSPACE_DID_CHANGE_WATCHED_FILES)
    @guarded(context, "taking changed files")
    def files_changed(params: types.DidChangeWatchedFilesParams) -> None:
        paths = [p for p in (context.path(c.uri) for c in params.changes) if p is not None]
        recheck(paths)

    # Each request: its method, options, what it is doing (for the log) and the empty answer.
    requests: list[tuple[str, Any, str, Any, Callable[[Context, Any], Any]]] = [
        (
            types.TEXT_DOCUMENT_COMPLETION,
            types.CompletionOptions(trigger_characters=['"', " "]),
            "completing",
            None,
            completion.complete,
        ),
        (types.TEXT_DOCUMENT_HOVER, None, "hovering", None, hover.hover),
        (types.TEXT_DOCUMENT_DEFINITION, None, "finding a definition", None, navigation.definition),
        (types.TEXT_DOCUMENT_REFERENCES, None, "finding references", [], navigation.references),
        (
            types.TEXT_DOCUMENT_PREPARE_RENAME,
            None,
            "preparing a rename",
            None,
            navigation.prepare_rename,
        ),
        (types.TEXT_DOCUMENT_RENAME, None, "renaming", None, navigation.rename),
        (types.TEXT_DOCUMENT_FORMATTING, None, "formatting", None, edits.format_document),
        (types.TEXT_DOCUMENT_RANGE_FORMATTING, None, "formatting", None, edits.format_document),
        (
            types.TEXT_DOCUMENT_CODE_ACTION,
            types.CodeActionOptions(code_action_kinds=[types.CodeActionKind.QuickFix]),
            "finding quick fixes",
            [],
            edits.code_actions,
        ),
        (types.TEXT_DOCUMENT_DOCUMENT_SYMBOL, None, "making the outline", [], outline.symbols),
        (types.TEXT_DOCUMENT_INLAY_HINT, None, "making inlay hints", [], outline.inlay_hints),
    ]
    for method, options, doing, empty, answer in requests:
        server.feature(method, options)(guarded(context, doing, empty)(partial(answer, context)))

    return server


class _Protocol(LanguageServerProtocol):
    """pygls 2.1.1 with two repairs.

    It keeps the future of every notification its built-in handlers run (`didOpen`,
    `didChange`, ...) in `_request_futures` under a fresh id that no response ever pops: about
    1.3 kB a keystroke, without end. A notification's future is done when
    `_check_handler_result` is called; its entry goes with it (the others are the few requests
    in flight, so the scan is short).

    Its documents split their text into lines with `str.splitlines`, which also ends a line at
    U+2028, U+2029, U+0085, form feed, vertical tab and U+001C-U+001E; LSP ends lines only at
    CR LF, CR and LF. An incremental change below such a character (a form feed between
    statements, a U+2028 in a comment) was applied a line too high, and the server's text was
    no longer the editor's. The workspace made at `initialize` makes `_Document`s instead."""

    def _check_handler_result(self, future: Future[Any]) -> None:
        for key, pending in list(self._request_futures.items()):
            if pending is future:
                self._request_futures.pop(key, None)
        super()._check_handler_result(future)

    @lsp_method(types.INITIALIZE)
    def lsp_initialize(
        self, params: types.InitializeParams
    ) -> Generator[Any, Any, types.InitializeResult]:
        answer = yield from super().lsp_initialize(params)
        self.workspace.__class__ = _Workspace  # made by pygls, which has no hook for its class
        return answer


class _Document(TextDocument):
    """A pygls document whose lines are LSP's (`navlang.lsp.positions.lsp_lines`)."""

    @property
    def lines(self) -> Sequence[str]:
        return tuple(lsp_lines(self.source))


class _Workspace(PyglsWorkspace):
    """pygls's workspace, holding `_Document`s."""

    def _create_text_document(
        self,
        doc_uri: str,
        source: str | None = None,
        version: int | None = None,
        language_id: str | None = None,
    ) -> TextDocument:
        return _Document(
            doc_uri,
            source=source,
            version=version,
            language_id=language_id,
            sync_kind=self._sync_kind,
            position_codec=self.position_codec,
        )


def _landmark_sync() -> list[types.Registration]:
    """Open, change (incremental, as for programs), save and close of `LANDMARK_FILES`."""
    documents = types.TextDocumentRegistrationOptions(document_selector=LANDMARK_FILES)
    changes = types.TextDocumentChangeRegistrationOptions(
        sync_kind=types.TextDocumentSyncKind.Incremental, document_selector=LANDMARK_FILES
    )
    saves = types.TextDocumentSaveRegistrationOptions(document_selector=LANDMARK_FILES)
    return [
        types.Registration("navlang-landmarks-open", types.TEXT_DOCUMENT_DID_OPEN, documents),
        types.Registration("navlang-landmarks-change", types.TEXT_DOCUMENT_DID_CHANGE, changes),
        types.Registration("navlang-landmarks-save", types.TEXT_DOCUMENT_DID_SAVE, saves),
        types.Registration("navlang-landmarks-close", types.TEXT_DOCUMENT_DID_CLOSE, documents),
    ]


def serve(world: Path | None, max_steps: int, max_waypoints: int) -> None:
    """Run over stdin/stdout until the client says exit."""
    server = build(world, max_steps, max_waypoints)
    # Copies of the descriptors: pygls closes its streams at exit, and the command line still
    # flushes its own stdout after the command returns.
    with (
        os.fdopen(os.dup(sys.stdin.fileno()), "rb") as stdin,
        os.fdopen(os.dup(_stdout().fileno()), "wb") as stdout,
    ):
        server.start_io(cast(BinaryIO, stdin), cast(BinaryIO, stdout))


def _stdout() -> TextIO:
    """The process's real stdout (the command line wraps `sys.stdout`)."""
    return sys.__stdout__ or sys.stdout
