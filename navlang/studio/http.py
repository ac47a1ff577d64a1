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

from navlang.studio.security import host_allowed, origin_allowed, token_matches

TOKEN_HEADER = "X-Navlang-Token"
MAX_BODY = 8 * 1024 * 1024  # twice the largest program a check accepts
# Seconds a connection may sit between the bytes of a request (or idle between requests)
# before it is closed: a client that declares a body and never sends it holds no thread.
REQUEST_TIMEOUT = 60.0
JSON_TYPE = "application/json"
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
            # A `\ud800` escape decodes to a lone surrogate, which no file name or file can
            # hold: refused here rather than failing in whatever uses the string.
            json.dumps(value, ensure_ascii=False).encode("utf-8")
        except UnicodeEncodeError:
            raise ApiError(400, "the request body holds a lone UTF-16 surrogate") from None
        except (UnicodeDecodeError, ValueError) as exc:
            # ValueError: JSONDecodeError, and an integer over Python's 4300 digits.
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
        self.request_timeout = REQUEST_TIMEOUT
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

    def setup(self) -> None:
        super().setup()
        # The standard library closes a connection whose request line or headers time out.
        self.connection.settimeout(self.server.request_timeout)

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
        host, port = self.server.bound_host, self.server.bound_port
        hosts = self.headers.get_all("Host") or []
        if len(hosts) > 1:
            raise ApiError(400, "more than one Host header")
        if not host_allowed(hosts[0] if hosts else None, host, port):
            raise ApiError(403, "the Host header does not name this server")
        parts = urlsplit(self.path)
        # An absolute target (`GET http://name/...`) names its host itself.
        if (parts.scheme or parts.netloc) and not host_allowed(parts.netloc, host, port):
            raise ApiError(403, "the request names another server")
        # A browser names the page that sent a request: another site's page is refused even
        # before the token, and the studio's own page is the only one it accepts.
        origins = self.headers.get_all("Origin") or []
        if origins and not (len(origins) == 1 and origin_allowed(origins[0], host, port)):
            raise ApiError(403, "the request comes from another site's page")
        query = {k: v[-1] for k, v in parse_qs(parts.query, keep_blank_values=True).items()}
        headers = self.headers.get_all(TOKEN_HEADER) or []
        # `?token=` is for what the page loads by URL (images, scripts): reads only. A post
        # carries the token in its header, which a form on another site cannot set.
        given = headers[0] if len(headers) == 1 else None
        if not headers and method == "GET":
            given = query.get("token")
        if not token_matches(given, self.server.token):
            raise ApiError(403, "missing or wrong session token (use the URL the studio printed)")
        body = b""
        if method == "POST":
            body = self._body()
        return self.server.router(Request(method, unquote(parts.path), query, body))

    def _body(self) -> bytes:
        kind = (self.headers.get("Content-Type") or "").split(";")[0].strip().lower()
        if kind != JSON_TYPE:
            raise ApiError(415, f"a request body is JSON (Content-Type: {JSON_TYPE})")
        try:
            length = int(self.headers.get("Content-Length") or 0)
        except ValueError:
            raise ApiError(400, "bad Content-Length") from None
        if length < 0:
            raise ApiError(400, "bad Content-Length")
        if length > MAX_BODY:
            raise ApiError(413, f"the request body is over {MAX_BODY} bytes")
        try:
            body = self.rfile.read(length)
        except TimeoutError:
            raise ApiError(408, "the request body did not arrive") from None
        if len(body) != length:
            raise ApiError(400, "the request body is shorter than its Content-Length")
        return body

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
