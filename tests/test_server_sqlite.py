"""The SQLite store's writers: the loop's group commit waits for another process's write lock
without stalling the loop; the writer thread (synchronous=FULL); the WAL checkpointer."""

from __future__ import annotations

import asyncio
import contextlib
import os
import signal
import sqlite3
import time
from pathlib import Path

import pytest

from empathy_rules.server import Conflict, open_store
from empathy_rules.server._sqlite import SqliteStore
from empathy_rules.server._sqlite_writer import Checkpointer


def test_a_commit_waits_for_another_writer_and_the_loop_goes_on(tmp_path: Path) -> None:
    path = tmp_path / "store.sqlite3"

    async def run() -> None:
        store = open_store(f"sqlite:///{path}")
        await store.open()
        other = sqlite3.connect(path, isolation_level=None)
        try:
            state = {"id": "s-1", "version": 1, "closed": False, "n": 0}
            await store.create("s-1", "r1", state)
            other.execute("BEGIN IMMEDIATE")  # another process holds the write lock
            commit = asyncio.create_task(
                store.commit("s-1", 1, {**state, "version": 2, "n": 1}, log=["a"])
            )
            ticks = 0
            for _ in range(20):  # the loop keeps running while the commit waits
                await asyncio.sleep(0.005)
                ticks += 1
            assert not commit.done() and ticks == 20
            other.execute("COMMIT")
            await asyncio.wait_for(commit, 10)
            loaded = await store.load("s-1")
            assert loaded is not None and loaded["n"] == 1
            assert await store.log("s-1") == ["a"]
        finally:
            other.close()
            await store.close()

    asyncio.run(run())


def test_the_fsync_per_commit_store_commits_on_its_thread(tmp_path: Path) -> None:
    async def run() -> None:
        url = f"sqlite:///{tmp_path / 'full.sqlite3'}?synchronous=FULL"
        store = SqliteStore(url)
        await store.open()
        try:
            state = {"id": "s-1", "version": 1, "closed": False}
            await store.create("s-1", "r1", state)
            await asyncio.gather(
                store.commit("s-1", 1, {**state, "version": 2}, log=["a", "b"]),
                store.publish('{"x": 1}'),
            )
            assert await store.log("s-1") == ["a", "b"]
        finally:
            await store.close()
        again = open_store(url)
        await again.open()
        try:
            assert await again.log("s-1") == ["a", "b"]
        finally:
            await again.close()

    asyncio.run(run())


def test_the_checkpointer_keeps_the_wal_short(tmp_path: Path) -> None:
    path = tmp_path / "wal.sqlite3"

    def connect() -> sqlite3.Connection:
        db = sqlite3.connect(path, isolation_level=None, check_same_thread=False, timeout=10)
        db.execute("PRAGMA journal_mode=WAL")
        db.execute("PRAGMA wal_autocheckpoint=0")
        return db

    db = connect()
    db.execute("CREATE TABLE t (x TEXT)")
    checkpointer = Checkpointer(connect, every=0.01, frames=32)
    try:
        for _ in range(400):  # a page or more a commit: far over 32 pages without restarts
            db.execute("INSERT INTO t VALUES (?)", ("x" * 5000,))
        for _ in range(500):
            if checkpointer.restarts:
                break
            time.sleep(0.01)  # the checkpointer's thread runs meanwhile
        assert checkpointer.restarts >= 1
        db.execute("INSERT INTO t VALUES ('y')")  # the first write after a restart rewinds
        _busy, frames, _done = db.execute("PRAGMA wal_checkpoint(PASSIVE)").fetchone()
        assert frames < 400
        assert db.execute("SELECT count(*) FROM t").fetchone()[0] == 401
    finally:
        checkpointer.stop()
        db.close()


OLD_TABLES = """
CREATE TABLE turns (
    session TEXT NOT NULL, turn INTEGER NOT NULL, record TEXT NOT NULL,
    PRIMARY KEY (session, turn)) WITHOUT ROWID;
CREATE TABLE outbox (
    session TEXT NOT NULL, seq INTEGER NOT NULL, message TEXT NOT NULL,
    PRIMARY KEY (session, seq)) WITHOUT ROWID;
"""


