"""The viewer's front door, an ASGI middleware in front of every route: the ``Host`` header
and the WebSocket's ``Origin`` are checked against the addresses the server was started on
(DNS rebinding, cross-site WebSocket hijacking), and a request's body is read whole, at
most ``max_body`` bytes, before any route parses it.

- ``Host``: one of ``127.0.0.1``, ``localhost``, ``[::1]`` and the ``--host`` given, with
  the port (without it too on port 80, where browsers leave it out). Anything else: 400 (a
  WebSocket handshake: 403).
- ``Origin`` (WebSocket only): ``http://NAME:PORT`` for those names. A handshake with no
  ``Origin`` is taken: browsers always send one, and a hijacking needs a browser; a
  script on this machine can reach the port anyway.
- The body: a ``Content-Length`` over the bound, or more bytes than that streamed, is a
  413 at once; nothing of it is parsed. The bound is ``max_body`` for every route but those
  named in ``bodies`` (a path: its own bound, e.g. a match record's upload).
"""

from __future__ import annotations

import ipaddress
from collections.abc import Mapping

from starlette.types import ASGIApp, Message, Receive, Scope, Send

LOOPBACK = ("127.0.0.1", "localhost", "[::1]")


def host_name(host: str) -> str:
    """``host`` as a Host header writes it: lower case, an IPv6 address in brackets."""
    host = host.strip().lower()
    try:
        if ipaddress.ip_address(host.strip("[]")).version == 6:
            return f"[{host.strip('[]')}]"
    except ValueError:
        pass
    return host


def allowed(host: str, port: int) -> tuple[frozenset[str], frozenset[str]]:
    """The Host headers and the Origins a server on ``host``:``port`` answers."""
    names = {*LOOPBACK, host_name(host)}
    hosts = {f"{n}:{port}" for n in names}
    if port == 80:
        hosts |= names
    return frozenset(hosts), frozenset(f"http://{h}" for h in hosts)


class Guard:
    """The middleware (see the module): ``app`` behind it, served on ``host``:``port``; a
    body of at most ``max_body`` bytes, or ``bodies[path]`` for the paths it names."""

    def __init__(self, app: ASGIApp, host: str = "127.0.0.1", port: int = 8000,
                 max_body: int = 1 << 20, bodies: Mapping[str, int] | None = None):
        self.app = app
        self.hosts, self.origins = allowed(host, port)
        self.max_body = max_body
        self.bodies = dict(bodies or {})

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Check one request, then hand it on."""
        kind = scope["type"]
        if kind not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers: dict[bytes, bytes] = {}
        for key, value in scope.get("headers", ()):
            headers.setdefault(key.lower(), value)
        host = headers.get(b"host", b"").decode("latin-1").strip().lower()
        if kind == "websocket":
            origin = headers.get(b"origin")
            if host not in self.hosts or (origin is not None and origin.decode(
                    "latin-1").strip().lower() not in self.origins):
                await send({"type": "websocket.close", "code": 1008})  # a 403 handshake
                return
            await self.app(scope, receive, send)
            return
        if host not in self.hosts:
            await _plain(send, 400, "this server answers only to the Host it listens on "
                         "(127.0.0.1, localhost, [::1] or --host, with the port)")
            return
        most = self.bodies.get(scope.get("path", ""), self.max_body)
        declared = headers.get(b"content-length")
        if declared is not None and (not declared.strip().isdigit()
                                     or len(declared.strip()) > 18  # int() refuses 4,300
                                     or int(declared) > most):
            await _plain(send, 413, f"a body of at most {most} bytes")
            return
        chunks: list[bytes] = []
        size = 0
        while True:
            message = await receive()
            if message["type"] != "http.request":  # the client went away
                return
            body = message.get("body", b"")
            size += len(body)
            if size > most:
                await _plain(send, 413, f"a body of at most {most} bytes")
                return
            chunks.append(body)
            if not message.get("more_body", False):
                break
        whole: Message | None = {"type": "http.request", "body": b"".join(chunks),
                                 "more_body": False}

        async def replay() -> Message:
            nonlocal whole
            if whole is not None:
                message, whole = whole, None
                return message
            return await receive()

        await self.app(scope, replay, send)


async def _plain(send: Send, status: int, text: str) -> None:
    """A short JSON answer ``{"detail": text}`` with ``status``."""
    body = ('{"detail": "' + text.replace('"', "'") + '"}').encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(body)).encode())]})
    await send({"type": "http.response.body", "body": body})
