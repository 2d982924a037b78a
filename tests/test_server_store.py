"""Session state round trips and the two stores: atomic, version-checked commits; locks."""

from __future__ import annotations

import asyncio
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from empathy_rules import Conversation, EmotionModel, load_default
from empathy_rules.server import (
    Conflict,
    Principal,
    SessionService,
    WireError,
    open_store,
    token_hash,
)
from empathy_rules.server._rng import SmallRandom
from tests.server_support import needs_redis, redis_server

KB = load_default()
QUESTIONS = sorted(KB.questions)


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**64),
    before=st.lists(st.sampled_from(QUESTIONS), max_size=6),
    after=st.lists(st.sampled_from(QUESTIONS), min_size=1, max_size=6),
    small=st.booleans(),
)
def test_a_restored_conversation_continues_exactly(
    seed: int, before: list[str], after: list[str], small: bool
) -> None:
    rng = SmallRandom(seed) if small else None
    original = Conversation(KB, rng=rng, seed=None if small else seed)
    for question in before:
        original.ask(question)
    state = json.loads(json.dumps(original.snapshot()))
    copy = Conversation.restore(KB, state, rng=SmallRandom() if small else None)
    for question in after:
        a, b = original.ask(question), copy.ask(question)
        assert (a.speech, a.component) == (b.speech, b.component)


@settings(max_examples=25, deadline=None)
@given(
    steps=st.lists(
        st.fixed_dictionaries(
            {
                "facing": st.booleans(),
                "pitch_variance": st.floats(0, 30000),
                "face_motion_variance": st.floats(0, 10),
            }
        ),
        min_size=1,
        max_size=40,
    ),
    cut=st.integers(0, 40),
)
def test_a_restored_emotion_model_continues_exactly(steps: list[dict[str, Any]], cut: int) -> None:
    spec = KB.section("emotion-models")["default"]
    original = EmotionModel(spec)
    for features in steps[:cut]:
        original.step(features)
    copy = EmotionModel.restore(spec, json.loads(json.dumps(original.snapshot())))
    for features in steps[cut:]:
        assert original.step(features) == copy.step(features)


@pytest.fixture(params=["sqlite", pytest.param("redis", marks=needs_redis)])
def store_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'store.sqlite3'}"
        return
    with redis_server(tmp_path) as server:
        yield server.url


def test_a_commit_is_atomic_and_version_checked(store_url: str) -> None:
    async def run() -> None:
        store = open_store(store_url)
        await store.open()
        try:
            state = {"id": "s-1", "version": 1, "closed": False, "n": 0}
            await store.create("s-1", "r1", state)
            with pytest.raises(Conflict):
                await store.create("s-1", "r1", state)
            await store.commit("s-1", 1, {**state, "version": 2, "n": 1}, log=["a", "b"],
                               turn=(1, {"reply": "x"}))  # fmt: skip
            with pytest.raises(Conflict):  # a stale writer loses and writes nothing
                await store.commit("s-1", 1, {**state, "version": 2, "n": 9}, log=["c"])
            loaded = await store.load("s-1")
            assert loaded is not None and loaded["n"] == 1
            assert await store.log("s-1") == ["a", "b"]
            assert await store.turn("s-1", 1) == {"reply": "x"}
            assert await store.turn("s-1", 2) is None
            assert await store.open_sessions() == 1
            await store.commit("s-1", 2, {**state, "version": 3, "closed": True})
            assert await store.open_sessions() == 0
            assert [s["id"] for s in await store.sessions("r1")] == ["s-1"]
            assert await store.sessions("r2") == []
            assert await store.load("nope") is None
        finally:
            await store.close()

    asyncio.run(run())


def test_principals_round_trip_and_revoke(store_url: str) -> None:
    async def run() -> None:
        store = open_store(store_url)
        await store.open()
        try:
            await store.add_principal("r1", "robot", token_hash("t1"))
            found = await store.principal(token_hash("t1"))
            assert found == (token_hash("t1"), Principal("r1", "robot"))
            assert await store.principal(token_hash("t2")) is None
            assert await store.revoke("r1") is True
            assert await store.revoke("r1") is False
            assert await store.principal(token_hash("t1")) is None
            await store.add_principal("r1", "operator", token_hash("t3"))  # re-added
            assert (await store.principals())[0]["role"] == "operator"
        finally:
            await store.close()

    asyncio.run(run())


