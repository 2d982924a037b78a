"""What the sync and async clients share: errors, URLs, message numbering."""

from __future__ import annotations

import json
from collections import deque
from collections.abc import Callable, Mapping
from typing import Any
from urllib.parse import urlsplit, urlunsplit

__all__ = ["ClientError", "Numbering", "SocketState", "error_of", "is_wanted", "live_url"]

STREAM = frozenset({"say", "reply", "expression", "recognised"})
"""Server messages numbered per session (acknowledged and replayed on resume)."""


class ClientError(Exception):
    """The server refused a request or a message: its ``code`` and sentence."""

    def __init__(self, code: str, message: str, status: int | None = None) -> None:
        super().__init__(f"{code}: {message}")
        self.code = code
        self.message = message
        self.status = status


def error_of(status: int, text: str) -> ClientError:
    """The :class:`ClientError` of an HTTP error response."""
    try:
        body = json.loads(text)["error"]
        return ClientError(str(body["code"]), str(body["message"]), status)
    except (ValueError, KeyError, TypeError):
        return ClientError("http-error", f"HTTP {status}: {text[:200]}", status)


def live_url(url: str) -> str:
    """The live channel's ``ws://`` (or ``wss://``) URL for a server's ``http(s)://`` URL."""
    parts = urlsplit(url)
    scheme = {"http": "ws", "https": "wss", "ws": "ws", "wss": "wss"}.get(parts.scheme)
    if scheme is None:
        raise ValueError(f"not an http(s) or ws(s) URL: {url!r}")
    path = parts.path.rstrip("/")
    if not path.endswith("/v1/live"):
        path += "/v1/live"
    return urlunsplit((scheme, parts.netloc, path, "", ""))


class Numbering:
    """Client ``seq`` numbers, the last server stream ``seq`` seen, and messages read ahead."""

    def __init__(self) -> None:
        self.seq = 0
        self.server_seq = 0
        self.session: str | None = None
        self.pending: deque[dict[str, Any]] = deque()

    def message(self, kind: str, fields: Mapping[str, Any]) -> str:
        """The JSON text of the next client message."""
        self.seq += 1
        return json.dumps({"type": kind, "seq": self.seq, **fields}, allow_nan=False)

    def received(self, text: str | bytes) -> dict[str, Any]:
        """Parse a server message; remember stream numbers (a replayed duplicate is None)."""
        message: dict[str, Any] = json.loads(text)
        if message.get("type") in STREAM:
            self.server_seq = max(self.server_seq, int(message.get("seq", 0)))
        elif message.get("type") == "welcome":
            self.session = message.get("session") or self.session
        return message

    def hello(self, token: str, fields: Mapping[str, Any], resume: bool) -> str:
        """The ``hello`` text (resuming from the last server message seen when asked)."""
        body = {"token": token, **fields}
        if resume and self.session is not None:
            body.setdefault("session", self.session)
            body["resume_from"] = self.server_seq
            body.pop("create", None)
            body.pop("room", None)
        return self.message("hello", body)


class SocketState:
    """What a live socket remembers, blocking or asyncio: where, who, the numbering, the hello."""

    def __init__(self, url: str, token: str, *, timeout: float = 10.0) -> None:
        self.url = live_url(url)
        self.token = token
        self.timeout = timeout
        self.numbers = Numbering()
        self.welcome: dict[str, Any] = {}
        self._ws: Any = None
        self._hello: dict[str, Any] = {}

    @property
    def session(self) -> str | None:
        """The bound session."""
        return self.numbers.session


def is_wanted(
    message: dict[str, Any], kind: str, where: Callable[[dict[str, Any]], bool] | None
) -> bool:
    """True for the ``kind`` message ``expect`` waits for; an ``error`` message raises it as a
    :class:`ClientError`; anything else is kept for later reads (False)."""
    if message.get("type") == kind and (where is None or where(message)):
        return True
    if message.get("type") == "error":
        raise ClientError(str(message.get("code")), str(message.get("message")))
    return False
