"""Tug of War rooms whose state lives in the store: two players on two server processes play
one room, and a room survives ``kill -9`` of its server, stepping exactly as the engine's
:func:`play_tug_of_war` does."""

from __future__ import annotations

import json
import signal
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("starlette")

from empathy_rules import load_default
from empathy_rules.emotion import SharedAbsorbed, TugOfWarRobot, TugOfWarRules, play_tug_of_war
from tests.server_support import (
    Uvicorn,
    add_principals,
    kept_messages,
    needs_redis,
    redis_server,
    site,
)

KB = load_default()
RULES: TugOfWarRules = KB.section("emotion-games")["tug-of-war"]
MODEL = KB.section("emotion-models")[RULES.model]
LIKED = {"facing": True, "pitch_variance": 31.6, "face_motion_variance": 0.548}
DISLIKED = {"facing": True, "pitch_variance": 6325.0, "face_motion_variance": 2.29}
RECORD = st.fixed_dictionaries(
    {
        "facing": st.booleans(),
        "pitch_variance": st.floats(0.0, 8000.0),
        "face_motion_variance": st.floats(0.0, 3.0),
    }
)


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.tuples(RECORD, RECORD), min_size=2, max_size=30),
    st.integers(0, 29),
    st.sampled_from(list(SharedAbsorbed)),
)
def test_a_restored_robot_continues_exactly(
    pairs: list[tuple[dict[str, Any], dict[str, Any]]], cut: int, reading: SharedAbsorbed
) -> None:
    import dataclasses

    rules = dataclasses.replace(RULES, absorbed=reading)
    whole, first = TugOfWarRobot(MODEL, rules), TugOfWarRobot(MODEL, rules)
    cut = min(cut, len(pairs))
    expected = [whole.step(a, b) for a, b in pairs]
    got = [first.step(a, b) for a, b in pairs[:cut]]
    stored = json.loads(json.dumps(first.snapshot()))  # it is JSON data
    again = TugOfWarRobot.restore(MODEL, rules, stored)
    got += [again.step(a, b) for a, b in pairs[cut:]]
    assert got == expected


class Player:
    """A test-side live socket (numbered messages; errors fail the test)."""

    def __init__(self, ws: Any) -> None:
        self.ws, self.seq = ws, 0

    def send(self, kind: str, **fields: Any) -> None:
        self.seq += 1
        self.ws.send_text(json.dumps({"type": kind, "seq": self.seq, **fields}))

    def until(self, kind: str) -> dict[str, Any]:
        for _ in range(400):
            message: dict[str, Any] = self.ws.receive_json()
            assert message["type"] != "error", message
            if message["type"] == kind:
                return message
        raise AssertionError(f"no {kind}")


def _engine_positions(steps: int) -> list[int]:
    trial = play_tug_of_war(MODEL, RULES, ([LIKED] * steps, [DISLIKED] * steps))
    return [s.offset for s in trial.steps]


