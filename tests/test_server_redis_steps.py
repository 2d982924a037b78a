"""How a step reaches the store: the live messages a step sends are kept in the store with the
step's commit (not after it), on SQLite and Redis; and on Redis a turn costs few round trips,
counted with ``MONITOR`` on a real redis-server."""

from __future__ import annotations

import asyncio
import base64
import json
import threading
import time
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("starlette")

from empathy_rules.server import open_store
from tests.server_support import Site, kept_messages, needs_redis, redis_server, site

HEAD = "REQUEST/TOUCH/HEAD"


@pytest.fixture(params=["sqlite", pytest.param("redis", marks=needs_redis)])
def store_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'steps.sqlite3'}"
        return
    with redis_server(tmp_path) as server:
        yield server.url


def _kept(url: str, session: str) -> list[dict[str, Any]]:
    return [{**json.loads(text), "kept_as": seq} for seq, text in kept_messages(url, session)]


def _send(ws: Any, seq: int, kind: str, **fields: Any) -> None:
    ws.send_text(json.dumps({"type": kind, "seq": seq, **fields}))


def _until(ws: Any, kind: str) -> dict[str, Any]:
    for _ in range(100):
        message: dict[str, Any] = ws.receive_json()
        assert message["type"] != "error", message
        if message["type"] == kind:
            return message
    raise AssertionError(f"no {kind}")


def test_a_step_s_live_messages_are_in_the_store_without_the_batch_writer(
    tmp_path: Path, store_url: str
) -> None:
    """The batch that keeps other messages after they are sent is switched off: the `say`,
    `reply` and `expression` a step sends are in the store all the same, with their numbers,
    because they were committed with the step."""
    with site(tmp_path, store_url) as web:
        store = web.client.app.state.sessions.store

        async def lost(changes: Any) -> None:
            return None

        store.keep = lost
        with web.client.websocket_connect("/v1/live") as ws:
            _send(ws, 1, "hello", token=web.tokens["r1"], create={"policy": "combined"})
            session = _until(ws, "welcome")["session"]
            _send(ws, 2, "ask", question=HEAD)
            say = _until(ws, "say")
            _send(ws, 3, "touch", position="head")
            _send(ws, 4, "text", utterance="Yes, of course.")
            reply = _until(ws, "reply")
        with web.client.websocket_connect("/v1/live") as ws:
            _send(ws, 1, "hello", token=web.tokens["r1"], create={"kind": "emotion-game"})
            game = _until(ws, "welcome")["session"]
            for i in range(3):
                features = {"facing": True, "pitch_variance": 31.6, "face_motion_variance": 0.5}
                _send(ws, 2 + i, "features", at=i / 10 + 0.01, features=features)
            expression = _until(ws, "expression")
        kept = _kept(web.url, session)
        assert [(m["type"], m["seq"]) for m in kept] == [
            ("say", say["seq"]),
            ("reply", reply["seq"]),
        ]
        assert all(m["seq"] == m["kept_as"] for m in kept)
        assert kept[1]["reply"] == reply["reply"] and kept[0]["text"] == say["text"]
        steps = _kept(web.url, game)
        assert steps and steps[0]["type"] == "expression" and steps[0]["seq"] == expression["seq"]


class Hears:
    """A recogniser that hears "yes of course" in any audio (the test's own, not PocketSphinx)."""

    def stream(self, sample_rate: float) -> Any:
        from empathy_rules.speech import Recognition

        class Stream:
            def feed(self, pcm16: bytes) -> None:
                return None

            def finish(self) -> Recognition:
                return Recognition("yes of course", 0.9)

        return Stream()


class Speaks:
    """A synthesizer whose WAV is a few bytes that name the text."""

    def synthesize(self, text: str, *, sample_rate: float | None = None) -> bytes:
        return f"WAV:{text}".encode()


