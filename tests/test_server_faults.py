"""Faults with real processes: kill -9 of uvicorn mid-session, Redis restarts, two servers.

Each test checks the log afterwards: every reply a client received is logged, and every
completed interaction component is logged exactly once.
"""

from __future__ import annotations

import json
import signal
import threading
import time
from collections import Counter
from pathlib import Path
from typing import Any

import pytest

httpx = pytest.importorskip("httpx")
pytest.importorskip("uvicorn")

from empathy_rules import EmotionModel, load_default  # noqa: E402
from tests.server_support import (  # noqa: E402
    Uvicorn,
    add_principals,
    auth,
    needs_redis,
    redis_server,
    uvicorn_server,
)

pytestmark = pytest.mark.slow
HEAD = "REQUEST/TOUCH/HEAD"
FEATURES = [
    {"facing": i % 3 != 0, "pitch_variance": 20.0 + 7 * i, "face_motion_variance": 0.4 + 0.1 * i}
    for i in range(6)
]


def _log(base: str, token: str, sid: str) -> list[dict[str, Any]]:
    response = httpx.get(f"{base}/v1/sessions/{sid}/log", headers=auth(token), timeout=10)
    assert response.status_code == 200, response.text
    return [json.loads(line) for line in response.text.splitlines()]


def _exactly_once(records: list[dict[str, Any]]) -> set[int]:
    """The completed components; fails on a duplicate or a response without its parts."""
    seen = Counter((r["component"], r["element"]) for r in records)
    assert not [k for k, n in seen.items() if n > 1], seen
    done = {c for c, e in seen if e == "ROBOT RESPONSE"}
    assert all((c, "ROBOT APPROACH") in seen and (c, "HUMAN REACTION") in seen for c in done)
    return done


class Robot(threading.Thread):
    """Plays turns on one session until told to stop or the server vanishes."""

    def __init__(self, base: str, token: str, sid: str) -> None:
        super().__init__(daemon=True)
        self.base, self.token, self.sid = base, token, sid
        self.received: dict[int, str] = {}
        self.stop = threading.Event()

    def run(self) -> None:
        with httpx.Client(base_url=self.base, headers=auth(self.token), timeout=5) as client:
            while not self.stop.is_set() and len(self.received) < 400:
                try:
                    asked = client.post(f"/v1/sessions/{self.sid}/ask", json={"question": HEAD})
                    turn = asked.json()["turn"]
                    reply = client.post(
                        f"/v1/sessions/{self.sid}/answer", json={"turn": turn, "utterance": "Yes."}
                    )
                    if reply.status_code == 200:
                        self.received[turn] = reply.json()["reply"]
                except (httpx.HTTPError, KeyError, ValueError):
                    return


def test_kill_9_mid_session_then_restart_resumes_every_session(tmp_path: Path) -> None:
    store = f"sqlite:///{tmp_path / 'server.sqlite3'}"
    tokens = add_principals(store, r1="robot")
    server = Uvicorn(store)
    server.start()
    try:
        with httpx.Client(base_url=server.url, headers=auth(tokens["r1"]), timeout=10) as client:
            quiet = client.post("/v1/sessions", json={"seed": 7}).json()["session"]
            spoken = [client.post(f"/v1/sessions/{quiet}/ask", json={"question": HEAD}).json()]
            client.post(f"/v1/sessions/{quiet}/answer", json={"turn": 1})
            spoken.append(client.post(f"/v1/sessions/{quiet}/ask", json={"question": HEAD}).json())
            busy = [
                client.post("/v1/sessions", json={"seed": i}).json()["session"] for i in range(4)
            ]
            game = client.post("/v1/sessions", json={"kind": "emotion-game"}).json()["session"]
            for features in FEATURES[:5]:
                client.post(f"/v1/sessions/{game}/emotion", json={"features": features})
        robots = [Robot(server.url, tokens["r1"], sid) for sid in busy]
        for robot in robots:
            robot.start()
        time.sleep(1.5)
        server.kill(signal.SIGKILL)  # mid-turn for the busy robots, mid-answer-window for `quiet`
        for robot in robots:
            robot.join(10)
        server.start()
        with httpx.Client(base_url=server.url, headers=auth(tokens["r1"]), timeout=10) as client:
            pending = client.get(f"/v1/sessions/{quiet}").json()["pending"]
            assert pending["turn"] == 2 and pending["speech"] == spoken[1]["speech"]
            again = client.post(f"/v1/sessions/{quiet}/ask", json={"question": HEAD}).json()
            assert again["speech"] == spoken[1]["speech"]
            client.post(f"/v1/sessions/{quiet}/answer", json={"turn": 2, "utterance": "No."})
            third = client.post(f"/v1/sessions/{quiet}/ask", json={"question": HEAD}).json()
            # the restored RNG and variant history continue the uninterrupted sequence
            reference = client.post("/v1/sessions", json={"seed": 7}).json()["session"]
            expected = []
            for turn in (1, 2, 3):
                expected.append(
                    client.post(f"/v1/sessions/{reference}/ask", json={"question": HEAD}).json()
                )
                client.post(f"/v1/sessions/{reference}/answer", json={"turn": turn})
            assert [s["speech"] for s in (*spoken, third)] == [e["speech"] for e in expected]
            # the emotion state resumes where it was: step 5 as an uninterrupted model has it
            after = client.post(f"/v1/sessions/{game}/emotion", json={"features": FEATURES[5]})
            model = EmotionModel(load_default().section("emotion-models")["default"])
            expected_step = [model.step(f) for f in FEATURES][-1]
            assert after.json()["step"] == 5
            assert after.json()["state"] == pytest.approx(expected_step.state)
        for robot in robots:
            done = _exactly_once(_log(server.url, tokens["r1"], robot.sid))
            assert set(robot.received) <= done  # every reply that left is logged
            assert 1 <= len(robot.received) < 400  # it played, and the kill cut it short
        assert _exactly_once(_log(server.url, tokens["r1"], quiet)) == {1, 2}
    finally:
        server.kill(signal.SIGTERM)


