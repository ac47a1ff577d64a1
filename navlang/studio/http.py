"""The HTTP side of the studio: one request handler over the standard library's threading
server. Every request is checked (Host, token) before it is routed; every answer is JSON or
a file with no CORS headers; a bad request is a 4xx JSON error and nothing reaches the client
as a traceback."""

from __future__ import annotations

import ipaddress
import json
import socket
import sys
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any
from urllib.parse import parse_qs, unquote, urlsplit

from navlang.studio.security import host_allowed, token_matches

TOKEN_HEADER = "X-Navlang-Token"
MAX_BODY = 8 * 1024 * 1024  # twice the largest program a check accepts
HEADERS = {
    "Cache-Control": "no-store",
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "no-referrer",
    "X-Frame-Options": "DENY",
    "Content-Security-Policy": "default-src 'self'; img-src 'self' blob: data:; "
    "style-src 'self'; script-src 'self'; connect-src 'self'; frame-ancestors 'none'",
}


class ApiError(Exception):
    """A request the studio refuses: status, message, and diagnostics when there are some."""

    def __init__(self, status: int, message: str, **extra: Any) -> None:
        super().__init__(message)
        self.status = status
        self.extra = extra


@dataclass(frozen=True)
class Request:
    method: str
    path: str
    query: dict[str, str]
    body: bytes = b""

    def json(self) -> dict[str, Any]:
        try:
            value = json.loads(self.body.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ApiError(400, f"the request body is not JSON: {exc}") from None
        except RecursionError:
            raise ApiError(400, "the request body's JSON is nested too deeply") from None
        if not isinstance(value, dict):
            raise ApiError(400, "the request body must be a JSON object")
        return value


@dataclass(frozen=True)
class Response:
    status: int
    body: bytes
    content_type: str
    headers: dict[str, str] = field(default_factory=dict)

    @classmethod
    def of_json(cls, value: Any, status: int = 200) -> Response:
        data = json.dumps(value, ensure_ascii=False, separators=(",", ":")).encode("utf-8")
        return cls(status, data, "application/json; charset=utf-8")


Router = Callable[[Request], Response]


class StudioServer(ThreadingHTTPServer):
    """Knows the token and its router; `host`/`port` are what it is bound to."""

    daemon_threads = True

    def __init__(self, host: str, port: int, token: str, router: Router) -> None:
        self.token = token
        self.router = router
        self.verbose = False
        # The class's address family is IPv4 only; an IPv6 literal needs its own socket family.
        self.address_family = socket.AF_INET6 if _is_ipv6(host) else socket.AF_INET
        super().__init__((host, port), Handler)
        self.bound_host = host
        self.bound_port = int(self.server_address[1])


def _is_ipv6(host: str) -> bool:
    try:
        return ipaddress.ip_address(host).version == 6
    except ValueError:
        return False


class Handler(BaseHTTPRequestHandler):
    server: StudioServer
    protocol_version = "HTTP/1.1"

    def do_GET(self) -> None:
        self._handle("GET")

    def do_POST(self) -> None:
        self._handle("POST")

    def do_PUT(self) -> None:
        self._refuse(405, "method not allowed")

    do_DELETE = do_PATCH = do_PUT

    def do_OPTIONS(self) -> None:
        # A CORS preflight gets no Access-Control-* headers, so the browser blocks the call.
        self._refuse(405, "method not allowed")

    def _handle(self, method: str) -> None:
        try:
            response = self._answer(method)
        except ApiError as exc:
            response = Response.of_json({"error": str(exc), **exc.extra}, exc.status)
        except Exception:
            traceback.print_exc(file=sys.stderr)
            response = Response.of_json({"error": "internal error (see the studio's log)"}, 500)
        self._send(response)

    def _answer(self, method: str) -> Response:
        if not host_allowed(
            self.headers.get("Host"), self.server.bound_host, self.server.bound_port
        ):
            raise ApiError(403, "the Host header does not name this server")
        parts = urlsplit(self.path)
        query = {k: v[-1] for k, v in parse_qs(parts.query, keep_blank_values=True).items()}
        given = self.headers.get(TOKEN_HEADER) or query.get("token")
        if not token_matches(given, self.server.token):
            raise ApiError(403, "missing or wrong session token (use the URL the studio printed)")
        body = b""
        if method == "POST":
            try:
                length = int(self.headers.get("Content-Length") or 0)
            except ValueError:
                raise ApiError(400, "bad Content-Length") from None
            if length < 0 or length > MAX_BODY:
                raise ApiError(413, f"the request body is over {MAX_BODY} bytes")
            body = self.rfile.read(length)
        return self.server.router(Request(method, unquote(parts.path), query, body))

    do_HEAD = do_PUT

    def send_error(self, code: int, message: str | None = None, explain: str | None = None) -> None:
        """The standard library's own refusals (a malformed request line, an unknown method,
        headers too long) in JSON like every other answer."""
        # An unknown method is the client's mistake: 405, as for the methods refused above.
        self._refuse(405 if code == 501 else code, message or explain or "bad request")

    def _refuse(self, status: int, message: str) -> None:
        self._send(Response.of_json({"error": message}, status))

    def _send(self, response: Response) -> None:
        self.send_response(response.status)
        self.send_header("Content-Type", response.content_type)
        self.send_header("Content-Length", str(len(response.body)))
        for name, value in {**HEADERS, **response.headers}.items():
            self.send_header(name, value)
        if response.status >= 400:
            # A refused request's body may be unread: this connection cannot carry another.
            self.send_header("Connection", "close")
            self.close_connection = True
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(response.body)

    def log_message(self, format: str, *args: Any) -> None:
        if self.server.verbose:
            super().log_message(format, *args)