def _one_room(
    a: Player, b: Player, tokens: dict[str, str], steps: int
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Robot r1 opens room "r" as A, r2 joins as B; both send ``steps`` + 1 feature records
    (A liked, B disliked); each player's first ``steps`` expressions."""
    a.send("hello", token=tokens["r1"],
           create={"kind": "emotion-game", "game": "tug-of-war", "room": "r"})  # fmt: skip
    a.until("welcome")
    b.send("hello", token=tokens["r2"], room="r")
    assert b.until("welcome")["player"] == "B"
    for i in range(steps + 1):
        a.send("features", at=i / 10, features=LIKED)
        b.send("features", at=i / 10, features=DISLIKED)
    return [a.until("expression") for _ in range(steps)], [
        b.until("expression") for _ in range(steps)
    ]


@needs_redis
@pytest.mark.parametrize("batch", ["on", "off"])
def test_two_players_on_two_processes_play_one_room(
    tmp_path: Path, batch: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Either process may run a step; each player's ``expression`` is sent from theirs. With
    the batch that keeps messages after sending switched off, every expression is in the
    store all the same, with its number (kept before it was sent)."""
    from starlette.testclient import TestClient

    from empathy_rules.server import create_app, open_store
    from empathy_rules.server._live import LiveHub

    async def off(self: LiveHub) -> None:
        self._kept, self._inputs = [], {}

    if batch == "off":
        monkeypatch.setattr(LiveHub, "_write_kept", off)
    steps = 20
    with redis_server(tmp_path) as redis, site(tmp_path, redis.url) as one:
        other = create_app(KB, open_store(redis.url))  # a second server process's app
        with (
            TestClient(other) as two,
            one.client.websocket_connect("/v1/live") as wa,
            two.websocket_connect("/v1/live") as wb,
        ):
            seen_a, seen_b = _one_room(Player(wa), Player(wb), one.tokens, steps)
        for seen in (seen_a, seen_b):
            kept = dict(kept_messages(redis.url, seen[0]["session"]))
            assert all(json.loads(kept[m["seq"]]) == m for m in seen)
    expected = _engine_positions(steps)
    assert [m["position"] for m in seen_a] == expected  # A's steps ran on either process
    assert [m["position"] for m in seen_b] == expected
    assert [m["players"]["B"]["level"] for m in seen_a] == [m["level"] for m in seen_b]


def test_two_processes_on_one_sqlite_file_step_one_room_in_turn(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    """``serve --workers 2`` on SQLite: each process's lock is its own, so a room's steps are
    also serialised by a file lock beside the database; no step is lost to the version check,
    the game is the engine's, and each player gets their expressions in the order of the
    steps (one relayed through the store's events, polled, waits for none run after it)."""
    from starlette.testclient import TestClient

    from empathy_rules.server import create_app, open_store

    steps = 30
    with site(tmp_path) as one:
        other = create_app(KB, open_store(one.url))  # a second process on the same file
        with (
            TestClient(other) as two,
            one.client.websocket_connect("/v1/live") as wa,
            two.websocket_connect("/v1/live") as wb,
        ):
            seen_a, seen_b = _one_room(Player(wa), Player(wb), one.tokens, steps)
    assert "lost its lock" not in caplog.text
    expected = _engine_positions(steps)
    for seen in (seen_a, seen_b):  # in the order of the steps, whichever process ran them
        assert [m["step"] for m in seen] == list(range(steps))
        assert [m["seq"] for m in seen] == sorted(m["seq"] for m in seen)
        assert [m["position"] for m in seen] == expected


def _live(url: str, token: str, **hello: Any) -> Any:
    from empathy_rules.client import LiveSocket

    socket = LiveSocket(url, token)
    socket.connect(**hello)
    return socket


def _play(a: Any, b: Any, start: int, steps: int) -> list[dict[str, Any]]:
    for i in range(start, start + steps + 1):
        a.send("features", at=i / 10, features=LIKED)
        b.send("features", at=i / 10, features=DISLIKED)
    seen = [a.expect("expression") for _ in range(steps)]
    for _ in range(steps):
        b.expect("expression")
    a.ack()
    b.ack()
    return seen


@pytest.fixture
def server_store(tmp_path: Path) -> Iterator[str]:
    yield f"sqlite:///{tmp_path / 'rooms.sqlite3'}"


@pytest.mark.slow
def test_a_room_survives_kill_9_of_its_server(server_store: str) -> None:
    tokens = add_principals(server_store, r1="robot", r2="robot")
    server = Uvicorn(server_store)
    server.start()
    try:
        create = {"kind": "emotion-game", "game": "tug-of-war", "room": "kept"}
        a = _live(server.url, tokens["r1"], create=create)
        b = _live(server.url, tokens["r2"], room="kept")
        before = _play(a, b, 0, 8)
        server.kill(signal.SIGKILL)  # no goodbye: the room's record is all that is left
        a.drop()
        b.drop()
        server = Uvicorn(server_store)
        server.start()
        for socket in (a, b):
            socket.url = socket.url.rsplit(":", 1)[0] + f":{server.port}/v1/live"
            welcome = socket.connect(resume=True)
            assert welcome["resumed"] is True and welcome["room"]["name"] == "kept"
        time.sleep(0.1)
        after = _play(a, b, 20, 8)
        a.close()
        b.close()
    finally:
        server.kill(signal.SIGTERM)
    positions = [m["position"] for m in before + after]
    assert positions == _engine_positions(16)  # the game went on from where it was
    assert [m["step"] for m in before + after] == list(range(16))
