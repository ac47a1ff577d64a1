"""A studio server over a copy of the office sample, serving in a thread of the test process."""

from __future__ import annotations

import http.client
import json
import shutil
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from navlang.studio.http import StudioServer
from navlang.studio.server import make_server, url

OFFICE = Path(__file__).resolve().parents[2] / "programs" / "office"


def office_copy(folder: Path) -> Path:
    target = folder / "office"
    shutil.copytree(OFFICE, target)
    return target


@dataclass
class Client:
    """Raw HTTP, so a test can send any Host header and no token at all."""

    server: StudioServer

    @property
    def token(self) -> str:
        return self.server.token

    @property
    def host(self) -> str:
        return f"{self.server.bound_host}:{self.server.bound_port}"

    def request(
        self,
        method: str,
        path: str,
        body: Any = None,
        *,
        token: str | None = "",
        host: str | None = "",
        raw: bytes | None = None,
        length: int | None = None,
        headers: dict[str, str] | None = None,
    ) -> tuple[int, dict[str, str], bytes]:
        connection = http.client.HTTPConnection(self.server.bound_host, self.server.bound_port)
        extra = headers or {}
        headers = {"Host": self.host if host == "" else host} if host is not None else {}
        given = self.token if token == "" else token
        if given is not None:
            headers["X-Navlang-Token"] = given
        data = raw if raw is not None else None if body is None else json.dumps(body).encode()
        if data is not None:
            headers["Content-Type"] = "application/json"
        headers.update(extra)
        try:
            connection.putrequest(method, path, skip_host=True)
            for name, value in headers.items():
                connection.putheader(name, value)
            if data is not None:
                connection.putheader("Content-Length", str(len(data) if length is None else length))
            connection.endheaders(data)
            response = connection.getresponse()
            return response.status, dict(response.getheaders()), response.read()
        finally:
            connection.close()

    def json(self, method: str, path: str, body: Any = None, **kw: Any) -> tuple[int, Any]:
        status, _, data = self.request(method, path, body, **kw)
        return status, json.loads(data)


@contextmanager
def serving(world: Path, program: str | None = None) -> Iterator[Client]:
    server = make_server(world / "world.toml", program)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        assert url(server).startswith("http://127.0.0.1:")
        yield Client(server)
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=10)