@pytest.mark.parametrize("made_before", [False, True])
def test_turns_and_kept_messages_on_either_table_layout(tmp_path: Path, made_before: bool) -> None:
    """A store file made before the rowid layout of ``turns``/``outbox`` works as it is."""
    path = tmp_path / "store.sqlite3"
    if made_before:
        with contextlib.closing(sqlite3.connect(path)) as db:
            db.executescript(OLD_TABLES)

    async def run() -> None:
        store = open_store(f"sqlite:///{path}")
        await store.open()
        try:
            state = {"id": "s-1", "version": 1, "closed": False}
            await store.create("s-1", "r1", state)
            await store.commit("s-1", 1, {**state, "version": 2}, turn=(1, {"reply": "a"}),
                               kept=[(1, "m1"), (2, "m2")])  # fmt: skip
            with pytest.raises(Conflict):  # the same turn twice is refused, as before
                await store.commit("s-1", 2, {**state, "version": 3}, turn=(1, {"reply": "b"}))
            await store.keep([("s-1", 1, None), ("s-1", 3, "m3")])
            assert await store.turn("s-1", 1) == {"reply": "a"}
            assert await store.turn("s-1", 2) is None
            assert await store.kept("s-1", 0) == [(2, "m2"), (3, "m3")]
            loaded = await store.load("s-1")
            assert loaded is not None and loaded["version"] == 2
        finally:
            await store.close()

    asyncio.run(run())
    with contextlib.closing(sqlite3.connect(path)) as db:
        (sql,) = db.execute("SELECT sql FROM sqlite_master WHERE name = 'turns'").fetchone()
    assert ("WITHOUT ROWID" in sql) == made_before


@pytest.mark.slow
def test_two_processes_writing_one_file_then_kill_9_log_every_reply_once(tmp_path: Path) -> None:
    """Two servers on one SQLite file commit at once (each waits for the other's write lock);
    one is killed mid-run. Every reply a robot received is in its log, and no component twice."""
    httpx = pytest.importorskip("httpx")
    pytest.importorskip("uvicorn")
    from tests.server_support import Uvicorn, add_principals
    from tests.test_server_faults import Robot, _exactly_once, _log

    store = f"sqlite:///{tmp_path / 'two.sqlite3'}"
    tokens = add_principals(store, r1="robot")
    servers = [Uvicorn(store), Uvicorn(store)]
    for server in servers:
        server.start()
    try:
        robots = []
        for i in range(6):
            base = servers[i % 2].url
            with httpx.Client(base_url=base, headers={"Authorization": f"Bearer {tokens['r1']}"},
                              timeout=10) as client:  # fmt: skip
                sid = client.post("/v1/sessions", json={"seed": i}).json()["session"]
            robots.append(Robot(base, tokens["r1"], sid))
        for robot in robots:
            robot.start()
        time.sleep(1.5)
        servers[0].kill(signal.SIGKILL)  # mid-turn for its robots; the other process goes on
        time.sleep(0.3)
        for robot in robots:
            robot.stop.set()
            robot.join(10)
        for robot in robots:
            done = _exactly_once(_log(servers[1].url, tokens["r1"], robot.sid))
            assert set(robot.received) <= done
            assert robot.received  # every robot played turns on both processes' commits
    finally:
        for server in servers:
            server.kill(signal.SIGTERM)


def test_the_checkpointer_keeps_only_the_newest_relayed_events(tmp_path: Path) -> None:
    path = tmp_path / "events.sqlite3"

    async def run() -> None:
        store = SqliteStore(f"sqlite:///{path}")
        await store.open()
        try:
            for i in range(60):
                await store.publish(f'{{"n": {i}}}')
        finally:
            await store.close()

    asyncio.run(run())

    def connect() -> sqlite3.Connection:
        return sqlite3.connect(path, isolation_level=None, check_same_thread=False, timeout=10)

    checkpointer = Checkpointer(connect, every=0.01, events=10)
    try:
        with contextlib.closing(connect()) as db:
            for _ in range(500):
                if db.execute("SELECT count(*) FROM events").fetchone()[0] <= 10:
                    break
                time.sleep(0.01)
            lines = [row[0] for row in db.execute("SELECT line FROM events ORDER BY id")]
    finally:
        checkpointer.stop()
    assert lines == [f'{{"n": {i}}}' for i in range(50, 60)]