@needs_redis
def test_redis_restart_mid_run_loses_nothing_and_duplicates_nothing(tmp_path: Path) -> None:
    with redis_server(tmp_path, durable=True) as redis:
        tokens = add_principals(redis.url, r1="robot")
        with uvicorn_server(redis.url) as server:
            robot = Robot(server.url, tokens["r1"], "")
            with httpx.Client(base_url=server.url, headers=auth(tokens["r1"]), timeout=10) as c:
                robot.sid = c.post("/v1/sessions", json={"seed": 1}).json()["session"]
                for turn in (1, 2, 3):
                    c.post(f"/v1/sessions/{robot.sid}/ask", json={"question": HEAD})
                    c.post(f"/v1/sessions/{robot.sid}/answer", json={"turn": turn})
                c.post(f"/v1/sessions/{robot.sid}/ask", json={"question": HEAD})
                redis.stop(signal.SIGKILL)
                down = c.post(f"/v1/sessions/{robot.sid}/answer", json={"turn": 4})
                assert down.status_code == 503
                assert down.json()["error"]["code"] == "store-unavailable"
                health = c.get("/healthz")
                assert health.status_code == 503
                redis.start()
                deadline = time.monotonic() + 20
                while c.get("/healthz").status_code != 200 and time.monotonic() < deadline:
                    time.sleep(0.1)
                answered = c.post(f"/v1/sessions/{robot.sid}/answer", json={"turn": 4})
                assert answered.status_code == 200, answered.text
            assert _exactly_once(_log(server.url, tokens["r1"], robot.sid)) == {1, 2, 3, 4}


@needs_redis
def test_two_servers_on_redis_serve_one_robot_and_never_run_one_session_twice(
    tmp_path: Path,
) -> None:
    with redis_server(tmp_path) as redis:
        tokens = add_principals(redis.url, r1="robot", op="operator")
        with uvicorn_server(redis.url) as a, uvicorn_server(redis.url) as b:
            with httpx.Client(headers=auth(tokens["r1"]), timeout=10) as client:
                sid = client.post(f"{a.url}/v1/sessions", json={"seed": 3}).json()["session"]
                for turn in range(1, 7):  # each request lands on the other process
                    first, second = (a, b) if turn % 2 else (b, a)
                    asked = client.post(
                        f"{first.url}/v1/sessions/{sid}/ask", json={"question": HEAD}
                    )
                    assert asked.json()["turn"] == turn
                    reply = client.post(
                        f"{second.url}/v1/sessions/{sid}/answer", json={"turn": turn}
                    )
                    assert reply.status_code == 200
            # both processes answer the same turn at once, many times: one component each
            robots = [Robot(a.url, tokens["r1"], sid), Robot(b.url, tokens["r1"], sid)]
            for robot in robots:
                robot.start()
            time.sleep(2.0)
            for robot in robots:
                robot.stop.set()
                robot.join(10)
            done = _exactly_once(_log(a.url, tokens["r1"], sid))
            assert set(robots[0].received) | set(robots[1].received) <= done
            assert len(done) > 6


@needs_redis
def test_a_robot_resuming_on_another_process_gets_the_messages_it_missed(
    tmp_path: Path,
) -> None:
    """The kept messages live in Redis: process B replays what process A sent unacknowledged."""
    from empathy_rules.client import LiveSocket

    with redis_server(tmp_path) as redis:
        tokens = add_principals(redis.url, r1="robot")
        with uvicorn_server(redis.url) as a, uvicorn_server(redis.url) as b:
            first = LiveSocket(a.url, tokens["r1"])
            first.connect(create={"seed": 3})
            say = first.ask(HEAD)
            first.ack()  # the robot has the question ...
            first.send("touch", position="head")
            reply = first.text("Yes, of course.")  # ... and the reply, but does not ack it
            assert reply is not None
            first.numbers.server_seq = say["seq"]  # as if the reply had not arrived
            first.drop()
            time.sleep(0.3)  # process A stores its kept messages within milliseconds
            again = LiveSocket(b.url, tokens["r1"])
            again.numbers = first.numbers
            welcome = again.connect(resume=True)
            assert (welcome["resumed"], welcome["replayed"]) == (True, 1)
            replayed = again.recv()
            assert replayed == reply  # the same message, with its number
            say2 = again.ask(HEAD)
            assert say2["seq"] == reply["seq"] + 1 and say2["turn"] == say["turn"] + 1
            again.close()
