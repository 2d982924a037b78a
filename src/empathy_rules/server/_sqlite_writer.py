"""Group commit for the SQLite store: one transaction for every step an event-loop turn made.

Each step's write (a new session, or a version-checked state with its turn record, log lines
and event) is queued with a future. :class:`LoopWriter` (the default) takes every write waiting
at the end of the loop's iteration and runs each in its own savepoint inside one ``BEGIN
IMMEDIATE … COMMIT`` *on the loop's thread*, then resolves the futures, so a step's ``await``
returns only once its rows are committed (the reply is still sent after the commit). A step
whose version no longer holds is rolled back to its savepoint alone (:class:`Conflict`); the
others commit.

Why on the loop's thread: with ``synchronous=NORMAL`` a WAL commit is a few ``write()`` calls
(no fsync), tens of µs for a batch. A writer thread needs the GIL back after every statement,
and a busy loop gives it up only every switch interval (5 ms), so a batch of a few steps held
SQLite's write lock for 15-40 ms (p99) while waiting for its own process's GIL, and a second
server process on the file waited for that lock in turn. The write lock is taken without
waiting (``busy_timeout`` 0): when another process holds it, the batch is tried again 0.5-4 ms
later on a timer, the loop serving sockets meanwhile and new steps joining the batch.

The slow part of WAL, the checkpoint (copying the WAL into the database, two fsyncs), is taken
out of the commits (``wal_autocheckpoint`` 0) and run by a :class:`Checkpointer` thread on its
own connection: a passive checkpoint every 0.25 s, and a restarting one (which resets the WAL
to its start) once the WAL holds more than ``WAL_FRAMES`` pages.

:class:`GroupWriter` (a writer thread, used for ``synchronous=FULL``/``EXTRA``, where each
commit fsyncs and must not stall the loop) runs the same transactions on its own thread.
"""

from __future__ import annotations

import asyncio
import contextlib
import queue
import sqlite3
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from empathy_rules.server._errors import Conflict, WireError
from empathy_rules.server._kept import KEPT

__all__ = ["EVENTS_KEPT", "Checkpointer", "GroupWriter", "LoopWriter", "Write", "apply_writes"]

BATCH = 256
"""Most writes in one transaction."""
EVENTS_KEPT = 10_000
"""Relayed events kept in the ``events`` table for other processes' watchers."""
BUSY_FOR = 10.0
"""Seconds a batch waits for another process's write lock before it fails."""
WAL_FRAMES = 32768
"""WAL pages (4 KiB: 128 MiB) above which the checkpointer resets the WAL to its start. The
reset (``RESTART``) holds the write lock while it copies what the last passive checkpoint
left and fsyncs: ~40 ms with no commit at load. Passive checkpoints never let a busy WAL
restart by themselves (a commit always lands while they copy), so this bounds the file and
sets how often that stall comes: at 4,096 pages every ~2 s under 500 steps/s, now every ~15 s."""

RESTART_TAIL = 32
"""WAL pages a restart may find not yet copied (see :meth:`Checkpointer._restart`)."""
RESTART_PASSES = 4
"""Passive checkpoints at most before a restart, to bring what is left down to that."""


@dataclass
class Write:
    """One step's rows: a new session (``version`` None), a version-checked update, or only
    an event to relay (``state`` None)."""

    session: str
    state: str | None
    open: int
    version: int | None = None
    new_version: int = 1
    owner: str = ""
    created: float = 0.0
    turn: tuple[int, str] | None = None
    log: Sequence[str] = ()
    event: str | None = None
    outbox: Sequence[tuple[str, int, str | None]] = ()
    """Changes to the kept live messages (see ``Store.keep``): alone (``state`` None) or
    committed with a step."""
    inputs: Sequence[tuple[str, str]] = ()
    """Open-turn inputs to remember (see ``Store.note_inputs``), with ``state`` None."""
    future: asyncio.Future[None] | None = field(default=None, repr=False)
    loop: asyncio.AbstractEventLoop | None = field(default=None, repr=False)


