"""The server's settings, from the command line or keyword arguments."""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from typing import Any

from empathy_rules.errors import InputError

__all__ = ["ServerConfig"]

RETRY_MAX_RANGE = (0.1, 3600.0)
"""Seconds ``overload_retry_max`` may be (E690 outside)."""
PACE_WINDOW_RANGE = (0.05, 60.0)
"""Seconds ``overload_pace_window`` may be (E691 outside)."""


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
    overload_retry_max: float = 10.0
    """The longest ``retry_after`` an ``overloaded`` refusal advises (seconds, 0.1-3600): the
    refused robots' queue places are paced up to this far ahead (E690 outside)."""
    overload_pace_window: float = 0.5
    """Seconds over which the new work a process serves is counted to pace the refused
    robots' places (0.05-60; longer: a steadier, slower-following rate; E691 outside)."""

    def __post_init__(self) -> None:
        _within("E690", "overload_retry_max", self.overload_retry_max, RETRY_MAX_RANGE)
        _within("E691", "overload_pace_window", self.overload_pace_window, PACE_WINDOW_RANGE)

    def to_json(self) -> str:
        """The settings as JSON (passed to worker processes)."""
        return json.dumps(dataclasses.asdict(self))

    @classmethod
    def from_json(cls, text: str) -> ServerConfig:
        """Settings from :meth:`to_json`."""
        data: dict[str, Any] = json.loads(text)
        return cls(**data)


def _within(code: str, name: str, value: Any, bounds: tuple[float, float]) -> None:
    """``InputError`` (``code`` and a sentence) unless ``value`` is seconds within ``bounds``."""
    low, high = bounds
    number = value if isinstance(value, (int, float)) and not isinstance(value, bool) else None
    if number is None or not math.isfinite(number) or not low <= number <= high:
        option = "--" + name.replace("_", "-")
        raise InputError(
            f"[{code}] the server setting {name} (serve {option}) must be a number of seconds "
            f"from {low:g} to {high:g}, not {value!r}"
        )
