"""What keeps a local web server on the user's machine to its user: a per-run token on every
request, a `Host` header that names the bound address (a web page elsewhere cannot rebind a
name of its own to 127.0.0.1 and read the answers), and file paths confined to one folder."""

from __future__ import annotations

import hmac
import ipaddress
import secrets
from pathlib import Path, PurePosixPath
from urllib.parse import urlsplit

LOOPBACK_NAMES = ("localhost",)


def new_token() -> str:
    """32 random bytes, URL-safe: unguessable by a page that can only try requests."""
    return secrets.token_urlsafe(32)


def token_matches(given: str | None, token: str) -> bool:
    """Compared in constant time, so the answer's timing tells nothing about the token."""
    return given is not None and hmac.compare_digest(given.encode(), token.encode())


def is_loopback(host: str) -> bool:
    if host in LOOPBACK_NAMES:
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def host_allowed(header: str | None, bound_host: str, port: int) -> bool:
    """The `Host` header must be the address the server listens on, with its port. A server
    bound to every interface (`0.0.0.0`, `::`) accepts any IP literal: a rebinding attack
    needs a DNS name, and a name other than `localhost` is never accepted."""
    if not header:
        return False
    host, _, given_port = header.rpartition(":")
    if not host or given_port != str(port):
        return False
    host = host.removeprefix("[").removesuffix("]")
    if host == bound_host.removeprefix("[").removesuffix("]"):
        return True
    if host in LOOPBACK_NAMES:
        return is_loopback(bound_host)
    try:
        address = ipaddress.ip_address(host)
    except ValueError:
        return False
    try:
        bound = ipaddress.ip_address(bound_host)
    except ValueError:
        return False
    return bound.is_unspecified or (bound.is_loopback and address == bound)


def origin_allowed(origin: str, bound_host: str, port: int) -> bool:
    """An `Origin` header names the studio's own page: `http://` and a host `host_allowed`
    accepts, nothing more (`null`, another scheme or site, a path: refused)."""
    try:
        parts = urlsplit(origin)
    except ValueError:
        return False
    if parts.scheme != "http" or parts.path or parts.query or parts.fragment:
        return False
    if "@" in parts.netloc:
        return False
    return host_allowed(parts.netloc, bound_host, port)


def inside(root: Path, relative: str) -> Path | None:
    """`root / relative` when it names a file inside `root` after every symlink is followed;
    None for `..`, absolute paths, backslashes, NUL, or a link leading out."""
    if not relative or "\x00" in relative or "\\" in relative:
        return None
    pure = PurePosixPath(relative)
    if pure.is_absolute() or any(part in ("..", "") for part in relative.split("/")):
        return None
    base = root.resolve()
    try:
        target = (base / pure).resolve()
    except (OSError, RuntimeError):
        return None
    if not target.is_relative_to(base):
        return None
    return target
