"""Bearer tokens: made at random, stored only as a SHA-256 hash, compared in constant time.

``robots add`` calls :func:`new_token` and stores :func:`token_hash`; each request's token is
hashed and looked up. Failed attempts are counted per client address and refused with
``too-many-attempts`` past a limit; they are logged with the address, never the token.
"""

from __future__ import annotations

import hashlib
import hmac
import logging
import secrets
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, Protocol

from empathy_rules.server._errors import WireError

__all__ = [
    "ROLES",
    "Authenticator",
    "FailureLimiter",
    "Principal",
    "new_token",
    "token_hash",
]

ROLES = ("robot", "operator")
TOKEN_PREFIX = "ert_"

log = logging.getLogger("empathy_rules.server.auth")

Role = Literal["robot", "operator"]


@dataclass(frozen=True)
class Principal:
    """Who sent a request: a robot (its own sessions) or an operator (every session)."""

    name: str
    role: Role

    @property
    def is_operator(self) -> bool:
        """True for an operator (the experimenter)."""
        return self.role == "operator"


def new_token() -> str:
    """A fresh bearer token (about 256 random bits)."""
    return TOKEN_PREFIX + secrets.token_urlsafe(32)


def token_hash(token: str) -> str:
    """The hex SHA-256 of a token: what the store keeps."""
    return hashlib.sha256(token.encode("utf-8", "surrogatepass")).hexdigest()


class FailureLimiter:
    """At most ``limit`` failed attempts per address in ``window`` seconds."""

    def __init__(
        self, limit: int = 10, window: float = 60.0, clock: Callable[[], float] = time.monotonic
    ) -> None:
        self.limit = limit
        self.window = window
        self.clock = clock
        self._failures: dict[str, deque[float]] = {}

    def _recent(self, address: str) -> deque[float]:
        times = self._failures.get(address)
        if times is None:
            return deque()
        cutoff = self.clock() - self.window
        while times and times[0] <= cutoff:
            times.popleft()
        if not times:
            del self._failures[address]
        return times

    def check(self, address: str) -> None:
        """Raise ``too-many-attempts`` while ``address`` is over the limit."""
        if len(self._recent(address)) >= self.limit:
            raise WireError(
                "too-many-attempts",
                f"more than {self.limit} failed authentications in {self.window:g} s from "
                "this address; wait and retry",
            )

    def fail(self, address: str) -> None:
        """Count one failed attempt."""
        times = self._recent(address)
        times.append(self.clock())
        self._failures[address] = times
        if len(self._failures) > 100_000:  # bound memory under a flood of addresses
            self._failures.pop(next(iter(self._failures)))


class PrincipalSource(Protocol):
    """Where principals are looked up by token hash (every :class:`Store` is one)."""

    async def principal(self, token_hash: str) -> tuple[str, Principal] | None:
        """``(stored hash, principal)`` of an active token, or None."""


class Authenticator:
    """Turns a bearer token into a :class:`Principal` (cached for ``ttl`` seconds).

    A revoked token stops working within ``ttl`` seconds on every process.
    """

    def __init__(
        self,
        store: PrincipalSource,
        *,
        limiter: FailureLimiter | None = None,
        ttl: float = 1.0,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.store = store
        self.limiter = limiter if limiter is not None else FailureLimiter()
        self.ttl = ttl
        self.clock = clock
        self._cache: dict[str, tuple[float, Principal]] = {}

    async def authenticate(self, token: str | None, address: str) -> Principal:
        """The principal of ``token``; ``unauthorized`` / ``too-many-attempts`` otherwise."""
        self.limiter.check(address)
        if not token:
            self._failed(address, "no bearer token")
        assert token is not None
        digest = token_hash(token)
        now = self.clock()
        cached = self._cache.get(digest)
        if cached is not None and now - cached[0] < self.ttl:
            return cached[1]
        found = await self.store.principal(digest)
        if found is None:
            self._cache.pop(digest, None)
            self._failed(address, "unknown or revoked token")
        assert found is not None
        stored_hash, principal = found
        if not hmac.compare_digest(stored_hash.encode(), digest.encode()):
            self._failed(address, "token hash mismatch")
        if len(self._cache) > 10_000:
            self._cache.clear()
        self._cache[digest] = (now, principal)
        return principal

    def _failed(self, address: str, reason: str) -> None:
        self.limiter.fail(address)
        log.warning("authentication failed from %s: %s", address, reason)
        raise WireError(
            "unauthorized", "send `Authorization: Bearer TOKEN` with a token `robots add` printed"
        )


def bearer(header: str | None) -> str | None:
    """The token of an ``Authorization: Bearer TOKEN`` header, or None."""
    if not header:
        return None
    scheme, _, value = header.partition(" ")
    if scheme.lower() != "bearer" or not value.strip():
        return None
    return value.strip()