def test_recognised_spoken_and_replayed_messages_are_in_the_store_before_they_are_sent(
    tmp_path: Path, store_url: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With the after-send batch switched off, what a spoken turn sends — the `say` with its
    audio, the `recognised` of the robot's audio, the `reply` and its spoken `say` — and the
    `say` of an ask repeated (a replay, no step to commit with) are all kept in the store."""
    from empathy_rules.server._live import LiveHub

    async def off(self: LiveHub) -> None:
        self._kept, self._inputs = [], {}

    monkeypatch.setattr(LiveHub, "_write_kept", off)
    with site(tmp_path, store_url) as web:
        web.client.app.state.live_recognizer = Hears()
        web.client.app.state.live_synthesizer = Speaks()
        with web.client.websocket_connect("/v1/live") as ws:
            create = {"policy": "combined", "answer_window": 30}
            _send(ws, 1, "hello", token=web.tokens["r1"], create=create, audio_out=True)
            session = _until(ws, "welcome")["session"]
            _send(ws, 2, "ask", question=HEAD)
            asked = _until(ws, "say")
            _send(ws, 3, "ask", question=HEAD)  # asked again: the same turn, a replay
            again = _until(ws, "say")
            _send(ws, 4, "touch", position="head")
            _send(ws, 5, "audio", rate=16000, format="pcm16", data="AAAAAA==")
            _send(ws, 6, "audio-end")
            sent = [_until(ws, "recognised"), _until(ws, "reply"), _until(ws, "say")]
        kept = {m["seq"]: m for m in _kept(web.url, session)}
        assert again["turn"] == asked["turn"] and again["seq"] > asked["seq"]
        for message in (asked, again, *sent):
            assert kept[message["seq"]] == {**message, "kept_as": message["seq"]}
        assert base64.b64decode(asked["audio"]) == f"WAV:{asked['text']}".encode()
        heard, reply, spoken = sent
        assert heard["utterance"] == reply["utterance"] == "yes of course"
        assert spoken["text"] == reply["reply"] and spoken["audio"]


class Counts:
    """A recogniser that hears how many bytes of audio its stream was fed."""

    def stream(self, sample_rate: float) -> Any:
        from empathy_rules.speech import Recognition

        class Stream:
            fed = 0

            def feed(self, pcm16: bytes) -> None:
                self.fed += len(pcm16)

            def finish(self) -> Recognition:
                return Recognition(f"yes {self.fed}", 0.9)

        return Stream()


def test_audio_for_the_server_s_recogniser_is_resumed_on_another_process(
    tmp_path: Path, store_url: str
) -> None:
    """A robot streams 2.5 s of audio to one process and drops; on another process sharing the
    store its resume says which chunks the store holds (``last_client_seq``), the robot resends
    the rest, and the new process's recogniser hears all of the audio, none twice: it was kept
    in the open-turn inputs."""
    from starlette.testclient import TestClient

    from empathy_rules.server import create_app

    chunk = base64.b64encode(bytes(32_000)).decode()  # 1 s at 16 kHz, PCM16
    with site(tmp_path, store_url) as web:
        other = create_app(web.client.app.state.kb, open_store(web.url))  # another process
        for app in (web.client.app, other):
            app.state.live_recognizer = Counts()
        with web.client.websocket_connect("/v1/live") as ws:
            create = {"policy": "combined", "answer_window": 30}
            _send(ws, 1, "hello", token=web.tokens["r1"], create=create)
            session = _until(ws, "welcome")["session"]
            _send(ws, 2, "ask", question=HEAD)
            say = _until(ws, "say")
            for seq in (3, 4):
                _send(ws, seq, "audio", rate=16000, format="pcm16", data=chunk)
            half = base64.b64encode(bytes(16_000)).decode()
            _send(ws, 5, "audio", rate=16000, format="pcm16", data=half)
            _send(ws, 6, "ping")
            _until(ws, "pong")
            time.sleep(0.3)  # the inputs' batch goes out within milliseconds
        with TestClient(other) as two, two.websocket_connect("/v1/live") as ws:
            _send(ws, 7, "hello", token=web.tokens["r1"], session=session, resume_from=say["seq"])
            welcome = _until(ws, "welcome")
            # the inputs are noted after each second of audio: the store has messages 3 and 4
            assert welcome["pending"]["turn"] == say["turn"] and welcome["last_client_seq"] == 4
            _send(ws, 8, "audio", rate=16000, format="pcm16", data=half)  # resends only the rest
            _send(ws, 9, "audio-end")
            heard = _until(ws, "recognised")
    assert heard["utterance"] == f"yes {2 * 32_000 + 16_000}"  # every byte, none twice


class Monitor:
    """Redis's ``MONITOR`` in a thread: each command a client sent (scripts' own calls apart)."""

    def __init__(self, port: int) -> None:
        import redis

        self.commands: list[str] = []
        self._connection = redis.Redis(port=port)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()
        time.sleep(0.3)

    def _run(self) -> None:
        import redis

        try:
            with self._connection.monitor() as monitor:  # type: ignore[no-untyped-call]
                for item in monitor.listen():
                    if self._stop.is_set():
                        return
                    if item.get("client_type") != "lua":
                        self.commands.append(str(item["command"]).split()[0].lower())
        except redis.ConnectionError:
            return

    def stop(self) -> Counter[str]:
        time.sleep(0.3)
        self._stop.set()
        found = Counter(self.commands)
        self._connection.close()
        return found


def _http_turn(web: Site, session: str) -> None:
    turn = web.post(f"/v1/sessions/{session}/ask", {"question": HEAD}).json()["turn"]
    assert web.post(
        f"/v1/sessions/{session}/answer", {"turn": turn, "utterance": "Yes."}
    ).is_success


@needs_redis
@pytest.mark.slow
def test_a_turn_on_redis_costs_two_script_calls_and_its_ack_one_batch(tmp_path: Path) -> None:
    """On the state this process last committed a step is one script call (no lock round
    trip: the commit refuses while another process holds the lock); its live messages ride in
    that commit. Main's code took 4 script calls and 3 pipelines (10 commands) a live turn."""
    turns = 10
    with redis_server(tmp_path) as redis, site(tmp_path, redis.url) as web:
        session = web.session(policy="combined")
        _http_turn(web, session)  # the first step reads the state (locked); later ones do not
        time.sleep(1.1)  # past the token cache: the counts include one token check
        monitor = Monitor(redis.port)
        for _ in range(turns):
            _http_turn(web, session)
        http = monitor.stop()
        with web.client.websocket_connect("/v1/live") as ws:
            _send(ws, 1, "hello", token=web.tokens["r1"], session=session)
            _until(ws, "welcome")
            monitor = Monitor(redis.port)
            for i in range(turns):
                _send(ws, 2 + 3 * i, "ask", question=HEAD)
                _until(ws, "say")
                _send(ws, 3 + 3 * i, "touch", position="head")
                _send(ws, 4 + 3 * i, "text", utterance="Yes.")
                reply = _until(ws, "reply")
                ws.send_text(json.dumps({"type": "ack", "seq": 0, "ack": reply["seq"]}))
                time.sleep(0.02)  # the ack's batch goes out before the next turn
            live = monitor.stop()
    assert http["evalsha"] == 2 * turns, http
    assert sum(http.values()) - http["evalsha"] <= 3, http  # the token check only
    assert live["evalsha"] == 2 * turns, live
    # + the ack's batch (2 commands); the open turn's inputs noted when the touch came are
    # mostly not written: the text answered the turn before the batch went out (20 ms later;
    # on a loaded machine the text may come later than that now and then)
    sets = live.get("set", 0)
    assert sets <= turns // 2, live
    assert sum(live.values()) - live["hello"] - sets <= 4 * turns, live
    assert "zadd" not in live, live  # no kept message written after its send


