"""The test client: pytest-lsp's, started on `navlang lsp` from this checkout, keeping every
`publishDiagnostics` it receives (pytest-lsp keeps only the last per document), every
registration the server asks for, and the server's capabilities. Like VS Code's client it
prepares renames and takes registrations of document notifications."""

from __future__ import annotations

import asyncio
import os
import sys
from pathlib import Path

from lsprotocol import types
from pygls.protocol import default_converter
from pygls.uris import from_fs_path
from pytest_lsp import ClientServerConfig, LanguageClient
from pytest_lsp.client import DEFAULT_CLIENT_FEATURES, register_lsp_features

ROOT = Path(__file__).resolve().parents[2]
SERVER = [sys.executable, "-c", "import sys; from navlang.cli import main; sys.exit(main(['lsp']))"]


def _client() -> LanguageClient:
    client = LanguageClient(converter_factory=default_converter)
    client.published = []  # type: ignore[attr-defined]
    client.registrations = []  # type: ignore[attr-defined]

    def published(client: LanguageClient, params: types.PublishDiagnosticsParams) -> None:
        client.diagnostics[params.uri] = params.diagnostics
        client.published.append(params)  # type: ignore[attr-defined]

    def registered(client: LanguageClient, params: types.RegistrationParams) -> None:
        client.registrations += params.registrations  # type: ignore[attr-defined]

    register_lsp_features(
        client,
        {
            **DEFAULT_CLIENT_FEATURES,
            types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS: published,
            types.CLIENT_REGISTER_CAPABILITY: registered,
        },
    )
    return client


CONFIG = ClientServerConfig(
    server_command=SERVER,
    client_factory=_client,
    server_env={**os.environ, "PYTHONPATH": str(ROOT), "NAVLANG_CACHE_DIR": ""},
)


def uri(path: Path) -> str:
    return from_fs_path(str(path)) or ""


async def initialise(client: LanguageClient) -> None:
    result = await client.initialize_session(
        types.InitializeParams(
            capabilities=types.ClientCapabilities(
                general=types.GeneralClientCapabilities(
                    position_encodings=[types.PositionEncodingKind.Utf16]
                ),
                text_document=types.TextDocumentClientCapabilities(
                    synchronization=types.TextDocumentSyncClientCapabilities(
                        dynamic_registration=True
                    ),
                    completion=types.CompletionClientCapabilities(
                        completion_item=types.ClientCompletionItemOptions(snippet_support=True)
                    ),
                    rename=types.RenameClientCapabilities(prepare_support=True),
                ),
            ),
            root_uri=uri(ROOT),
        )
    )
    client.server_capabilities = result.capabilities  # type: ignore[attr-defined]


async def diagnostics_for(
    client: LanguageClient, path: Path, version: int, *, after: int = 0, timeout: float = 30.0
) -> list[types.Diagnostic]:
    """The diagnostics published for `version` of the document, among the notifications after
    the first `after` (waits for them)."""
    wanted = uri(path)

    async def arrived() -> list[types.Diagnostic]:
        while True:
            for params in reversed(client.published[after:]):  # type: ignore[attr-defined]
                if params.uri == wanted and params.version == version:
                    return list(params.diagnostics)
            await asyncio.sleep(0.01)

    return await asyncio.wait_for(arrived(), timeout)


def open_document(client: LanguageClient, path: Path, text: str, version: int = 1) -> None:
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            types.TextDocumentItem(uri=uri(path), language_id="navlang", version=version, text=text)
        )
    )


def replace_text(client: LanguageClient, path: Path, text: str, version: int) -> None:
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri(path), version=version),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=text)],
        )
    )


async def quick_fixes(
    client: LanguageClient, path: Path, diagnostic: types.Diagnostic
) -> list[types.CodeAction]:
    """The code actions the server offers for one of its diagnostics."""
    actions = await client.text_document_code_action_async(
        types.CodeActionParams(
            text_document=types.TextDocumentIdentifier(uri(path)),
            range=diagnostic.range,
            context=types.CodeActionContext(diagnostics=[diagnostic]),
        )
    )
    assert actions is not None
    return [a for a in actions if isinstance(a, types.CodeAction)]


async def rename(
    client: LanguageClient, path: Path, where: types.Position, new_name: str
) -> types.WorkspaceEdit | None:
    """The server's answer to renaming what is at `where` (raises when it refuses)."""
    return await client.text_document_rename_async(
        types.RenameParams(
            text_document=types.TextDocumentIdentifier(uri(path)),
            position=where,
            new_name=new_name,
        )
    )