def test_metrics_count_the_sqlite_commits_of_this_process(tmp_path: Path) -> None:
    pytest.importorskip("starlette")
    from tests.server_support import site

    with site(tmp_path) as web:
        sid = web.session()
        web.post(f"/v1/sessions/{sid}/ask", {"question": "REQUEST/TOUCH/HEAD"})
        text = web.get("/metrics", "op").text
    counts = {
        line.split("{")[0]: float(line.rsplit(" ", 1)[1])
        for line in text.splitlines()
        if line.startswith("empathy_rules_sqlite_") and f'process="{os.getpid()}"' in line
    }
    assert counts["empathy_rules_sqlite_commit_writes_total"] >= 2  # the session, the ask
    assert counts["empathy_rules_sqlite_commit_batches_total"] >= 1
    assert counts["empathy_rules_sqlite_write_lock_wait_seconds_total"] >= 0


def test_a_failing_write_in_a_batch_rolls_back_alone(tmp_path: Path) -> None:
    """One transaction for a batch: a stale write and a repeated turn fail by themselves, the
    others commit with all their rows."""
    path = tmp_path / "store.sqlite3"

    async def run() -> None:
        store = open_store(f"sqlite:///{path}")
        await store.open()
        try:
            states = {s: {"id": s, "version": 1, "closed": False} for s in ("a", "b", "c", "d")}
            for session, state in states.items():
                await store.create(session, "r1", state)
            await store.commit("d", 1, {**states["d"], "version": 2}, turn=(1, {"reply": "d"}))
            results = await asyncio.gather(  # one loop iteration: one batch
                store.commit("a", 1, {**states["a"], "version": 2}, log=["a1"], turn=(1, {})),
                store.commit("b", 7, {**states["b"], "version": 8}, log=["b1"]),  # stale
                store.commit("c", 1, {**states["c"], "version": 2}, log=["c1"], kept=[(1, "m")]),
                store.commit("d", 2, {**states["d"], "version": 3}, turn=(1, {"reply": "x"})),
                return_exceptions=True,
            )
            assert [type(r).__name__ for r in results] == ["NoneType", "Conflict", "NoneType",
                                                           "Conflict"]  # fmt: skip
            assert [(await store.load(s) or {})["version"] for s in "abcd"] == [2, 1, 2, 2]
            assert await store.log("a") == ["a1"] and await store.log("b") == []
            assert await store.log("c") == ["c1"] and await store.kept("c", 0) == [(1, "m")]
            assert await store.turn("d", 1) == {"reply": "d"}
        finally:
            await store.close()

    asyncio.run(run())


def test_a_session_lock_orders_its_holders_and_is_dropped_when_free() -> None:
    from empathy_rules.server._sqlite import LocalLocks

    async def run() -> None:
        locks, inside, order = LocalLocks(), [], []

        async def hold(name: str, key: str) -> None:
            async with locks.hold(key):
                inside.append(key)
                try:
                    assert inside.count(key) == 1  # one holder of a key at a time
                    await asyncio.sleep(0.001)
                    order.append(name)
                finally:
                    inside.remove(key)

        first = asyncio.create_task(hold("a1", "a"))
        await asyncio.sleep(0)  # a1 holds "a"
        waiter = asyncio.create_task(hold("cancelled", "a"))
        await asyncio.sleep(0)  # it waits for "a" ...
        waiter.cancel()  # ... and gives up
        await asyncio.gather(first, hold("b1", "b"), hold("a2", "a"))
        with contextlib.suppress(asyncio.CancelledError):
            await waiter
        assert order.index("a1") < order.index("a2") and "cancelled" not in order
        assert locks._locks == {}  # nobody holds or waits: no lock kept

    asyncio.run(run())