def _apply_one(db: sqlite3.Connection, write: Write) -> None:
    if write.state is None:
        if write.event is not None:
            db.execute("INSERT INTO events (line) VALUES (?)", (write.event,))
        _apply_outbox(db, write.outbox)
        db.executemany(
            "INSERT OR REPLACE INTO inputs (session, record) VALUES (?, ?)", write.inputs
        )
        return
    if write.version is None:
        db.execute(
            "INSERT INTO sessions (id, owner, open, version, created, state) "
            "VALUES (?, ?, ?, ?, ?, ?)",
            (write.session, write.owner, write.open, write.new_version, write.created,
             write.state),
        )  # fmt: skip
        return
    changed = db.execute(
        "UPDATE sessions SET state = ?, version = ?, open = ? WHERE id = ? AND version = ?",
        (write.state, write.new_version, write.open, write.session, write.version),
    ).rowcount
    if changed != 1:
        raise Conflict(write.session)
    if write.turn is not None:
        db.execute(
            "INSERT INTO turns (session, turn, record) VALUES (?, ?, ?)",
            (write.session, write.turn[0], write.turn[1]),
        )
    if write.log:
        db.executemany(
            "INSERT INTO log (session, line) VALUES (?, ?)",
            [(write.session, line) for line in write.log],
        )
    if write.event is not None:
        db.execute("INSERT INTO events (line) VALUES (?)", (write.event,))
    _apply_outbox(db, write.outbox)  # the live messages sent with this step, kept with it


def _apply_outbox(db: sqlite3.Connection, changes: Sequence[tuple[str, int, str | None]]) -> None:
    for session, seq, text in changes:
        if text is None:
            db.execute("DELETE FROM outbox WHERE session = ? AND seq <= ?", (session, seq))
            continue
        db.execute(
            "INSERT OR REPLACE INTO outbox (session, seq, message) VALUES (?, ?, ?)",
            (session, seq, text),
        )
        if seq % 64 == 0:  # now and then: only the newest KEPT of a session stay
            db.execute("DELETE FROM outbox WHERE session = ? AND seq <= ?", (session, seq - KEPT))


def apply_writes(
    db: sqlite3.Connection, writes: Sequence[Write], *, begun: bool = False
) -> list[BaseException | None]:
    """Run ``writes`` in one transaction, each as if in its own savepoint: per write, None
    when it committed or the exception that rolled it back. A failed ``BEGIN``/``COMMIT``
    fails all. ``begun``: the caller has run ``BEGIN IMMEDIATE`` already.

    The usual batch fails nowhere, so it runs under one savepoint; only when a write fails
    is that rolled back and the batch run again with a savepoint per write (two statements
    a write saved: ~2% of a turn's server CPU)."""
    try:
        if not begun:
            db.execute("BEGIN IMMEDIATE")
    except sqlite3.Error as exc:
        return [_unavailable(exc) for _ in writes]
    if len(writes) > 1:
        db.execute("SAVEPOINT batch")
        try:
            for write in writes:
                _apply_one(db, write)
        except (Conflict, sqlite3.Error):
            db.execute("ROLLBACK TO batch")
            db.execute("RELEASE batch")
            results = _each_in_savepoint(db, writes)
        else:
            db.execute("RELEASE batch")
            results = [None for _ in writes]
    else:
        results = _each_in_savepoint(db, writes)
    try:
        db.execute("COMMIT")
    except sqlite3.Error as exc:
        with contextlib.suppress(sqlite3.Error):
            db.execute("ROLLBACK")
        return [_unavailable(exc) for _ in writes]
    return results


def _each_in_savepoint(
    db: sqlite3.Connection, writes: Sequence[Write]
) -> list[BaseException | None]:
    results: list[BaseException | None] = []
    for write in writes:
        db.execute("SAVEPOINT step")
        try:
            _apply_one(db, write)
        except (Conflict, sqlite3.IntegrityError) as exc:
            db.execute("ROLLBACK TO step")
            results.append(exc if isinstance(exc, Conflict) else Conflict(str(exc)))
        except sqlite3.Error as exc:
            db.execute("ROLLBACK TO step")
            results.append(_unavailable(exc))
        else:
            results.append(None)
        db.execute("RELEASE step")
    return results


