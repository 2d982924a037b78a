"""Backpressure: an overloaded server refuses new work fast with ``overloaded`` and a wait,
the clients send it again after that wait (with jitter, bounded), and nothing logged is lost
or duplicated. The gates alone, then a real uvicorn on a real redis-server whose commands are
paused (``CLIENT PAUSE … WRITE``) while robots play.
"""

from __future__ import annotations

import asyncio
import itertools
import json
import random
import time
from collections import Counter
from pathlib import Path
from typing import Any

import pytest

from empathy_rules.client import AsyncRobotClient, ClientError, Retry
from empathy_rules.server import WireError
from empathy_rules.server._gate import Admission, Pacer, Slots, admit, overloaded
from tests.conftest import RunCli
from tests.server_support import add_principals, needs_redis, redis_server, uvicorn_server

HEAD = "REQUEST/TOUCH/HEAD"


def test_a_lagging_event_loop_refuses_new_work_and_lets_work_in_progress_finish() -> None:
    async def run() -> tuple[WireError, float]:
        gate = Admission(lag_limit=0.1)
        gate.check("ask")  # starts the monitor
        await asyncio.sleep(0.2)
        time.sleep(0.3)  # one blocking call: one tick fires late ...
        await asyncio.sleep(0)
        gate.check("ask")  # ... which is no overload
        for _ in range(8):  # a loop that cannot keep up: every tick is late
            time.sleep(0.3)
            await asyncio.sleep(0)
        gate.check("answer")  # an open turn is finished, never shed
        gate.check("emotion")
        with pytest.raises(WireError) as refused:
            gate.check("ask")
        lagged = gate.lag
        gate.stop()
        return refused.value, lagged

    error, lag = asyncio.run(run())
    assert lag > 0.1
    assert error.code == "overloaded" and error.status == 503
    assert error.retry_after is not None and error.retry_after >= 2 * 0.1


def test_the_store_slots_bound_steps_in_flight_and_shed_only_new_work() -> None:
    async def run() -> tuple[list[str], int]:
        slots = Slots(1, queue=1, shed_wait=0.05, wait=5.0)
        outcomes: list[str] = []
        release = asyncio.Event()

        async def holder() -> None:
            admit("answer")
            async with slots.take():
                await release.wait()

        async def step(operation: str) -> None:
            admit(operation)
            try:
                async with slots.take():
                    outcomes.append(f"{operation} ran")
            except WireError as exc:
                assert exc.retry_after is not None and exc.retry_after > 0
                outcomes.append(f"{operation} {exc.code}")

        held = asyncio.create_task(holder())
        await asyncio.sleep(0)
        finishing = asyncio.create_task(step("answer"))  # waits in the queue (its one place)
        await asyncio.sleep(0)
        await step("ask")  # the queue is full: refused at once
        await asyncio.sleep(0.1)  # longer than shed_wait: the answer still waits
        release.set()
        await asyncio.gather(held, finishing)
        await step("ask")
        return outcomes, slots.refused

    outcomes, refused = asyncio.run(run())
    assert outcomes == ["ask overloaded", "answer ran", "ask ran"]
    assert refused == 1


def test_new_work_the_queue_would_hold_too_long_is_refused_at_once() -> None:
    async def run() -> tuple[float, WireError]:
        slots = Slots(1, shed_wait=60.0)
        slots._mean = 100.0  # steps take 100 s each: the one running means a 100 s wait
        release = asyncio.Event()

        async def holder() -> None:
            async with slots.take():
                await release.wait()

        held = asyncio.create_task(holder())
        await asyncio.sleep(0)
        admit("ask")
        started = time.monotonic()
        with pytest.raises(WireError) as refused:
            async with slots.take():
                pass
        waited = time.monotonic() - started
        release.set()
        await held
        return waited, refused.value

    waited, error = asyncio.run(run())
    assert waited < 30.0  # not after shed_wait (60 s): at once
    assert error.code == "overloaded" and error.retry_after == 10.0  # the longest advised


