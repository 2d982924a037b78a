"""Wire errors: a code, a sentence and an HTTP status; the catalogue ``docs/server.md`` lists.

Every mistake a client can make is a :class:`WireError`; the app turns it into
``{"error": {"code": ..., "message": ...}}`` with its status (WebSocket handlers send it as an
``error`` message). The message never quotes a token.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Any

__all__ = ["CATALOGUE", "Conflict", "WireError", "error_body"]

CATALOGUE: MappingProxyType[str, tuple[int, str]] = MappingProxyType(
    {
        "malformed-json": (400, "the body is not one JSON document (NaN and Infinity included)"),
        "body-not-object": (400, "the body must be a JSON object"),
        "unauthorized": (401, "no token, or a token that is unknown or revoked"),
        "forbidden": (403, "the token's role may not do this (operators only)"),
        "session-not-found": (404, "no such session for this token (another robot's is 404 too)"),
        "not-found": (404, "no such route"),
        "method-not-allowed": (405, "the route exists but not with this method"),
        "turn-out-of-order": (409, "the turn number is not the pending turn nor a completed one"),
        "turn-pending": (409, "a question is waiting for its answer; answer it first"),
        "no-pending-turn": (409, "no question is waiting for an answer; ask first"),
        "script-finished": (409, "the session's script has no question left"),
        "session-closed": (409, "the session was closed"),
        "wrong-kind": (409, "a conversation request on an emotion-game session, or the reverse"),
        "request-timeout": (408, "the body did not arrive within the server's time limit"),
        "body-too-large": (413, "the body is larger than the server's limit"),
        "invalid-field": (422, "a field has the wrong type, range or shape"),
        "unknown-field": (422, "a field the message does not define"),
        "unknown-question": (422, "no conditional question with this id in the rule set"),
        "unknown-policy": (422, "no response policy with this name in the rule set"),
        "unknown-script": (422, "no session script with this name in the rule set"),
        "unknown-model": (422, "no emotion model (or game) with this name in the rule set"),
        "too-many-attempts": (429, "too many failed authentications from this address"),
        "overloaded": (
            503,
            "the server or its store is saturated; nothing was applied: retry after "
            "`retry_after` seconds (the `Retry-After` header)",
        ),
        "session-busy": (503, "another request of this session held its lock too long; retry"),
        "store-unavailable": (503, "the session store cannot be reached; retry"),
        "internal-error": (500, "a bug in the server; the request was not applied"),
    }
)
"""Every wire error code: its HTTP status and what it means."""


class WireError(Exception):
    """A client's mistake (or a passing fault), reported as ``code`` with a sentence."""

    def __init__(self, code: str, message: str, status: int | None = None) -> None:
        if code not in CATALOGUE:
            raise ValueError(f"unknown wire error code {code!r}")
        super().__init__(message)
        self.code = code
        self.message = message
        self.status = CATALOGUE[code][0] if status is None else status
        self.counted = False
        """True once a metrics counter has counted this error."""
        self.retry_after: float | None = None
        """Seconds after which the same request may succeed (``overloaded``), if known."""

    def to_json(self) -> dict[str, Any]:
        """The ``{"error": {...}}`` body."""
        return error_body(self.code, self.message, self.retry_after)

    def __repr__(self) -> str:
        return f"WireError({self.code!r}, {self.message!r}, {self.status})"


class Conflict(Exception):
    """A store's answer: the session changed since it was read (another process committed
    first), or a new session's id is taken; the service runs the step again."""


def error_body(code: str, message: str, retry_after: float | None = None) -> dict[str, Any]:
    """``{"error": {"code": code, "message": message}}`` (and ``retry_after`` seconds)."""
    body: dict[str, Any] = {"code": code, "message": message}
    if retry_after is not None:
        body["retry_after"] = retry_after
    return {"error": body}
