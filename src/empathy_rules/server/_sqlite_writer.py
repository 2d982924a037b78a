"""Group commit for the SQLite store: one writer thread, one transaction for many steps.

Each step's write (a new session, or a version-checked state with its turn record, log lines
and event) is queued with a future; the writer thread takes every write waiting, runs each in
its own savepoint inside one ``BEGIN IMMEDIATE … COMMIT`` and then resolves the futures, so a
step's ``await`` returns only once its rows are committed (the reply is still sent after the
commit). A step whose version no longer holds is rolled back to its savepoint alone
(:class:`Conflict`); the others commit. SQLite releases the GIL while it works, so the event
loop goes on serving sockets during the commit and the WAL checkpoints (the fsyncs) that used
to stall it.
"""

from __future__ import annotations

import asyncio
import contextlib
import queue
import sqlite3
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from empathy_rules.server._errors import Conflict, WireError
from empathy_rules.server._kept import KEPT

__all__ = ["EVENTS_KEPT", "GroupWriter", "Write", "apply_writes"]

BATCH = 256
"""Most writes in one transaction."""
EVENTS_KEPT = 10_000
"""Relayed events kept in the ``events`` table for other processes' watchers."""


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


def apply_writes(db: sqlite3.Connection, writes: Sequence[Write]) -> list[BaseException | None]:
    """Run ``writes`` in one transaction, each in its own savepoint: per write, None when it
    committed or the exception that rolled it back. A failed ``BEGIN``/``COMMIT`` fails all."""
    try:
        db.execute("BEGIN IMMEDIATE")
    except sqlite3.Error as exc:
        return [_unavailable(exc) for _ in writes]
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
    try:
        db.execute("COMMIT")
    except sqlite3.Error as exc:
        with contextlib.suppress(sqlite3.Error):
            db.execute("ROLLBACK")
        return [_unavailable(exc) for _ in writes]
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
        if any(w.event is not None for w in batch) and self.batches % 512 == 0:
            with contextlib.suppress(sqlite3.Error):
                db.execute(
                    "DELETE FROM events WHERE id <= (SELECT max(id) FROM events) - ?",
                    (EVENTS_KEPT,),
                )
        by_loop: dict[asyncio.AbstractEventLoop, list[tuple[Write, BaseException | None]]] = {}
        for write, result in zip(batch, results, strict=True):
            if write.loop is not None:
                by_loop.setdefault(write.loop, []).append((write, result))
        for loop, done in by_loop.items():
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
