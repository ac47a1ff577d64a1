"""The Host and path rules on their own, for the binds the API tests do not make (IPv6,
every interface)."""

from __future__ import annotations

import socket
import threading
from pathlib import Path

import pytest

from navlang.studio.security import host_allowed, inside, is_loopback, new_token, token_matches
from navlang.studio.server import make_server, url
from tests.studio.studio_fixtures import Client


@pytest.mark.parametrize(
    ("header", "bound", "ok"),
    [
        ("127.0.0.1:8000", "127.0.0.1", True),
        ("localhost:8000", "127.0.0.1", True),
        ("127.0.0.1:8001", "127.0.0.1", False),
        ("127.0.0.1", "127.0.0.1", False),
        ("evil.example:8000", "127.0.0.1", False),
        ("[::1]:8000", "::1", True),
        ("localhost:8000", "::1", True),
        ("[::1]:8000", "127.0.0.1", False),
        ("192.168.1.5:8000", "0.0.0.0", True),
        ("evil.example:8000", "0.0.0.0", False),
        ("localhost:8000", "0.0.0.0", False),
        ("192.168.1.5:8000", "192.168.1.5", True),
        ("10.0.0.1:8000", "192.168.1.5", False),
        ("", "127.0.0.1", False),
        (None, "127.0.0.1", False),
    ],
)
def test_host_header(header: str | None, bound: str, ok: bool) -> None:
    assert host_allowed(header, bound, 8000) is ok


def test_loopback_and_tokens() -> None:
    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("localhost")
    assert not is_loopback("0.0.0.0") and not is_loopback("example.org")
    token = new_token()
    assert len(token) >= 43 and token != new_token()
    assert token_matches(token, token) and not token_matches(token[:-1], token)
    assert not token_matches(None, token)


def test_inside(tmp_path: Path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "p.nav").write_text("", encoding="utf-8")
    assert inside(tmp_path, "a/p.nav") == (tmp_path / "a" / "p.nav").resolve()
    assert inside(tmp_path, "new.nav") == (tmp_path / "new.nav").resolve()
    for bad in ("", "../x.nav", "a/../../x.nav", "/etc/passwd", "a\\p.nav", "a//p.nav", "a\x00"):
        assert inside(tmp_path, bad) is None, bad


def _has_ipv6_loopback() -> bool:
    if not socket.has_ipv6:
        return False
    try:
        with socket.socket(socket.AF_INET6, socket.SOCK_STREAM) as probe:
            probe.bind(("::1", 0))
    except OSError:
        return False
    return True


@pytest.mark.skipif(not _has_ipv6_loopback(), reason="this machine has no IPv6 loopback")
def test_a_server_on_the_ipv6_loopback_answers(world: Path) -> None:
    server = make_server(world / "world.toml", "mcs1.nav", host="::1")
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        assert url(server).startswith(f"http://[::1]:{server.bound_port}/?token=")
        client = Client(server)
        status, body = client.json("GET", "/api/session", host=f"[::1]:{server.bound_port}")
        assert status == 200 and body["program"] == "mcs1.nav"
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=10)
