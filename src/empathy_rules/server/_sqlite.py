"""The embedded store: one SQLite file in WAL mode.

Durability reading: WAL with ``synchronous=NORMAL`` (the default here) writes each commit to
the WAL before :meth:`commit` returns, so a committed component survives ``kill -9`` of the
server; only a power cut or OS crash may lose the last commits before the next checkpoint.
``sqlite:///PATH?synchronous=FULL`` fsyncs every commit and survives those too, slower.

Reads run on the event loop's thread: each is a few indexed rows (tens of µs), cheaper than
handing them to a thread. Writes are group-committed: every write an event-loop iteration made
goes in one transaction, on the loop's thread (``server._sqlite_writer``; a writer thread with
``synchronous=FULL``), and each step still awaits its own commit before its reply is sent.
WAL checkpoints (the fsyncs) run on a thread of their own, never inside a commit. A
per-session ``asyncio.Lock`` orders one process's requests; with several processes on one
file the version check in :meth:`commit` makes the loser retry.

Watchers in other processes: each commit also writes the step's event to an ``events`` table,
which :meth:`SqliteStore.listen` polls (``PRAGMA data_version`` first, so an idle poll reads
no rows), so an operator watching on one process sees the steps every process commits.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import sqlite3
import time
from collections.abc import AsyncIterator, Mapping, Sequence
from contextlib import AbstractAsyncContextManager
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs, unquote

from empathy_rules.errors import InputError
from empathy_rules.server._auth import Principal
from empathy_rules.server._errors import Conflict, WireError
from empathy_rules.server._json import dumps as _dumps
from empathy_rules.server._json import loads
from empathy_rules.server._kept import OutboxChange
from empathy_rules.server._sqlite_writer import (
    Checkpointer,
    GroupWriter,
    LoopWriter,
    Write,
    apply_writes,
)

__all__ = ["LocalLocks", "SqliteStore", "dumps"]

SYNCHRONOUS = ("OFF", "NORMAL", "FULL", "EXTRA")
CACHE_KIB = 32 * 1024
"""Page cache of a connection (SQLite's default is 2 MiB). A step writes a random leaf of the
sessions, turns, log index and outbox tables (each session's own): with 1,000 sessions that hot
set is ~10-15 MiB, and a 2 MiB cache read most of it back from the file every commit. Pages
are cached as they are used, so a small store stays small."""

_SCHEMA = """
CREATE TABLE IF NOT EXISTS principals (
    name TEXT PRIMARY KEY, role TEXT NOT NULL, token_hash TEXT,
    created REAL NOT NULL, revoked REAL);
CREATE UNIQUE INDEX IF NOT EXISTS principals_hash ON principals(token_hash);
CREATE TABLE IF NOT EXISTS sessions (
    id TEXT PRIMARY KEY, owner TEXT NOT NULL, open INTEGER NOT NULL,
    version INTEGER NOT NULL, created REAL NOT NULL, state TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS sessions_owner ON sessions(owner, created);
CREATE TABLE IF NOT EXISTS turns (
    session TEXT NOT NULL, turn INTEGER NOT NULL, record TEXT NOT NULL,
    PRIMARY KEY (session, turn));
CREATE TABLE IF NOT EXISTS log (
    id INTEGER PRIMARY KEY, session TEXT NOT NULL, line TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS log_session ON log(session, id);
CREATE TABLE IF NOT EXISTS events (id INTEGER PRIMARY KEY, line TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS inputs (session TEXT PRIMARY KEY, record TEXT NOT NULL) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS outbox (
    session TEXT NOT NULL, seq INTEGER NOT NULL, message TEXT NOT NULL,
    PRIMARY KEY (session, seq));
"""
"""``turns`` and ``outbox`` are rowid tables with their key as a unique index: their rows (a
turn's record is ~1.2 KB) are appended in one place and only the small key goes to a random
leaf. Files made before kept those two as ``WITHOUT ROWID``, where every row went to its
session's leaf and split it every few rows (a step's SQL cost ~40% more CPU, the file ~75%
more pages); the statements are the same for both, so such files need no migration."""


def dumps(value: Any) -> str:
    """Compact JSON (orjson when installed, see ``server._json``)."""
    return _dumps(value)


class LocalLocks:
    """One ``asyncio.Lock`` per key, dropped when nobody holds or waits for it."""

    def __init__(self) -> None:
        self._locks: dict[str, list[Any]] = {}

    def hold(self, key: str) -> _Held:
        """Hold the key's lock for the ``async with`` block."""
        return _Held(self._locks, key)


class _Held:
    """One ``async with`` on a :class:`LocalLocks` key (a class, not a generator-based
    context manager: two of these per turn, and the generator's machinery cost more than the
    lock)."""

    __slots__ = ("_entry", "_key", "_locks")

    def __init__(self, locks: dict[str, list[Any]], key: str) -> None:
        self._locks, self._key = locks, key
        self._entry: list[Any] = []

    async def __aenter__(self) -> None:
        entry = self._locks.get(self._key)
        if entry is None:
            entry = self._locks[self._key] = [asyncio.Lock(), 0]
        entry[1] += 1
        self._entry = entry
        try:
            await entry[0].acquire()
        except BaseException:  # cancelled while waiting: not held
            self._done()
            raise

    async def __aexit__(self, *exc: object) -> None:
        self._entry[0].release()
        self._done()

    def _done(self) -> None:
        entry = self._entry
        entry[1] -= 1
        if entry[1] == 0 and self._locks.get(self._key) is entry:
            del self._locks[self._key]


def parse_sqlite_url(url: str) -> tuple[str, str]:
    """``(path, synchronous)`` of ``sqlite:///PATH[?synchronous=NORMAL|FULL]``."""
    rest = url.removeprefix("sqlite://")
    if not rest.startswith("/") or len(rest) < 2:
        raise InputError(f"a SQLite store URL is sqlite:///PATH, not `{url}`")
    path, _, query = rest[1:].partition("?")
    options = parse_qs(query)
    unknown = sorted(set(options) - {"synchronous"})
    if unknown:
        raise InputError(f"unknown SQLite store option `{unknown[0]}` (known: synchronous)")
    synchronous = options.get("synchronous", ["NORMAL"])[-1].upper()
    if synchronous not in SYNCHRONOUS:
        raise InputError(f"synchronous must be one of {', '.join(SYNCHRONOUS)}")
    return unquote(path), synchronous


class SqliteStore:
    """Sessions, logs and principals in one SQLite file (WAL)."""

    def __init__(self, url: str) -> None:
        self.url = url
        self.path, self.synchronous = parse_sqlite_url(url)
        self._db: sqlite3.Connection | None = None
        self._writer: GroupWriter | LoopWriter | None = None
        self._checkpointer: Checkpointer | None = None
        self._locks = LocalLocks()

    # -- connection ------------------------------------------------------------------------
    async def open(self) -> None:
        """Open (creating the file and its folder) and set WAL mode."""
        if self._db is not None:
            return
        try:
            if self.path != ":memory:":
                _create_private(Path(self.path).expanduser())
            db = self._connect()
            db.executescript(_SCHEMA)
        except (sqlite3.Error, OSError) as exc:
            raise InputError(f"cannot open the SQLite store {self.path}: {exc}") from None
        self._db = db
        if self.path == ":memory:":  # a second connection to :memory: is another database
            return
        if self.synchronous in ("FULL", "EXTRA"):  # each commit fsyncs: not on the loop
            self._writer = GroupWriter(self._connect)
        else:
            self._writer = LoopWriter(self._connect(wait=False))
        self._checkpointer = Checkpointer(self._connect)

    def _connect(self, *, wait: bool = True) -> sqlite3.Connection:
        """A connection; ``wait`` False: ``busy_timeout`` 0 (the loop's writer). Commits
        never checkpoint: the :class:`Checkpointer` does, on its own thread. A larger page
        cache (:data:`CACHE_KIB`)."""
        memory = self.path == ":memory:"
        db = sqlite3.connect(
            ":memory:" if memory else str(Path(self.path).expanduser()),
            isolation_level=None,
            check_same_thread=False,
            timeout=10.0 if wait else 0.0,
        )
        db.execute("PRAGMA journal_mode=WAL")
        db.execute(f"PRAGMA synchronous={self.synchronous}")
        db.execute(f"PRAGMA busy_timeout={10000 if wait else 0}")
        db.execute(f"PRAGMA cache_size=-{CACHE_KIB}")
        if not memory:
            db.execute("PRAGMA wal_autocheckpoint=0")
        return db

    async def close(self) -> None:
        """Commit what is queued and close the connections."""
        if self._writer is not None:
            if isinstance(self._writer, LoopWriter):
                self._writer.stop()
            else:
                await asyncio.to_thread(self._writer.stop)
            self._writer = None
        if self._checkpointer is not None:
            await asyncio.to_thread(self._checkpointer.stop)
            self._checkpointer = None
        if self._db is not None:
            self._db.close()
            self._db = None

    async def _write(self, write: Write) -> None:
        if self._writer is not None:
            await self._writer.write(write)
            return
        (result,) = apply_writes(self.db, [write])
        if result is not None:
            raise result

    def stats(self) -> dict[str, float]:
        """This process's commit and checkpoint counters (``/metrics``): batches and writes
        committed, times and seconds a batch waited for another process's write lock, passive
        checkpoints and WAL restarts."""
        writer, checkpointer = self._writer, self._checkpointer
        return {
            "commit_batches_total": float(getattr(writer, "batches", 0)),
            "commit_writes_total": float(getattr(writer, "writes", 0)),
            "write_lock_busy_total": float(getattr(writer, "busy_retries", 0)),
            "write_lock_wait_seconds_total": float(getattr(writer, "busy_seconds", 0.0)),
            "checkpoints_total": float(getattr(checkpointer, "passive", 0)),
            "wal_restarts_total": float(getattr(checkpointer, "restarts", 0)),
        }

    @property
    def db(self) -> sqlite3.Connection:
        if self._db is None:
            raise WireError("store-unavailable", "the SQLite store is not open")
        return self._db

    async def ping(self) -> bool:
        """True when a query runs."""
        try:
            self.db.execute("SELECT 1").fetchone()
        except (sqlite3.Error, WireError):
            return False
        return True

    def lock(self, session: str) -> AbstractAsyncContextManager[None]:
        """This process's lock for one session."""
        return self._locks.hold(session)

    # -- sessions --------------------------------------------------------------------------
    async def create(self, session: str, owner: str, state: Mapping[str, Any]) -> None:
        """Insert a new session."""
        self.db  # noqa: B018 - store-unavailable when not open
        await self._write(
            Write(
                session,
                dumps(state),
                int(not state.get("closed")),
                new_version=state["version"],
                owner=owner,
                created=time.time(),
            )
        )

    async def load(self, session: str) -> dict[str, Any] | None:
        """The stored state, or None."""
        with _errors():
            row = self.db.execute("SELECT state FROM sessions WHERE id = ?", (session,)).fetchone()
        return None if row is None else dict(loads(row[0]))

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
        """State, turn record, log lines, event and kept live messages in one transaction
        (with the other steps waiting), if the version still holds; returns once committed."""
        self.db  # noqa: B018 - store-unavailable when not open
        await self._write(
            Write(
                session,
                dumps(state),
                int(not state.get("closed")),
                version=version,
                new_version=state["version"],
                turn=None if turn is None else (turn[0], dumps(turn[1])),
                log=log,
                event=event,
                outbox=[(session, seq, text) for seq, text in kept],
            )
        )

    async def keep(self, changes: Sequence[OutboxChange]) -> None:
        """Keep or forget live-channel messages (see ``Store.keep``), in one write."""
        if changes:
            self.db  # noqa: B018 - store-unavailable when not open
            await self._write(Write("", None, 0, outbox=list(changes)))

    async def kept(self, session: str, after: int) -> list[tuple[int, str]]:
        """The session's kept messages numbered above ``after``."""
        with _errors():
            rows = self.db.execute(
                "SELECT seq, message FROM outbox WHERE session = ? AND seq > ? ORDER BY seq",
                (session, after),
            ).fetchall()
        return [(int(seq), str(text)) for seq, text in rows]

    async def note_inputs(self, changes: Sequence[tuple[str, str]]) -> None:
        """Each session's open-turn inputs (table ``inputs``), in one write."""
        if changes:
            self.db  # noqa: B018 - store-unavailable when not open
            await self._write(Write("", None, 0, inputs=list(changes)))

    async def inputs(self, session: str) -> str | None:
        """The session's last noted open-turn inputs."""
        with _errors():
            row = self.db.execute(
                "SELECT record FROM inputs WHERE session = ?", (session,)
            ).fetchone()
        return None if row is None else str(row[0])

    async def publish(self, event: str) -> None:
        """Relay one event (JSON) to every process's watchers (through the ``events`` table)."""
        with contextlib.suppress(WireError):  # an event is not worth failing a request for
            await self._write(Write("", None, 0, event=event))

    async def listen(self, every: float = 0.2) -> AsyncIterator[dict[str, Any]]:
        """Every event committed from now on, by any process on this file (polled)."""
        with _errors():
            row = self.db.execute("SELECT coalesce(max(id), 0) FROM events").fetchone()
        last, version = int(row[0]), None
        while True:
            await asyncio.sleep(every)
            try:
                seen = self.db.execute("PRAGMA data_version").fetchone()[0]
                if seen == version:
                    continue
                version = seen
                rows = self.db.execute(
                    "SELECT id, line FROM events WHERE id > ? ORDER BY id LIMIT 1000", (last,)
                ).fetchall()
            except (sqlite3.Error, WireError):
                continue
            if len(rows) == 1000:
                version = None  # more to read next time
            for ident, line in rows:
                last = ident
                with contextlib.suppress(ValueError):
                    item = loads(line)
                    if isinstance(item, dict):
                        yield item

    async def turn(self, session: str, turn: int) -> dict[str, Any] | None:
        """A completed turn's record."""
        with _errors():
            row = self.db.execute(
                "SELECT record FROM turns WHERE session = ? AND turn = ?", (session, turn)
            ).fetchone()
        return None if row is None else dict(loads(row[0]))

    async def log(self, session: str) -> list[str]:
        """The session's log lines in order."""
        with _errors():
            rows = self.db.execute(
                "SELECT line FROM log WHERE session = ? ORDER BY id", (session,)
            ).fetchall()
        return [row[0] for row in rows]

    async def sessions(self, owner: str | None) -> list[dict[str, Any]]:
        """States of one owner's sessions, or of all."""
        with _errors():
            if owner is None:
                rows = self.db.execute("SELECT state FROM sessions ORDER BY created").fetchall()
            else:
                rows = self.db.execute(
                    "SELECT state FROM sessions WHERE owner = ? ORDER BY created", (owner,)
                ).fetchall()
        return [dict(loads(row[0])) for row in rows]

    async def open_sessions(self) -> int:
        """Sessions not closed."""
        with _errors():
            row = self.db.execute("SELECT count(*) FROM sessions WHERE open = 1").fetchone()
        return int(row[0])

    # -- principals ------------------------------------------------------------------------
    async def add_principal(self, name: str, role: str, token_hash: str) -> None:
        """Add (or re-add a revoked) robot or operator."""
        db = self.db
        with _errors():
            db.execute("BEGIN IMMEDIATE")
            try:
                row = db.execute(
                    "SELECT revoked FROM principals WHERE name = ?", (name,)
                ).fetchone()
                if row is not None and row[0] is None:
                    raise InputError(f"`{name}` already has a token; `robots revoke {name}` first")
                db.execute(
                    "INSERT OR REPLACE INTO principals (name, role, token_hash, created, revoked)"
                    " VALUES (?, ?, ?, ?, NULL)",
                    (name, role, token_hash, time.time()),
                )
            except BaseException:
                db.execute("ROLLBACK")
                raise
            db.execute("COMMIT")

    async def principal(self, token_hash: str) -> tuple[str, Principal] | None:
        """The active principal with this token hash."""
        with _errors():
            row = self.db.execute(
                "SELECT token_hash, name, role FROM principals "
                "WHERE token_hash = ? AND revoked IS NULL",
                (token_hash,),
            ).fetchone()
        return None if row is None else (row[0], Principal(row[1], row[2]))

    async def principals(self) -> list[dict[str, Any]]:
        """Every principal, without hashes."""
        with _errors():
            rows = self.db.execute(
                "SELECT name, role, created, revoked FROM principals ORDER BY name"
            ).fetchall()
        return [{"name": n, "role": r, "created": c, "revoked": v} for n, r, c, v in rows]

    async def revoke(self, name: str) -> bool:
        """Revoke and forget the hash."""
        with _errors():
            changed = self.db.execute(
                "UPDATE principals SET revoked = ?, token_hash = NULL "
                "WHERE name = ? AND revoked IS NULL",
                (time.time(), name),
            ).rowcount
        return bool(changed)


def _create_private(path: Path) -> None:
    """Create the file (and its folder) readable by its owner only: it holds what people said."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists():
        os.close(os.open(path, os.O_CREAT | os.O_WRONLY, 0o600))


@contextlib.contextmanager
def _errors() -> Any:
    """SQLite's operational errors (a locked or broken file) as ``store-unavailable``."""
    try:
        yield
    except sqlite3.IntegrityError as exc:
        raise Conflict(str(exc)) from None
    except sqlite3.Error as exc:
        raise WireError("store-unavailable", f"the SQLite store failed: {exc}") from None
