"""What the sync and async clients share: errors, URLs, message numbering."""

from __future__ import annotations

import json
import random
from collections import deque
from collections.abc import Callable, Mapping
from typing import Any
from urllib.parse import urlsplit, urlunsplit

__all__ = [
    "ClientError",
    "Numbering",
    "Retry",
    "SocketState",
    "error_of",
    "idempotent",
    "is_wanted",
    "live_url",
]

STREAM = frozenset({"say", "reply", "expression", "recognised"})
"""Server messages numbered per session (acknowledged and replayed on resume)."""


class ClientError(Exception):
    """The server refused a request or a message: its ``code`` and sentence."""

    def __init__(
        self,
        code: str,
        message: str,
        status: int | None = None,
        retry_after: float | None = None,
    ) -> None:
        super().__init__(f"{code}: {message}")
        self.code = code
        self.message = message
        self.status = status
        self.retry_after = retry_after
        """Seconds the server asked the client to wait before sending it again, if it did."""


def _seconds(value: Any) -> float | None:
    try:
        found = float(value)
    except (TypeError, ValueError):
        return None
    return found if 0 <= found <= 3600 else None


def error_of(status: int, text: str, retry_after: str | None = None) -> ClientError:
    """The :class:`ClientError` of an HTTP error response (``retry_after``: its header)."""
    try:
        body = json.loads(text)["error"]
        wait = _seconds(body.get("retry_after", retry_after))
        return ClientError(str(body["code"]), str(body["message"]), status, wait)
    except (ValueError, KeyError, TypeError, AttributeError):
        return ClientError("http-error", f"HTTP {status}: {text[:200]}", status)


NOT_APPLIED = frozenset({"overloaded", "session-busy"})
"""Codes of requests the server refused before applying anything: always safe to resend."""
MAYBE_APPLIED = frozenset({"store-unavailable"})
"""Codes of requests that may have been applied: resent only when sending again is harmless."""


class Retry:
    """When to send a refused request again: bounded in attempts and in total waiting.

    The wait is the server's ``retry_after`` or a pause doubling with each attempt (0.1, 0.2,
    0.4 ... s), whichever is longer, times a random factor in [1, 1.5): never sooner than the
    server advised (it paces the robots it refuses), and robots refused together do not come
    back together."""

    def __init__(
        self, attempts: int = 8, budget: float = 30.0, rng: random.Random | None = None
    ) -> None:
        self.attempts = attempts
        self.budget = budget
        self.rng = rng or random.Random()

    def delay(self, error: ClientError, attempt: int, waited: float, *, idempotent: bool) -> float:
        """Seconds to wait before attempt ``attempt + 1``; re-raises ``error`` when it may not
        be retried (its code, the attempts or the budget)."""
        retryable = error.code in NOT_APPLIED or (idempotent and error.code in MAYBE_APPLIED)
        if not retryable or attempt + 1 >= self.attempts:
            raise error
        # the client's own doubling stops at 10 s; the server's advice is followed as given
        # (its pacer keeps the place until then: an earlier retry would lose it)
        base = max(error.retry_after or 0.0, min(0.1 * 2.0**attempt, 10.0))
        wait = base * self.rng.uniform(1.0, 1.5)
        if waited + wait > self.budget:
            raise error
        return wait


NO_RETRY = Retry(attempts=1)
"""Never send a refused request again."""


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

    def __init__(
        self, url: str, token: str, *, timeout: float = 10.0, retry: Retry | None = None
    ) -> None:
        self.url = live_url(url)
        self.token = token
        self.timeout = timeout
        self.retry = Retry() if retry is None else retry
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
        wait = _seconds(message.get("retry_after"))
        raise ClientError(str(message.get("code")), str(message.get("message")), None, wait)
    return False


def idempotent(method: str, path: str) -> bool:
    """True for HTTP requests that may be sent twice with one effect (by the API's design:
    asking again returns the pending turn, answers are idempotent by turn)."""
    return method == "GET" or path.endswith(("/ask", "/answer", "/close", "/wizard"))