def test_two_services_racing_on_one_turn_log_it_once(store_url: str) -> None:
    """Two server processes (two services, two connections) answer the same turn at once."""

    async def run() -> None:
        stores = [open_store(store_url), open_store(store_url)]
        for store in stores:
            await store.open()
        robot = Principal("r1", "robot")
        a, b = (SessionService(KB, store) for store in stores)
        try:
            for _round in range(10):
                sid = (await a.create(robot, {"seed": 1}))["session"]
                asked = await b.ask(robot, sid, "REQUEST/TOUCH/HEAD")
                replies = await asyncio.gather(
                    a.answer(robot, sid, asked["turn"], "Yes.", []),
                    b.answer(robot, sid, asked["turn"], "No.", []),
                )
                assert json.dumps(replies[0]) == json.dumps(replies[1])  # as on the wire
                elements = [json.loads(x)["element"] for x in await stores[0].log(sid)]
                assert elements == ["ROBOT APPROACH", "HUMAN REACTION", "ROBOT RESPONSE"]
        finally:
            for store in stores:
                await store.close()

    asyncio.run(run())


def test_a_stale_copy_in_one_process_never_decides_a_reply(store_url: str) -> None:
    """Process A remembers the state it committed; B moves the session on; A still answers right."""

    async def run() -> None:
        stores = [open_store(store_url), open_store(store_url)]
        for store in stores:
            await store.open()
        robot = Principal("r1", "robot")
        a, b = (SessionService(KB, store) for store in stores)
        try:
            sid = (await a.create(robot, {"seed": 1}))["session"]
            await a.ask(robot, sid, "REQUEST/TOUCH/HEAD")  # A now holds a copy: turn 1 pending
            await b.answer(robot, sid, 1, "Yes.", [])
            second = await b.ask(robot, sid, "QUESTION/TEMPERATURE/COLD")
            assert (await a.ask(robot, sid, None))["turn"] == second["turn"] == 2  # not turn 1
            reply = await a.answer(robot, sid, 2, "I am cold.", [])
            assert reply["question"] == "QUESTION/TEMPERATURE/COLD"
            components = [json.loads(x)["component"] for x in await stores[1].log(sid)]
            assert components == [1, 1, 1, 2, 2, 2]
        finally:
            for store in stores:
                await store.close()

    asyncio.run(run())


@needs_redis
def test_the_redis_session_lock_keeps_out_a_second_request(tmp_path: Path) -> None:
    import redis

    with redis_server(tmp_path) as server:
        url = f"{server.url}?lock_wait=0.3&lock_timeout=5"

        async def run() -> None:
            store = open_store(url)
            await store.open()
            service = SessionService(KB, store)
            robot = Principal("r1", "robot")
            try:
                sid = (await service.create(robot, {}))["session"]
                held = redis.Redis(port=server.port)
                held.set(f"er:lock:{sid}", "another-process", px=5000)
                with pytest.raises(WireError) as busy:
                    await service.ask(robot, sid, "REQUEST/TOUCH/HEAD")
                assert busy.value.code == "session-busy"
                assert await store.log(sid) == []
                held.delete(f"er:lock:{sid}")
                assert (await service.ask(robot, sid, "REQUEST/TOUCH/HEAD"))["turn"] == 1
                assert held.get(f"er:lock:{sid}") is None  # the commit released it
                held.close()
            finally:
                await store.close()

        asyncio.run(run())


def test_a_watcher_sees_the_steps_another_process_commits(store_url: str) -> None:
    """With Redis through its pub/sub, with SQLite through the polled `events` table."""

    async def run() -> list[tuple[bool, str]]:
        stores = [open_store(store_url), open_store(store_url)]
        for store in stores:
            await store.open()
        watching, working = (SessionService(KB, store) for store in stores)
        robot = Principal("r1", "robot")
        seen: list[tuple[str, str]] = []

        async def watch() -> None:
            async for item in watching.subscribe(None):
                seen.append((item["session"], item["event"]["type"]))
                if len(seen) == 3:
                    return

        watcher = asyncio.create_task(watch())
        await asyncio.sleep(0.3)  # the relay subscribes
        sid = (await working.create(robot, {}))["session"]
        await working.ask(robot, sid, "REQUEST/TOUCH/HEAD")
        await working.answer(robot, sid, 1, "Yes.", [])
        await asyncio.wait_for(watcher, 10)
        for store in stores:
            await store.close()
        return [(s == sid, kind) for s, kind in seen]

    assert asyncio.run(run()) == [(True, "created"), (True, "asked"), (True, "replied")]


def test_a_unix_socket_redis_url_with_options_is_a_store(tmp_path: Path) -> None:
    """``unix:///PATH?db=0&max_steps=4``: the store's own options are taken off and the rest
    still names the socket (its empty authority kept)."""
    pytest.importorskip("redis")
    store = open_store(f"unix://{tmp_path / 'nothing.sock'}?db=0&max_steps=4")

    async def run() -> bool:
        await store.open()  # connects lazily: an unusable URL fails here
        try:
            return await store.ping()
        finally:
            await store.close()

    assert asyncio.run(run()) is False  # a well-formed URL; nothing listens there
