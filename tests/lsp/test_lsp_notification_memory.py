"""pygls 2.1.1 keeps every notification's future that its built-in (generator) handlers run,
under a fresh id no response pops: the server grew by about 1.3 kB a keystroke, without end
(`benchmarks/bench_lsp.py`'s memory row). navlang's protocol drops the entry when the
notification is done."""

from __future__ import annotations

from collections.abc import Generator
from typing import Any

from pygls.protocol import LanguageServerProtocol

from navlang.lsp.server import build


def _notification() -> Generator[Any, Any, None]:
    # Built-in handlers are generators that yield to the user's handler; this one has none.
    return
    yield


def _run(protocol: LanguageServerProtocol) -> dict[Any, Any]:
    for index in range(50):
        protocol._execute_handler(
            msg_id=f"notification-{index}",
            handler=_notification,
            callback=protocol._check_handler_result,
        )
    return protocol._request_futures


def test_a_done_notification_leaves_nothing_behind() -> None:
    server = build()
    assert _run(server.protocol) == {}


def test_plain_pygls_would_keep_them() -> None:
    # The bug the server works around: if pygls fixes it, this fails and the workaround can go.
    server = build()
    plain = LanguageServerProtocol(server, server.protocol._converter)
    assert len(_run(plain)) == 50
