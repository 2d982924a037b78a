"""Where sessions, their logs and the robots' token hashes live: the :class:`Store` protocol.

Two stores implement it: SQLite in WAL mode (``sqlite:///PATH``, the embedded default) and
Redis (``redis://HOST:PORT/DB``, for several server processes). A session's state is one small
JSON object with a ``version``; :meth:`Store.commit` writes the new state, the completed turn's
record and the log lines of the interaction component in one atomic step, and only if the
stored version is still the one the caller read (else :class:`Conflict`), so a component is
logged exactly once even when two processes race.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from contextlib import AbstractAsyncContextManager
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from empathy_rules.errors import InputError
from empathy_rules.server._errors import Conflict
from empathy_rules.server._kept import KEPT, OutboxChange, Staged

if TYPE_CHECKING:
    from empathy_rules.server._auth import Principal

__all__ = [
    "KEPT",
    "Conflict",
    "OutboxChange",
    "Staged",
    "Store",
    "default_store_url",
    "open_store",
]

STORE_ENV = "EMPATHY_RULES_STORE"


class Store(Protocol):
    """Persistent sessions, logs and principals; every method may raise ``store-unavailable``."""

    url: str

    async def open(self) -> None:
        """Connect and create what is missing (idempotent)."""

    async def close(self) -> None:
        """Release connections."""

    async def ping(self) -> bool:
        """True when the store answers."""

    def lock(self, session: str) -> AbstractAsyncContextManager[None]:
        """Hold the session's lock: no two requests of one session run at once."""

    async def create(self, session: str, owner: str, state: Mapping[str, Any]) -> None:
        """Store a new session (its state's ``version`` is 1)."""

    async def load(self, session: str) -> dict[str, Any] | None:
        """The session's state, or None."""

    async def commit(
        self,
        session: str,
        version: int,
        state: Mapping[str, Any],
        *,
        log: Sequence[str] = (),
        turn: tuple[int, Mapping[str, Any]] | None = None,
        event: str | None = None,
        kept: Sequence[tuple[int, str]] = (),
    ) -> None:
        """Atomically replace the state read at ``version`` (the new state carries
        ``version + 1``), store the turn's record, append the log lines and keep the live
        messages ``kept`` (``(seq, JSON text)``, as :meth:`keep` does); :class:`Conflict` if
        the stored version is no longer ``version``. A store that relays events between
        processes publishes ``event`` (JSON) with the commit; others ignore it."""

    async def turn(self, session: str, turn: int) -> dict[str, Any] | None:
        """The stored record of a completed turn, or None."""

    async def keep(self, changes: Sequence[OutboxChange]) -> None:
        """Apply changes to the live channel's kept messages, in order: ``(session, seq,
        text)`` keeps message ``seq`` (JSON text; the newest :data:`KEPT` of a session stay),
        ``(session, seq, None)`` forgets those numbered ``seq`` or below (acknowledged)."""

    async def kept(self, session: str, after: int) -> list[tuple[int, str]]:
        """The session's kept messages numbered above ``after``, in order."""

    async def note_inputs(self, changes: Sequence[tuple[str, str]]) -> None:
        """Remember each session's open-turn inputs (``(session, JSON text)``: the turn, what
        was heard and felt so far, the last client message applied; the newest replaces)."""

    async def inputs(self, session: str) -> str | None:
        """The session's last noted open-turn inputs (JSON text), if any."""

    async def log(self, session: str) -> list[str]:
        """The session's log lines (JSON), in order."""

    async def sessions(self, owner: str | None) -> list[dict[str, Any]]:
        """The states of ``owner``'s sessions (None: every session), oldest first."""

    async def open_sessions(self) -> int:
        """How many sessions are not closed."""

    async def add_principal(self, name: str, role: str, token_hash: str) -> None:
        """Store a robot or operator; InputError if the name is taken by an active one."""

    async def principal(self, token_hash: str) -> tuple[str, Principal] | None:
        """``(stored hash, principal)`` of an active token, or None."""

    async def principals(self) -> list[dict[str, Any]]:
        """Every robot and operator: name, role, created, revoked (never a hash)."""

    async def revoke(self, name: str) -> bool:
        """Revoke a name's token; False if there is no active one."""


def default_store_url() -> str:
    """``$EMPATHY_RULES_STORE``, else SQLite in the user's data directory."""
    configured = os.environ.get(STORE_ENV)
    if configured:
        return configured
    base = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return f"sqlite:///{Path(base) / 'empathy-rules' / 'server.sqlite3'}"


def open_store(url: str | None = None) -> Store:
    """The store a URL names (not yet opened: ``await store.open()``)."""
    url = default_store_url() if url is None else url
    if url.startswith("sqlite://"):
        from empathy_rules.server._sqlite import SqliteStore  # noqa: PLC0415

        return SqliteStore(url)
    if url.startswith(("redis://", "rediss://", "unix://")):
        from empathy_rules.server._redis import RedisStore  # noqa: PLC0415

        return RedisStore(url)
    raise InputError(f"unknown store URL `{url}`: use sqlite:///PATH or redis://HOST:PORT/DB")
