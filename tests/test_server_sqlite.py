"""The SQLite store's writers: the loop's group commit waits for another process's write lock
without stalling the loop; the writer thread (synchronous=FULL); the WAL checkpointer."""

from __future__ import annotations

import asyncio
import sqlite3
import time
from pathlib import Path

from empathy_rules.server import open_store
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
