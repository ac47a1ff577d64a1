"""What an audit of the studio's server found, as a hostile client would try it: requests that
race each other, bodies Python's JSON reader cannot hold, requests that never finish, headers
that name two hosts, cross-site posts, and a `.nav` link to a world file."""

from __future__ import annotations

import hashlib
import socket
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from navlang.studio.app import Studio
from tests.studio.studio_fixtures import Client

# --- requests that race -----------------------------------------------------------------------


def _together(count: int, call: Callable[[int], Any]) -> list[Any]:
    """`call(i)` in `count` threads started at once; their results in order."""
    start = threading.Barrier(count)
    results: list[Any] = [None] * count

    def run(i: int) -> None:
        start.wait()
        results[i] = call(i)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(count)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=60)
    return results


def test_concurrent_saves_from_one_base_write_once(
    client: Client, world: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Two tabs that opened the same file both press Save: one wins, the other gets the 409 a
    change on disk gets, instead of both writing (the second silently losing the first)."""
    import navlang.studio.app as app

    write = app.write_atomic

    def slow_write(*args: Any, **kwargs: Any) -> Any:
        time.sleep(0.3)  # every request reads the file before any write lands
        return write(*args, **kwargs)

    monkeypatch.setattr(app, "write_atomic", slow_write)
    texts = [f"start at door\n# tab {i}\n" for i in range(4)]

    def save(i: int) -> int:
        body = {"path": "race.nav", "text": texts[i], "hash": None}
        return client.request("POST", "/api/save", body)[0]

    statuses = _together(4, save)
    assert sorted(statuses) == [200, 409, 409, 409], statuses
    assert (world / "race.nav").read_text(encoding="utf-8") == texts[statuses.index(200)]


def test_an_analysis_is_not_lost_to_another_programs_request(
    client: Client, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Two tabs on two programs (or a program switch while an analysis is under way): a
    request for one program must not close the other's document under it (that was a 500)."""
    router = client.server.router
    assert isinstance(router, Studio)
    engine = router.engine
    change = engine.change
    held = threading.Event()
    release = threading.Event()

    def paused_change(path: Path, text: str, version: int) -> Any:
        document = change(path, text, version)
        if path.name == "mcs1.nav":
            held.set()
            release.wait(10)  # the other program's request runs here
        return document

    monkeypatch.setattr(engine, "change", paused_change)
    replies: list[Any] = []
    body = {"path": "mcs1.nav", "text": "start at door\ngo to pillar\n", "version": 1}
    first = threading.Thread(
        target=lambda: replies.append(client.json("POST", "/api/analyse", body))
    )
    first.start()
    assert held.wait(10)
    other = {"path": "mcs2.nav", "text": "start at door\n", "version": 1}
    assert client.json("POST", "/api/analyse", other)[0] == 200
    release.set()
    first.join(timeout=30)
    [(status, reply)] = replies
    assert status == 200, reply
    assert reply["errors"] == 0 and reply["path"]["segments"][1]["to"] == 5


def test_two_programs_edited_in_turn_both_get_their_analyses(client: Client) -> None:
    for version in range(1, 4):
        for name in ("mcs1.nav", "mcs2.nav"):
            body = {"path": name, "text": "start at door\ngo to exit\n", "version": version}
            status, reply = client.json("POST", "/api/analyse", body)
            assert status == 200 and not reply["superseded"] and reply["path"], reply


# --- bodies that Python's reader cannot hold --------------------------------------------------


def test_an_integer_too_long_for_python_is_400(client: Client) -> None:
    raw = b'{"path": "mcs1.nav", "text": "", "version": 1' + b"0" * 5000 + b"}"
    status, reply = client.json("POST", "/api/analyse", raw=raw)
    assert status == 400 and "error" in reply, reply


@pytest.mark.parametrize(
    ("route", "raw"),
    [
        ("/api/analyse", b'{"path": "\\ud800.nav", "text": "", "version": 1}'),
        ("/api/save", b'{"path": "lone.nav", "text": "go to \\udfff", "hash": null}'),
        ("/api/landmarks/rename", b'{"name": "door", "new_name": "d\\ud800"}'),
    ],
)
def test_a_lone_surrogate_is_400_and_writes_nothing(
    client: Client, world: Path, route: str, raw: bytes
) -> None:
    before = (world / "landmarks.yaml").read_bytes()
    status, reply = client.json("POST", route, raw=raw)
    assert status == 400 and "error" in reply, reply
    assert not (world / "lone.nav").exists()
    assert (world / "landmarks.yaml").read_bytes() == before


def test_a_negative_content_length_is_400(client: Client) -> None:
    assert client.request("POST", "/api/analyse", raw=b"{}", length=-1)[0] == 400


# --- requests that never finish ---------------------------------------------------------------


def _answer_or_close(client: Client, data: bytes, wait: float = 10.0) -> bytes:
    """What the server sends before it closes the connection; fails if it is still open after
    `wait` seconds."""
    with socket.create_connection((client.server.bound_host, client.server.bound_port)) as s:
        s.sendall(data)
        s.settimeout(wait)
        reply = b""
        try:
            while chunk := s.recv(4096):
                reply += chunk
        except TimeoutError:
            pytest.fail(f"the server still holds the connection after {wait} s: {reply[:80]!r}")
    return reply


def test_a_body_that_never_comes_does_not_hold_a_thread_forever(client: Client) -> None:
    client.server.request_timeout = 0.5
    try:
        head = (
            f"POST /api/analyse HTTP/1.1\r\nHost: {client.host}\r\n"
            f"X-Navlang-Token: {client.token}\r\nContent-Type: application/json\r\n"
            "Content-Length: 100\r\n\r\n{}"
        )
        reply = _answer_or_close(client, head.encode())
        assert reply.startswith(b"HTTP/1.1 408"), reply[:80]
        # Headers that never end: the connection is closed too.
        _answer_or_close(client, f"GET /api/session HTTP/1.1\r\nHost: {client.host}\r\n".encode())
    finally:
        client.server.request_timeout = 60.0
    assert client.request("GET", "/api/session")[0] == 200


# --- headers ----------------------------------------------------------------------------------


def _raw(client: Client, lines: list[str]) -> bytes:
    request = "\r\n".join([*lines, "Connection: close", "", ""])
    return _answer_or_close(client, request.encode())


@pytest.mark.parametrize("order", ["good first", "bad first"])
def test_two_host_headers_are_refused(client: Client, order: str) -> None:
    hosts = [f"Host: {client.host}", "Host: evil.example"]
    if order == "bad first":
        hosts.reverse()
    reply = _raw(client, ["GET /api/session HTTP/1.1", *hosts, f"X-Navlang-Token: {client.token}"])
    assert reply.split(b" ", 2)[1] in (b"400", b"403"), reply[:80]


def test_two_token_headers_are_refused(client: Client) -> None:
    reply = _raw(
        client,
        [
            "GET /api/session HTTP/1.1",
            f"Host: {client.host}",
            f"X-Navlang-Token: {client.token}",
            "X-Navlang-Token: wrong",
        ],
    )
    assert reply.split(b" ", 2)[1] in (b"400", b"403"), reply[:80]


def test_an_absolute_target_naming_another_host_is_refused(client: Client) -> None:
    assert client.request("GET", "http://evil.example/api/session")[0] == 403
    assert client.request("GET", f"http://{client.host}/api/session")[0] == 200


# --- another site's requests ------------------------------------------------------------------


def test_a_post_needs_the_token_in_its_header_not_the_query(client: Client, world: Path) -> None:
    """A form on another site can post to the studio without a preflight but cannot set a
    header: a write needs the header (images, which cannot, only read)."""
    before = (world / "mcs1.nav").read_bytes()
    body = {"path": "mcs1.nav", "text": "x\n", "hash": None}
    status, _, _ = client.request("POST", f"/api/save?token={client.token}", body, token=None)
    assert status == 403
    assert (world / "mcs1.nav").read_bytes() == before


@pytest.mark.parametrize(
    "content_type",
    ["text/plain", "application/x-www-form-urlencoded", "multipart/form-data; boundary=x"],
)
def test_a_post_that_is_not_json_by_its_type_is_refused(client: Client, content_type: str) -> None:
    body = {"path": "mcs1.nav", "text": "start at door\n", "version": 1}
    status, _, _ = client.request(
        "POST", "/api/analyse", body, headers={"Content-Type": content_type}
    )
    assert status == 415


@pytest.mark.parametrize("origin", ["http://evil.example", "null", "http://127.0.0.1:1"])
def test_a_request_from_another_origin_is_refused(client: Client, origin: str) -> None:
    body = {"path": "mcs1.nav", "text": "start at door\n", "version": 1}
    status, _, _ = client.request("POST", "/api/analyse", body, headers={"Origin": origin})
    assert status == 403
    assert client.request("GET", "/api/session", headers={"Origin": origin})[0] == 403


def test_the_pages_own_origin_is_accepted(client: Client) -> None:
    body = {"path": "mcs1.nav", "text": "start at door\n", "version": 1}
    for origin in (f"http://{client.host}", f"http://localhost:{client.server.bound_port}"):
        status, _, _ = client.request("POST", "/api/analyse", body, headers={"Origin": origin})
        assert status == 200


# --- links inside the world -------------------------------------------------------------------


def test_a_program_link_to_a_world_file_is_neither_read_nor_written(
    client: Client, world: Path
) -> None:
    """`.nav` is checked on the file the path leads to, not only on the name asked for."""
    link = world / "settings.nav"
    link.symlink_to("world.toml")
    before = (world / "world.toml").read_bytes()
    try:
        assert client.request("GET", "/api/file?path=settings.nav")[0] == 404
        hash = hashlib.sha256(before).hexdigest()  # what the read would have told the page
        body = {"path": "settings.nav", "text": "clobbered = true\n", "hash": hash}
        assert client.request("POST", "/api/save", body)[0] == 404
        assert (world / "world.toml").read_bytes() == before
    finally:
        link.unlink()