@needs_redis
def test_the_steps_of_one_loop_turn_share_a_round_trip_and_are_answered_each_alone(
    tmp_path: Path,
) -> None:
    """Twenty sessions commit at once: one pipeline carries the twenty scripts; the stale one
    is refused alone and writes nothing, the others commit once each. After Redis forgets its
    scripts (a restart, here ``SCRIPT FLUSH``) the next batch loads them and runs once."""
    import redis as sync_redis

    from empathy_rules.server import Conflict
    from empathy_rules.server._redis import RedisStore

    async def run(url: str, port: int) -> tuple[list[Any], list[list[str]], int, int]:
        store = open_store(url)
        assert isinstance(store, RedisStore)
        await store.open()
        assert store._batch is not None
        try:
            for i in range(21):
                await store.create(f"s-{i}", "r1", {"id": f"s-{i}", "version": 1, "closed": False})

            def commit(i: int, version: int, line: str) -> Any:
                state = {"id": f"s-{i}", "version": version + 1, "closed": False}
                return store.commit(f"s-{i}", 5 if i == 7 else version, state, log=[line])

            await commit(20, 1, "a20")  # Redis learns the scripts (the batch sends them)
            batches = store._batch.batches
            first = await asyncio.gather(
                *(commit(i, 1, f"a{i}") for i in range(20)), return_exceptions=True
            )
            one = store._batch.batches - batches
            sync_redis.Redis(port=port).script_flush()
            await asyncio.gather(*(commit(i, 2, f"b{i}") for i in range(20) if i != 7))
            logs = [await store.log(f"s-{i}") for i in range(20)]
            return first, logs, one, store._batch.batches - batches - one
        finally:
            await store.close()

    with redis_server(tmp_path) as redis:
        first, logs, one, after_flush = asyncio.run(run(redis.url, redis.port))
    assert isinstance(first[7], Conflict)
    assert [r for i, r in enumerate(first) if i != 7] == [None] * 19
    assert one == 1  # twenty commits, one round trip
    assert after_flush == 2  # refused NOSCRIPT (nothing ran), then sent again once loaded
    assert logs[7] == []
    assert all(logs[i] == [f"a{i}", f"b{i}"] for i in range(20) if i != 7), logs
