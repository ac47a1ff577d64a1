"""An internal error in one request is logged to the client and the server keeps answering."""

from __future__ import annotations

import json

import pytest
from lsp_client import ROOT, diagnostics_for, open_document, uri
from lsprotocol import types
from pytest_lsp import LanguageClient

from navlang.lsp.context import Context
from navlang.lsp.server import guarded
from navlang.workspace.engine import Workspace


class Collected:
    """pygls's writer interface, keeping what the server sends."""

    def __init__(self) -> None:
        self.sent: list[bytes] = []

    def write(self, data: bytes) -> None:
        self.sent.append(data)

    def close(self) -> None:
        pass

    def messages(self) -> list[dict[str, object]]:
        out = []
        for chunk in self.sent:
            body = chunk.split(b"\r\n\r\n", 1)[-1]
            out.append(json.loads(body))
        return out


def test_an_error_in_a_handler_is_logged_and_answered_with_nothing() -> None:
    from pygls.lsp.server import LanguageServer

    server = LanguageServer("navlang-test", "0")
    sent = Collected()
    server.protocol.set_writer(sent)
    context = Context(server, Workspace())

    @guarded(context, "hovering", default=[])
    def broken(params: object) -> list[int]:
        return [1 // 0]

    assert broken(None) == []
    [message] = sent.messages()
    assert message["method"] == "window/logMessage"
    params = message["params"]
    assert isinstance(params, dict) and params["type"] == types.MessageType.Error.value
    text = str(params["message"])
    assert text.startswith("navlang: internal error while hovering: ZeroDivisionError")
    assert "Traceback" in text and "1 // 0" in text


@pytest.mark.asyncio
async def test_odd_requests_get_empty_answers_and_the_server_goes_on(
    client: LanguageClient,
) -> None:
    program = ROOT / "programs" / "office" / "mcs1.nav"
    never_opened = types.TextDocumentIdentifier("file:///no/such/program.nav")
    far = types.Position(10**6, 10**6)
    assert await client.text_document_hover_async(types.HoverParams(never_opened, far)) is None
    references = await client.text_document_references_async(
        types.ReferenceParams(
            context=types.ReferenceContext(include_declaration=True),
            text_document=types.TextDocumentIdentifier("untitled:Untitled-1"),
            position=far,
        )
    )
    assert not references
    open_document(client, program, "start at door\n\0 go to exit\n")
    found = await diagnostics_for(client, program, 1)
    assert [d.code for d in found] == ["E011"]
    hover = await client.text_document_hover_async(
        types.HoverParams(types.TextDocumentIdentifier(uri(program)), far)
    )
    assert hover is None
    assert client.log_messages == []  # nothing above was an internal error