def _unavailable(exc: sqlite3.Error) -> WireError:
    return WireError("store-unavailable", f"the SQLite store failed: {exc}")


class GroupWriter:
    """The writer thread of one SQLite file (its own connection)."""

    def __init__(self, connect: Callable[[], sqlite3.Connection]) -> None:
        self._connect = connect
        self._queue: queue.SimpleQueue[list[Write] | None] = queue.SimpleQueue()
        self._thread = threading.Thread(target=self._run, name="sqlite-writer", daemon=True)
        self._thread.start()
        self._gathered: list[Write] = []
        self._gathering = threading.Lock()
        """Orders the hand-over when event loops in several threads share the store (tests)."""
        self.batches = 0
        self.writes = 0

    async def write(self, write: Write) -> None:
        """Queue ``write`` and wait until it is committed (or raise why it was not).

        The writes of one event-loop iteration go to the thread together (one wake-up of the
        thread, one hand-over of the GIL, instead of one per step)."""
        loop = asyncio.get_running_loop()
        write.loop, write.future = loop, loop.create_future()
        with self._gathering:
            if not self._gathered:
                loop.call_soon(self._hand_over)
            self._gathered.append(write)
        await write.future

    def _hand_over(self) -> None:
        with self._gathering:
            gathered, self._gathered = self._gathered, []
        if gathered:
            self._queue.put(gathered)

    def stop(self) -> None:
        """Commit what is queued, then end the thread."""
        self._queue.put(None)
        self._thread.join(30.0)

    def _run(self) -> None:
        db = self._connect()
        try:
            while True:
                first = self._queue.get()
                if first is None:
                    return
                batch, stop = list(first), False
                while len(batch) < BATCH:
                    try:
                        more = self._queue.get_nowait()
                    except queue.Empty:
                        break
                    if more is None:
                        stop = True
                        break
                    batch.extend(more)
                self._commit(db, batch)
                if stop:
                    return
        finally:
            db.close()

    def _commit(self, db: sqlite3.Connection, batch: list[Write]) -> None:
        results = apply_writes(db, batch)
        self.batches += 1
        self.writes += len(batch)
        _hand_back(batch, results, None)


def _hand_back(
    batch: Sequence[Write],
    results: Sequence[BaseException | None],
    here: asyncio.AbstractEventLoop | None,
) -> None:
    """Resolve each write's future: at once on the loop ``here``, through its own loop's
    thread-safe call otherwise."""
    by_loop: dict[asyncio.AbstractEventLoop, list[tuple[Write, BaseException | None]]] = {}
    for write, result in zip(batch, results, strict=True):
        if write.loop is not None:
            by_loop.setdefault(write.loop, []).append((write, result))
    for loop, done in by_loop.items():
        if loop is here:
            _resolve(done)
            continue
        with contextlib.suppress(RuntimeError):  # the loop has closed: nobody waits
            loop.call_soon_threadsafe(_resolve, done)


def _resolve(done: list[tuple[Write, BaseException | None]]) -> None:
    for write, result in done:
        future = write.future
        if future is None or future.done():
            continue
        if result is None:
            future.set_result(None)
        else:
            future.set_exception(result)


def _busy(exc: sqlite3.Error) -> bool:
    return getattr(exc, "sqlite_errorcode", None) in (sqlite3.SQLITE_BUSY, sqlite3.SQLITE_LOCKED)