class Clock:
    """A clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def _serve(pacer: Pacer, clock: Clock, per_second: int, seconds: float) -> None:
    """New work served at ``per_second`` for ``seconds``."""
    for _ in range(round(per_second * seconds)):
        clock.now += 1.0 / per_second
        pacer.served()


def test_robots_refused_together_are_told_to_come_back_one_place_apart() -> None:
    clock = Clock()
    pacer = Pacer(clock=clock)
    _serve(pacer, clock, 200, 2.0)  # the process serves 200 new turns a second
    assert 150 < pacer.rate < 250
    waits = [pacer.book(0.1, f"s{i}") for i in range(400)]  # a burst of 400 refusals
    assert waits == sorted(waits)  # each after the one before: the wait grows with the backlog
    gaps = [b - a for a, b in itertools.pairwise(waits)]
    assert all(0.003 < g < 0.007 for g in gaps[:-1] if g > 0)  # one place, 1/200 s, apart
    assert 0.1 + 400 / 250 < waits[-1] < 0.1 + 400 / 150 + 0.05  # the last: 400 places later
    assert pacer.refused == 400 and pacer.backlog() == pytest.approx(waits[-1])
    clock.now += 30.0  # the backlog has gone: the next robot refused waits a place again
    _serve(pacer, clock, 200, 1.0)
    assert pacer.book(0.1) < 0.2
    _serve(pacer, clock, 2, 3.0)  # a quiet spell: 2 a second came, the slots can do 1,000
    assert pacer.place() > 0.1 and pacer.place(capacity=1000.0) == pytest.approx(0.001)


def test_a_refused_robot_is_let_in_when_its_place_comes_and_refused_again_before() -> None:
    clock = Clock()
    pacer = Pacer(clock=clock)
    gate = Admission(lag_limit=0.0, pacer=pacer)

    async def run() -> list[str]:
        slots = Slots(1, queue=1, shed_wait=0.05, pacer=pacer)
        release = asyncio.Event()
        seen: list[str] = []

        async def holder() -> None:
            admit("answer")
            async with slots.take():
                await release.wait()

        async def waiter() -> None:
            admit("answer")
            async with slots.take():
                pass

        held, queued = asyncio.create_task(holder()), asyncio.create_task(waiter())
        await asyncio.sleep(0)  # one step runs, one waits: the queue is full
        for when in (0.0, "early", "due"):
            if when == "early":
                clock.now += pacer.advised / 2
            elif when == "due":
                clock.now += pacer.advised
            try:
                gate.check("ask", slots, "s-1")
                seen.append(f"{when}: let in")
            except WireError as exc:
                seen.append(f"{when}: {exc.code}")
        gate.check("answer", slots, "s-2")  # work in progress is never refused at the door
        gate.done("ask", "s-1")  # its ask ran: its place is used up
        try:
            gate.check("ask", slots, "s-1")
        except WireError as exc:
            seen.append(f"again: {exc.code}")
        release.set()
        await asyncio.gather(held, queued)
        return seen

    seen = asyncio.run(run())
    assert seen == [
        "0.0: overloaded",
        "early: overloaded",  # back before its place came: refused, booked further back
        "due: let in",  # its place came: in, although the queue is still full
        "again: overloaded",
    ]
    assert pacer.refused == 3


def test_the_clients_wait_at_least_the_advised_time_and_back_off() -> None:
    retry = Retry(attempts=8, budget=60.0, rng=random.Random(3))
    refused = ClientError("overloaded", "busy", 503, 0.8)
    waits = [retry.delay(refused, 0, 0.0, idempotent=True) for _ in range(200)]
    assert min(waits) >= 0.8 and max(waits) < 1.2  # never sooner than told, spread after it
    unadvised = ClientError("overloaded", "busy", 503, None)
    floors = [retry.delay(unadvised, k, 0.0, idempotent=True) for k in range(7)]
    assert all(0.1 * 2**k <= w < 0.15 * 2**k for k, w in enumerate(floors))  # doubling
    short = ClientError("overloaded", "busy", 503, 0.05)
    assert retry.delay(short, 4, 0.0, idempotent=True) >= 1.6  # the fifth try waits longer
    patient = Retry(attempts=20, budget=600.0, rng=random.Random(3))
    paced = ClientError("overloaded", "busy", 503, 30.0)  # a server set to pace up to minutes
    assert patient.delay(paced, 0, 0.0, idempotent=True) >= 30.0  # its place is kept till then
    late = [patient.delay(unadvised, 15, 0.0, idempotent=True) for _ in range(50)]
    assert min(late) >= 10.0 and max(late) <= 15.0  # the client's own doubling stops at 10 s


class Recording(Retry):
    """A retry policy that notes every refusal it lets the client retry."""

    def __init__(self, seed: int) -> None:
        super().__init__(attempts=12, budget=40.0, rng=random.Random(seed))
        self.seen: list[tuple[str, float | None]] = []

    def delay(self, error: ClientError, attempt: int, waited: float, *, idempotent: bool) -> float:
        self.seen.append((error.code, error.retry_after))
        return super().delay(error, attempt, waited, idempotent=idempotent)


class Start:
    """Every robot ready (connected, its session made), then all go at once."""

    def __init__(self, robots: int) -> None:
        self.ready = asyncio.Barrier(robots + 1)
        self.go = asyncio.Event()

    async def wait(self) -> None:
        await self.ready.wait()
        await self.go.wait()


async def _robot(url: str, token: str, session: str, retry: Recording, go: Start) -> list[int]:
    """Ask and answer three turns over HTTP, all starting at ``go``; the turns replied."""
    done = []
    async with AsyncRobotClient(url, token, timeout=20.0, retry=retry) as robot:
        await robot.log(session)  # connected (and the client made) before the store stalls
        await go.wait()
        for _ in range(3):
            asked = await robot.ask(session, HEAD)
            reply = await robot.answer(session, asked["turn"], "Yes.", [{"position": "head"}])
            done.append(int(reply["turn"]))
    return done


async def _live_robot(url: str, token: str, retry: Recording, go: Start) -> tuple[str, list[int]]:
    """The same on the live channel (its ``ask`` is retried by the socket)."""
    done = []
    async with AsyncRobotClient(url, token, timeout=20.0, retry=retry) as robot:
        live = await robot.live(create={"policy": "combined"})
        await go.wait()
        for _ in range(3):
            await live.ask(HEAD)
            await live.send("touch", position="head")
            reply = await live.text("Yes.")
            assert reply is not None
            done.append(int(reply["turn"]))
            await live.ack()
        session = str(live.session)
        await live.close()
    return session, done


async def _stall(port: int, start: Start, retries: list[Recording]) -> bool:
    """Pause Redis's writes once every robot is ready, let them all start a turn, and resume
    Redis as soon as one was refused (at most 4 s: the server's Redis socket timeout is 5 s);
    True when a refusal came while Redis was paused."""
    import redis.asyncio as aioredis

    held = aioredis.Redis(port=port)
    try:
        await start.ready.wait()
        await held.client_pause(4000, all=False)  # writes (and scripts): auth still reads
        start.go.set()  # every robot starts a turn now: more than the two step slots
        deadline = time.monotonic() + 3.5
        while not any(r.seen for r in retries) and time.monotonic() < deadline:
            await asyncio.sleep(0.01)
        refused = any(r.seen for r in retries)
        await held.client_unpause()
        return refused
    finally:
        await held.aclose()


async def _play(
    url: str, tokens: dict[str, str], port: int
) -> tuple[dict[str, list[int]], list[Recording], bool]:
    """Six HTTP robots (sessions made first) and four live ones, connected, start their turns
    together while Redis is paused; the turns each played, by session, the robots' retry
    records, and whether one was refused before Redis resumed."""
    robots = sorted(n for n in tokens if n != "op")
    sessions = {}
    for name in robots[:6]:
        async with AsyncRobotClient(url, tokens[name]) as robot:
            sessions[name] = (await robot.create_session(policy="combined"))["session"]
    retries = [Recording(i) for i in range(len(robots))]
    go = Start(len(robots))
    http = [_robot(url, tokens[n], sessions[n], retries[i], go) for i, n in enumerate(robots[:6])]
    live = [_live_robot(url, tokens[n], retries[6 + i], go) for i, n in enumerate(robots[6:])]
    over_http, over_live, stalled = await asyncio.gather(
        asyncio.gather(*http), asyncio.gather(*live), _stall(port, go, retries)
    )
    played = {sessions[n]: done for n, done in zip(robots[:6], over_http, strict=True)}
    played.update(dict(over_live))
    return played, retries, stalled


@needs_redis
@pytest.mark.slow
def test_under_overload_robots_get_the_code_then_succeed_and_the_log_is_exact(
    tmp_path: Path,
) -> None:
    pytest.importorskip("uvicorn")
    import httpx

    with redis_server(tmp_path) as redis:
        tokens = add_principals(redis.url, **{f"r{i}": "robot" for i in range(10)}, op="operator")
        with uvicorn_server(f"{redis.url}?max_steps=2") as server:
            played, retries, stalled = asyncio.run(_play(server.url, tokens, redis.port))
            codes = Counter(code for r in retries for code, _ in r.seen)
            assert stalled and codes["overloaded"] >= 1, codes  # refused fast with the code ...
            assert set(codes) <= {"overloaded", "session-busy"}, codes  # ... never unavailable
            assert all(wait is not None and wait > 0 for r in retries for _, wait in r.seen)
            assert len(played) == 10
            for session, done in played.items():
                assert done == [1, 2, 3]  # ... and then every robot played all its turns
                log = httpx.get(
                    f"{server.url}/v1/sessions/{session}/log",
                    headers={"Authorization": f"Bearer {tokens['op']}"},
                    timeout=10,
                )
                records = [json.loads(line) for line in log.text.splitlines()]
                seen = Counter((r["component"], r["element"]) for r in records)
                assert set(seen.values()) == {1}, seen  # nothing logged twice
                assert {c for c, e in seen if e == "ROBOT RESPONSE"} == {1, 2, 3}  # nor lost


def test_an_http_refusal_carries_retry_after_and_changes_nothing(tmp_path: Path) -> None:
    from tests.server_support import site

    with site(tmp_path) as web:
        session = web.session(policy="combined")
        asked = web.post(f"/v1/sessions/{session}/ask", {"question": HEAD})
        assert asked.status_code == 200  # the lag monitor runs from the first check
        web.client.app.state.sessions.admission.lag_limit = 1e-9  # any lag at all is too much
        time.sleep(0.3)  # a few ticks
        refused = web.post(f"/v1/sessions/{session}/ask", {"question": HEAD})
        assert refused.status_code == 503, refused.text
        error = refused.json()["error"]
        assert error["code"] == "overloaded" and error["retry_after"] > 0
        assert refused.headers["Retry-After"] == "1"  # whole seconds, at least one
        answered = web.post(f"/v1/sessions/{session}/answer", {"turn": 1, "utterance": "Yes."})
        assert answered.status_code == 200  # the open turn is work in progress: never shed
        lines = web.get(f"/v1/sessions/{session}/log").text.splitlines()
        elements = [json.loads(line)["element"] for line in lines]
        assert elements == ["ROBOT APPROACH", "HUMAN REACTION", "ROBOT RESPONSE"]

        def junk() -> Any:
            path, headers = f"/v1/sessions/{session}/ask", web.headers("r1")
            return web.client.post(path, content=b"{not json", headers=headers)

        refused_junk = junk()  # refused at the door: the body is never read ...
        assert refused_junk.json()["error"]["code"] == "overloaded"
        web.client.app.state.sessions.admission.lag_limit = 1.0
        assert junk().json()["error"]["code"] == "malformed-json"  # ... once admitted, it is
        web.client.app.state.sessions.admission.lag_limit = 1e-9
        metrics = web.get("/metrics", who="op").text
        assert 'empathy_rules_overload_refusals_total{gate="lag"} 2' in metrics
        gauge = "empathy_rules_overload_retry_after_seconds"
        advised = [x for x in metrics.splitlines() if x.startswith(gauge)]
        assert float(advised[0].split()[1]) == pytest.approx(
            refused_junk.json()["error"]["retry_after"], abs=0.01
        )  # the last advised


def test_the_pacing_settings_cap_the_wait_and_set_the_counting_window() -> None:
    clock = Clock()
    pacer = Pacer(clock=clock, longest=2.5, window=2.0)
    _serve(pacer, clock, 200, 1.0)  # a second served: the 2 s window has not closed yet ...
    assert pacer.rate == 0.0 and pacer.place() == pacer.floor  # ... so no rate to go by
    _serve(pacer, clock, 200, 1.5)
    assert 150 < pacer.rate < 250
    waits = [pacer.book(0.1, f"s{i}") for i in range(2000)]  # 10 s of places behind
    assert waits[-1] == 2.5 and max(waits) == 2.5  # never past the cap
    default = Pacer(clock=clock)
    _serve(default, clock, 200, 0.6)  # the default window (0.5 s) has closed
    assert default.rate > 0
    assert max(default.book(0.1) for _ in range(4000)) == 10.0  # the default cap
    assert overloaded("a test", 100.0, pacer.longest).retry_after == 2.5


def test_the_server_advises_at_most_its_configured_longest_wait(tmp_path: Path) -> None:
    from tests.server_support import site

    def advised(**config: Any) -> list[float]:
        with site(tmp_path / str(len(config)), **config) as web:
            session = web.session(policy="combined")
            web.client.app.state.sessions.admission.lag_limit = 1e-9  # any lag is too much
            time.sleep(0.3)  # a few ticks
            waits = []
            for _ in range(80):  # 80 refusals, one place (0.05 s: no rate yet) apart: 4 s
                refused = web.post(f"/v1/sessions/{session}/ask", {"question": HEAD})
                assert refused.status_code == 503
                waits.append(refused.json()["error"]["retry_after"])
            return waits

    capped = advised(overload_retry_max=1.5)
    assert max(capped) == 1.5 and capped[-1] == 1.5 and capped == sorted(capped)
    assert max(advised()) > 3.0  # the default cap (10 s) is far off


@pytest.mark.parametrize(
    ("setting", "value", "code"),
    [
        ("overload_retry_max", 0.0, "E690"),
        ("overload_retry_max", 3601.0, "E690"),
        ("overload_retry_max", float("nan"), "E690"),
        ("overload_retry_max", "10", "E690"),
        ("overload_pace_window", 0.0, "E691"),
        ("overload_pace_window", float("inf"), "E691"),
        ("overload_pace_window", True, "E691"),
    ],
)
def test_a_pacing_setting_out_of_range_is_refused_with_its_code(
    setting: str, value: Any, code: str
) -> None:
    from empathy_rules.errors import InputError
    from empathy_rules.server import ServerConfig

    with pytest.raises(InputError, match=rf"^\[{code}\] the server setting {setting} ") as bad:
        ServerConfig(**{setting: value})
    assert "must be a number of seconds from" in str(bad.value)
    good = ServerConfig(overload_retry_max=30.0, overload_pace_window=2.0)
    assert ServerConfig.from_json(good.to_json()) == good  # the workers' copy: the same
    with pytest.raises(InputError, match=code):
        ServerConfig.from_json(json.dumps({setting: value}))


def test_serve_refuses_a_pacing_setting_out_of_range_before_it_starts(cli: RunCli) -> None:
    code, _, err = cli("serve", "--overload-retry-max", "0", "--port", "1")
    assert code == 1 and "[E690] the server setting overload_retry_max" in err, err
    assert "--overload-retry-max" in err and "Traceback" not in err
    code, _, err = cli("serve", "--overload-pace-window", "600", "--port", "1")
    assert code == 1 and "[E691]" in err and "from 0.05 to 60, not 600" in err, err
    code, _, err = cli("serve", "--overload-pace-window", "soon")
    assert code == 2 and "`soon` is not a number of seconds" in err
