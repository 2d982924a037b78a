"""The server's settings, from the command line or keyword arguments."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from typing import Any

__all__ = ["ServerConfig"]


@dataclass(frozen=True)
class ServerConfig:
    """How ``empathy-rules serve`` runs; every field has a safe default (loopback only)."""

    rules: str | None = None
    """The rule-set path (None: the bundled rules)."""
    host: str = "127.0.0.1"
    port: int = 8765
    store: str | None = None
    """The store URL (None: SQLite in the user's data directory)."""
    workers: int = 1
    max_body: int = 64 * 1024
    """Largest accepted request body in bytes (``body-too-large`` above)."""
    body_timeout: float = 10.0
    """Seconds a request body may take to arrive (``request-timeout`` after)."""
    auth_failures: int = 10
    """Failed authentications per client address ..."""
    auth_window: float = 60.0
    """... within this many seconds, before ``too-many-attempts``."""
    token_ttl: float = 1.0
    """Seconds a verified token is trusted without asking the store (revocation delay)."""
    overload_lag: float = 1.0
    """Event-loop lag in seconds above which new turns and sessions are refused with
    ``overloaded`` (work in progress goes on); 0 never refuses."""

    def to_json(self) -> str:
        """The settings as JSON (passed to worker processes)."""
        return json.dumps(dataclasses.asdict(self))

    @classmethod
    def from_json(cls, text: str) -> ServerConfig:
        """Settings from :meth:`to_json`."""
        data: dict[str, Any] = json.loads(text)
        return cls(**data)