class LoopWriter:
    """Group commit on the event loop's thread (see the module's text); ``db`` is its own
    connection, opened with ``busy_timeout`` 0 and ``wal_autocheckpoint`` 0."""

    def __init__(self, db: sqlite3.Connection) -> None:
        self._db = db
        self._gathered: list[Write] = []
        self._scheduled = False
        self._mutex = threading.Lock()
        """Orders the batches when event loops in several threads share the store (tests)."""
        self.batches = 0
        self.writes = 0
        self.busy_retries = 0
        """Times a batch found another process holding the write lock."""
        self.busy_seconds = 0.0
        """Time batches waited for another process's write lock, in all."""

    async def write(self, write: Write) -> None:
        """Queue ``write`` and wait until it is committed (or raise why it was not)."""
        loop = asyncio.get_running_loop()
        write.loop, write.future = loop, loop.create_future()
        with self._mutex:
            self._gathered.append(write)
            schedule, self._scheduled = not self._scheduled, True
        if schedule:
            loop.call_soon(self._flush, loop, 0.0, 0)
        await write.future

    def _flush(self, loop: asyncio.AbstractEventLoop, since: float, tries: int) -> None:
        """Commit every write gathered, or (the lock is another process's) try again soon."""
        with self._mutex:
            batch, self._gathered = self._gathered, []
            if not batch:
                self._scheduled = False
                return
            try:
                self._db.execute("BEGIN IMMEDIATE")
            except sqlite3.Error as exc:
                if _busy(exc) and (tries == 0 or time.monotonic() - since < BUSY_FOR):
                    self._gathered[:0] = batch  # the oldest first, the newest join them
                    self.busy_retries += 1
                    since = since or time.monotonic()
                    loop.call_later(min(0.004, 0.0005 * 2**tries), self._flush, loop, since,
                                    tries + 1)  # fmt: skip
                    return
                results: list[BaseException | None] = [_unavailable(exc) for _ in batch]
            else:
                results = apply_writes(self._db, batch, begun=True)
            if since:
                self.busy_seconds += time.monotonic() - since
            self._scheduled = False
            self.batches += 1
            self.writes += len(batch)
        _hand_back(batch, results, loop)

    def stop(self) -> None:
        """Commit what is gathered (the loop may be gone), then close the connection."""
        with self._mutex:
            batch, self._gathered = self._gathered, []
        if batch:
            _hand_back(batch, apply_writes(self._db, batch), None)
        self._db.close()


class Checkpointer:
    """The WAL's checkpoints, on a thread of their own (its own connection): passive every
    ``every`` seconds, restarting once the WAL holds more than ``frames`` pages; and every
    fourth pass the ``events`` table trimmed to its newest ``events`` rows (a delete of a
    second's relayed events frees hundreds of pages: not a thing to do inside a commit)."""

    def __init__(
        self,
        connect: Callable[[], sqlite3.Connection],
        every: float = 0.25,
        frames: int = WAL_FRAMES,
        events: int = EVENTS_KEPT,
    ) -> None:
        self._connect, self.every, self.frames, self.events = connect, every, frames, events
        self._stop = threading.Event()
        self.passive = 0
        self.restarts = 0
        self._thread = threading.Thread(target=self._run, name="sqlite-checkpoint", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        db = self._connect()
        passes = 0
        try:
            while not self._stop.wait(self.every):
                passes += 1
                with contextlib.suppress(sqlite3.Error):
                    row = db.execute("PRAGMA wal_checkpoint(PASSIVE)").fetchone()
                    self.passive += 1
                    if int(row[1]) > self.frames:
                        self._restart(db, row)
                if passes % 4 == 0:
                    with contextlib.suppress(sqlite3.Error):  # the table may not exist yet
                        db.execute(
                            "DELETE FROM events WHERE id <= (SELECT max(id) FROM events) - ?",
                            (self.events,),
                        )
        finally:
            db.close()

    def _restart(self, db: sqlite3.Connection, row: Sequence[int]) -> None:
        """Reset the WAL to its start. The reset holds the write lock while it copies what
        the passive checkpoints left and fsyncs (an fsync here takes 4 ms with a few pages
        dirty, 25-50 ms with hundreds), so passive ones (no lock) first copy until at most
        :data:`RESTART_TAIL` pages are left."""
        for _ in range(RESTART_PASSES):
            if int(row[1]) - int(row[2]) <= RESTART_TAIL:
                break
            row = db.execute("PRAGMA wal_checkpoint(PASSIVE)").fetchone()
            self.passive += 1
        db.execute("PRAGMA wal_checkpoint(RESTART)").fetchone()
        self.restarts += 1

    def stop(self) -> None:
        """End the thread (after the checkpoint it may be running)."""
        self._stop.set()
        self._thread.join(30.0)
