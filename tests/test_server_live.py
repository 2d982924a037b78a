"""The live WebSocket channel through TestClient: turns on the server's clock, touch samples,
resume, emotion steps, Tug of War rooms, operators, and every kind of bad input."""

from __future__ import annotations

import base64
import json
import shutil
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

pytest.importorskip("starlette")
pytest.importorskip("httpx")

import jsonschema

from empathy_rules import load, load_default
from empathy_rules.emotion import SharedAbsorbed, TugOfWarRules, play_tug_of_war
from empathy_rules.server._bodies import schema
from empathy_rules.server._check import compile_check
from empathy_rules.server._live import CLIENT_TYPES, SERVER_TYPES, _touch_ok
from tests.server_support import Site, site

HEAD = "REQUEST/TOUCH/HEAD"
KB = load_default()
ROOT = Path(__file__).resolve().parents[1]
SENSORS = ["head", "left-hand", "right-hand", "left-foot", "right-foot", "abdomen"]
LIKED = {"facing": True, "pitch_variance": 31.6, "face_motion_variance": 0.548}
DISLIKED = {"facing": True, "pitch_variance": 6325.0, "face_motion_variance": 2.29}


@pytest.fixture
def web(tmp_path: Path) -> Iterator[Site]:
    with site(tmp_path) as s:
        s.client.app.state.live_grace = 0.3
        yield s


class Robot:
    """A test-side live socket: numbered sends, every received message checked by its schema."""

    def __init__(self, ws: Any) -> None:
        self.ws = ws
        self.seq = 0
        self.seen: list[dict[str, Any]] = []

    def send(self, kind: str, **fields: Any) -> int:
        self.seq += 1
        self.ws.send_text(json.dumps({"type": kind, "seq": self.seq, **fields}))
        return self.seq

    def recv(self) -> dict[str, Any]:
        message: dict[str, Any] = self.ws.receive_json()
        assert message["type"] in SERVER_TYPES, message
        jsonschema.Draft202012Validator(schema(f"live-{message['type']}")).validate(message)
        self.seen.append(message)
        return message

    def until(self, kind: str) -> dict[str, Any]:
        for _ in range(200):
            message = self.recv()
            if message["type"] == kind:
                return message
            assert message["type"] != "error", message
        raise AssertionError(f"no {kind}")

    def hello(self, token: str, **fields: Any) -> dict[str, Any]:
        self.send("hello", token=token, **fields)
        return self.until("welcome")


def connect(web: Site) -> Any:
    return web.client.websocket_connect("/v1/live")


def log_of(web: Site, session: str) -> list[dict[str, Any]]:
    response = web.get(f"/v1/sessions/{session}/log")
    assert response.status_code == 200
    return [json.loads(line) for line in response.text.splitlines() if line.strip()]


def test_every_message_type_has_a_schema() -> None:
    for kind in (*CLIENT_TYPES, *SERVER_TYPES):
        found = schema(f"live-{kind}")
        jsonschema.Draft202012Validator.check_schema(found)
        assert found["properties"]["type"] == {"enum": [kind]}
        compile_check(found)  # the fast check understands every keyword used


def test_a_turn_over_the_socket_gives_the_answer_record(web: Site) -> None:
    with connect(web) as ws:
        robot = Robot(ws)
        welcome = robot.hello(web.tokens["r1"], create={"policy": "combined", "seed": 1})
        assert welcome["kind"] == "conversation" and welcome["resumed"] is False
        assert welcome["profile"]["touch"]["sample_rate"] == 100.0
        robot.send("ask", question=HEAD)
        say = robot.until("say")
        assert say["question"] == HEAD and say["turn"] == 1 and say["seq"] == 1
        robot.send("text", utterance="Yes, of course.")
        robot.send("touch", position="head", at=0.5)
        reply = robot.until("reply")
    assert reply["touch"] == "TOUCHED" and reply["answer"] == "AFFIRMATIVE"
    assert reply["reply"] == "Thanks, how nice of you. I can forget a headache."
    assert reply["late"] is False and reply["seq"] == 2
    elements = [r["element"] for r in log_of(web, welcome["session"])]
    assert elements == ["ROBOT APPROACH", "HUMAN REACTION", "ROBOT RESPONSE"]


def test_the_window_closes_on_the_server_clock_and_a_late_answer_is_silence(web: Site) -> None:
    with connect(web) as ws:
        robot = Robot(ws)
        welcome = robot.hello(web.tokens["r1"], create={"answer_window": 0.3, "seed": 2})
        robot.send("ask", question=HEAD)
        robot.until("say")
        silent = robot.until("reply")  # nobody answers: the timer closes the turn
        assert silent["touch"] == "NON-TOUCHED" and silent["utterance"] is None
        web.client.app.state.live.grace = 30.0  # a loaded machine must not close it first
        robot.send("ask", question="QUESTION/HUNGRY")
        robot.until("say")
        time.sleep(0.4)  # past the window, within the grace
        robot.send("text", utterance="Yes, I am hungry.")
        late = robot.until("reply")
    assert late["late"] is True and late["trace"]["late"] is True
    assert late["utterance"] == "Yes, I am hungry."
    responses = [r for r in log_of(web, welcome["session"]) if r["element"] == "ROBOT RESPONSE"]
    assert len(responses) == 2


def test_touch_samples_go_through_the_device_layer(web: Site) -> None:
    with connect(web) as ws:
        robot = Robot(ws)
        robot.hello(web.tokens["r1"], create={"answer_window": 5.0})
        robot.send("touch-samples", rate=100, sensors=SENSORS, samples=[[0.0] * 6] * 10)
        robot.send("ask", question=HEAD)
        robot.until("say")
        robot.send("text", utterance="OK.")
        pressed = [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]] * 5 + [[0.0, 0.9, 0.0, 0.0, 0.0, 0.0]] * 20
        for start in range(0, len(pressed), 5):
            robot.send(
                "touch-samples", rate=100, sensors=SENSORS, samples=pressed[start : start + 5]
            )
        reply = robot.until("reply")
    assert reply["touch"] == "MIS-TOUCHED" and reply["touched"] == "LEFT-HAND"


@pytest.mark.parametrize("form", ["f32le", "f64le", "i16le", "u16le"])
def test_packed_touch_samples_read_as_the_same_rows(web: Site, form: str) -> None:
    dtype = {"f32le": "<f4", "f64le": "<f8", "i16le": "<i2", "u16le": "<u2"}[form]
    scale = 1.0 if form.startswith("f") else 1000.0  # integer sensors: raw ADC counts

    def packed(rows: list[list[float]]) -> str:
        return base64.b64encode((np.asarray(rows) * scale).astype(dtype).tobytes()).decode()

    with connect(web) as ws:
        robot = Robot(ws)
        robot.hello(web.tokens["r1"], create={"answer_window": 5.0})
        robot.send("touch-samples", rate=100, sensors=SENSORS, data=packed([[0.0] * 6] * 10),
                   format=form)  # fmt: skip
        robot.send("ask", question=HEAD)
        robot.until("say")
        robot.send("text", utterance="OK.")
        pressed = [[0.0] * 6] * 5 + [[0.0, 0.9, 0.0, 0.0, 0.0, 0.0]] * 20
        for start in range(0, len(pressed), 5):
            data = packed(pressed[start : start + 5])
            robot.send("touch-samples", rate=100, sensors=SENSORS, data=data, format=form)
        reply = robot.until("reply")
        assert reply["touch"] == "MIS-TOUCHED" and reply["touched"] == "LEFT-HAND"
        bad: list[dict[str, Any]] = [
            {"data": packed([[0.0] * 6])[:-4] + "AAA=", "format": form},  # not whole rows
            {"data": "not base64!", "format": form},
            {"data": packed([[0.0] * 6]), "format": "f16le"},
            {"data": packed([[0.0] * 6]), "format": form, "samples": [[0.0] * 6]},
            {},
        ]
        if form == "f32le":
            nan = base64.b64encode(np.full(6, np.nan, dtype="<f4").tobytes()).decode()
            bad.append({"data": nan, "format": form})
        for fields in bad:
            robot.send("touch-samples", rate=100, sensors=SENSORS, **fields)
            assert robot.until("error")["code"] == "invalid-field", fields


def test_reconnecting_resumes_from_the_last_acknowledged_message(web: Site) -> None:
    with connect(web) as ws:
        robot = Robot(ws)
        session = robot.hello(web.tokens["r1"], create={"answer_window": 30})["session"]
        robot.send("ask", question=HEAD)
        first = robot.until("say")
        robot.send("ack", ack=first["seq"])
        robot.send("text", utterance="Sure.")
        robot.send("touch", position="head")
        robot.until("reply")  # seen but not acknowledged; then the socket drops
    with connect(web) as ws:
        again = Robot(ws)
        again.seq = 100
        welcome = again.hello(web.tokens["r1"], session=session, resume_from=first["seq"])
        assert welcome["resumed"] is True and welcome["replayed"] == 1
        replayed = again.until("reply")
        assert replayed["seq"] == first["seq"] + 1 and replayed["touch"] == "TOUCHED"
        again.send("ask", question=HEAD)
        assert again.until("say")["seq"] == replayed["seq"] + 1
    elements = [r["element"] for r in log_of(web, session)]
    assert elements.count("ROBOT RESPONSE") == 1 and elements.count("ROBOT APPROACH") == 2


def test_a_dropped_robot_s_turn_still_closes_and_is_replayed(web: Site) -> None:
    """Fault: the connection drops mid-stream; the window closes on time; resume gets it."""
    with connect(web) as ws:
        robot = Robot(ws)
        session = robot.hello(web.tokens["r1"], create={"answer_window": 0.3})["session"]
        robot.send("touch-samples", rate=100, sensors=SENSORS, samples=[[0.0] * 6] * 10)
        robot.send("ask", question=HEAD)
        say = robot.until("say")
        time.sleep(0.1)  # the pressed samples are newer than the question
        robot.send("touch-samples", rate=100, sensors=SENSORS, samples=[[0.8] + [0.0] * 5] * 5)
    time.sleep(0.8)  # the robot is gone past the window and its grace
    with connect(web) as ws:
        again = Robot(ws)
        again.hello(web.tokens["r1"], session=session, resume_from=say["seq"])
        reply = again.until("reply")
    assert reply["turn"] == 1 and reply["touch"] == "TOUCHED"
    records = log_of(web, session)
    assert [r["element"] for r in records] == ["ROBOT APPROACH", "HUMAN REACTION", "ROBOT RESPONSE"]
    assert [t["position"] for t in records[1]["touches"]] == ["HEAD"]


def test_emotion_features_step_the_model_at_its_rate(web: Site) -> None:
    with connect(web) as ws:
        robot = Robot(ws)
        robot.hello(web.tokens["r1"], create={"kind": "emotion-game", "feedback": "motion+face"})
        expressions = []
        for i in range(61):  # two seconds at 30 Hz
            robot.send("features", at=i / 30, features=LIKED)
        robot.send("ping")
        while (message := robot.recv())["type"] != "pong":
            expressions.append(message)
    assert [m["type"] for m in expressions] == ["expression"] * 20
    assert [m["step"] for m in expressions] == list(range(20))
    assert expressions[-1]["level"] >= 1 and expressions[-1]["score"] > 0


def test_frames_go_through_the_visual_features(web: Site) -> None:
    rng = np.random.default_rng(1)
    with connect(web) as ws:
        robot = Robot(ws)
        robot.hello(web.tokens["r1"], create={"kind": "emotion-game"})
        for i in range(12):
            frame = rng.integers(0, 255, size=(48, 64), dtype=np.uint8)
            data = base64.b64encode(frame.tobytes()).decode()
            robot.send("frame", at=i / 10, width=64, height=48, format="gray8", data=data)
        expression = robot.until("expression")
    assert expression["step"] == 0 and "face" in expression
    robot_log = [r for r in robot.seen if r["type"] == "error"]
    assert robot_log == []


def test_a_slow_face_detector_never_holds_up_the_socket(
    web: Site, monkeypatch: pytest.MonkeyPatch
) -> None:
    import empathy_rules.server._live as live

    analysed: list[float] = []

    class Slow:
        def feed(self, frame: Any) -> dict[str, Any]:
            time.sleep(0.3)
            analysed.append(float(frame[0, 0]))
            return {"facing": True, "face_motion_variance": 1.0}

    monkeypatch.setattr(live, "_video_features", lambda profile: Slow())
    with connect(web) as ws:
        robot = Robot(ws)
        robot.hello(web.tokens["r1"], create={"kind": "emotion-game"})
        for i in range(6):
            frame = np.full((48, 64), i, dtype=np.uint8)
            data = base64.b64encode(frame.tobytes()).decode()
            robot.send("frame", at=i / 10, width=64, height=48, format="gray8", data=data)
        robot.send("ping")
        assert robot.recv()["type"] == "pong"  # answered while the first frame is analysed
        assert robot.until("expression")["step"] == 0
    assert analysed[0] == 0.0 and 5.0 in analysed and len(analysed) < 6  # stale ones dropped


def _play_room(web: Site, steps: int) -> list[dict[str, Any]]:
    with connect(web) as wa, connect(web) as wb:
        a, b = Robot(wa), Robot(wb)
        a.hello(
            web.tokens["r1"], create={"kind": "emotion-game", "game": "tug-of-war", "room": "r"}
        )
        joined = b.hello(web.tokens["r2"], room="r")
        assert joined["player"] == "B" and joined["room"]["players"] == ["A", "B"]
        for i in range(steps + 1):
            a.send("features", at=i / 10, features=LIKED)
            b.send("features", at=i / 10, features=DISLIKED)
        seen_a = [a.until("expression") for _ in range(steps)]
        seen_b = [b.until("expression") for _ in range(steps)]
    assert [m["position"] for m in seen_a] == [m["position"] for m in seen_b]
    return seen_a


@pytest.mark.parametrize("absorbed", ["shared", "per-player"])
def test_tug_of_war_room_pairs_two_players_like_the_engine(tmp_path: Path, absorbed: str) -> None:
    steps = 30
    rules_dir = tmp_path / "rules"
    shutil.copytree(ROOT / "rules" / "default", rules_dir)
    games = rules_dir / "emotion" / "games.yaml"
    text = games.read_text("utf-8")
    games.write_text(text.replace("absorbed: shared", f"absorbed: {absorbed}"), "utf-8")
    kb = load(rules_dir)
    with site(tmp_path, kb=kb) as web:
        seen = _play_room(web, steps)
    rules: TugOfWarRules = kb.section("emotion-games")["tug-of-war"]
    assert rules.absorbed is SharedAbsorbed(absorbed)
    model = kb.section("emotion-models")[rules.model]
    trial = play_tug_of_war(model, rules, ([LIKED] * steps, [DISLIKED] * steps))
    assert [m["position"] for m in seen] == [s.offset for s in trial.steps]
    assert [m["players"]["A"]["state"]["absorbed"] for m in seen] == [
        s.a.absorbed for s in trial.steps
    ]
    assert [m["players"]["B"]["level"] for m in seen] == [s.b.level for s in trial.steps]
    assert seen[-1]["position"] > 0  # the robot likes A
    assert seen[-1]["players"]["B"]["level"] < 0


def test_a_room_made_on_one_process_is_joined_from_another_on_the_same_store(web: Site) -> None:
    from starlette.testclient import TestClient

    from empathy_rules.server import create_app, open_store

    other = create_app(KB, open_store(web.url))  # a second process on the same store
    with TestClient(other) as client, connect(web) as wa:
        Robot(wa).hello(
            web.tokens["r1"], create={"kind": "emotion-game", "game": "tug-of-war", "room": "r"}
        )
        with client.websocket_connect("/v1/live") as wb:
            b = Robot(wb)
            b.send("hello", token=web.tokens["r2"], room="nowhere")
            assert b.recv()["code"] == "room-not-found"
            joined = b.hello(web.tokens["r2"], room="r")  # the room is in the store
            assert joined["player"] == "B" and joined["room"]["players"] == ["A", "B"]


def test_an_operator_watches_and_plays_the_wizard(web: Site) -> None:
    with connect(web) as wr, connect(web) as wo:
        robot, operator = Robot(wr), Robot(wo)
        session = robot.hello(web.tokens["r1"], create={"wizard": True})["session"]
        operator.hello(web.tokens["op"], session=session)
        operator.send("watch", session=session)
        operator.send("ping")
        operator.until("pong")
        robot.send("ask", question=HEAD)
        robot.until("say")
        asked = operator.until("event")
        assert asked["event"]["type"] == "asked"
        operator.send(
            "wizard", turn=1, answer="AFFIRMATIVE", touch="MIS-TOUCHED", touched="abdomen"
        )
        reply = robot.until("reply")
        assert reply["wizard"] is True and reply["touch"] == "MIS-TOUCHED"
        assert operator.until("event")["event"]["type"] == "replied"
        # a robot may neither watch nor play the wizard
        robot.send("watch")
        error = robot.recv()
        while error["type"] != "error":
            error = robot.recv()
        assert error["code"] == "forbidden"


BAD: list[tuple[str, str]] = [
    ("{", "malformed-json"),
    ("[1, 2]", "body-not-object"),
    ('{"type": "nope", "seq": 5}', "unknown-type"),
    ('{"seq": 5}', "unknown-type"),
    ('{"type": "text", "seq": 5}', "invalid-field"),
    ('{"type": "text", "seq": 5, "utterance": 7}', "invalid-field"),
    ('{"type": "text", "seq": "5", "utterance": "hi"}', "invalid-field"),
    ('{"type": "text", "seq": 5, "utterance": "hi", "mood": 1}', "unknown-field"),
    ('{"type": "text", "seq": 5, "utterance": "hi", "turn": 7}', "turn-out-of-order"),
    ('{"type": "touch", "seq": 5, "position": "tail"}', "invalid-field"),
    ('{"type": "touch", "seq": 5, "position": "head", "at": NaN}', "invalid-field"),
    ('{"type": "touch", "seq": 5, "position": "head", "at": 1e999}', "invalid-field"),
    ('{"type": "touch-samples", "seq": 5, "rate": 100, "sensors": ["head"], "samples": [[1]]}',
     "invalid-field"),
    ('{"type": "touch-samples", "seq": 5, "rate": 100, "sensors": ' + json.dumps(SENSORS)
     + ', "samples": [[1, 2]]}', "invalid-field"),
    ('{"type": "audio", "seq": 5, "rate": 16000, "format": "pcm16", "data": "!!"}',
     "invalid-field"),
    ('{"type": "features", "seq": 5, "at": 0, "features": {"facing": true}}', "wrong-kind"),
    ('{"type": "wizard", "seq": 5, "turn": 1, "answer": "AFFIRMATIVE"}', "forbidden"),
    ('{"type": "hello", "seq": 5, "token": "x"}', "already-bound"),
    ("x" * (1024 * 1024 + 1), "frame-too-large"),
]  # fmt: skip


def test_bad_messages_get_a_code_and_a_sentence_and_the_session_goes_on(web: Site) -> None:
    with connect(web) as ws:
        robot = Robot(ws)
        session = robot.hello(web.tokens["r1"], create={"answer_window": 30})["session"]
        robot.send("ask", question=HEAD)
        robot.until("say")
        for text, code in BAD:
            robot.seq += 1
            ws.send_text(text.replace('"seq": 5', f'"seq": {robot.seq}'))
            error = robot.recv()
            assert error["type"] == "error" and error["code"] == code, (text[:80], error)
            assert error["message"] and "Traceback" not in error["message"]
        ws.send_bytes(b"\x00\x01")
        assert robot.recv()["code"] == "binary-frame"
        robot.send("text", utterance="Yes.")
        robot.send("touch", position="head")
        assert robot.until("reply")["touch"] == "TOUCHED"
        robot.seq = 1
        robot.send("ping")  # ping is not numbered against duplicates
        robot.send("text", utterance="again")
        assert robot.until("error")["code"] == "duplicate-seq"
    assert [r["element"] for r in log_of(web, session)].count("ROBOT RESPONSE") == 1


def test_a_socket_must_authenticate_first(web: Site) -> None:
    with connect(web) as ws:
        robot = Robot(ws)
        robot.send("ask", question=HEAD)
        assert robot.recv()["code"] == "not-authenticated"
        robot.send("hello", token="wrong")
        error = robot.recv()
        assert error["code"] == "unauthorized" and error["fatal"] is True
    with connect(web) as ws:
        robot = Robot(ws)
        robot.send("hello", token=web.tokens["r2"], session="s-0000000000000000")
        assert robot.recv()["code"] == "session-not-found"
        robot.send("hello", token=web.tokens["r2"])
        assert robot.recv()["code"] == "invalid-field"  # a robot's hello binds something


def test_a_silent_socket_is_closed_with_a_code(web: Site, monkeypatch: pytest.MonkeyPatch) -> None:
    import empathy_rules.server._live as live

    monkeypatch.setattr(live, "HELLO_SECONDS", 0.3)
    monkeypatch.setattr(live, "IDLE_SECONDS", 0.6)
    with connect(web) as ws:  # no hello in time
        error = Robot(ws).recv()
        assert (error["code"], error["fatal"]) == ("not-authenticated", True)
    with connect(web) as ws:  # messages keep it open; then silence closes it
        robot = Robot(ws)
        robot.hello(web.tokens["r1"], create={})
        for _ in range(3):
            time.sleep(0.3)
            robot.send("ping")
            assert robot.recv()["type"] == "pong"
        error = robot.recv()
        assert (error["code"], error["fatal"]) == ("idle-timeout", True)


def test_another_robot_s_session_is_not_found(web: Site) -> None:
    with connect(web) as ws:
        session = Robot(ws).hello(web.tokens["r1"], create={})["session"]
    with connect(web) as ws:
        robot = Robot(ws)
        robot.send("hello", token=web.tokens["r2"], session=session)
        assert robot.recv()["code"] == "session-not-found"


@pytest.mark.slow
def test_audio_is_recognised_and_the_reply_is_spoken(web: Site) -> None:
    """espeak-ng speech as PCM16 chunks at the profile's rate → recognised → the reply, spoken."""
    pytest.importorskip("pocketsphinx", reason="the `speech` extra (pocketsphinx) is missing")
    from empathy_rules.speech import EspeakSynthesizer, SpeechUnavailable, encode_pcm16
    from empathy_rules.speech import read_wav_bytes as read

    try:
        voice = EspeakSynthesizer(speed=120)
    except SpeechUnavailable as exc:
        pytest.skip(str(exc))
    rate, samples = read(voice.synthesize("yes I will", sample_rate=44_100))
    pcm = encode_pcm16(samples)
    with connect(web) as ws:
        robot = Robot(ws)
        robot.hello(web.tokens["r1"], create={"policy": "dbc", "answer_window": 30}, audio_out=True)
        robot.send("ask", question="QUESTION/HUNGRY")
        say = robot.until("say")
        assert say["audio"] and read(base64.b64decode(say["audio"]))[0] == 44_100
        step = int(rate * 0.1) * 2
        for start in range(0, len(pcm), step):
            chunk = base64.b64encode(pcm[start : start + step]).decode()
            robot.send("audio", rate=rate, format="pcm16", data=chunk)
        robot.send("audio-end")
        heard = robot.until("recognised")
        reply = robot.until("reply")
        spoken = robot.until("say")
    assert heard["utterance"] and {"yes", "i", "will"} & set(heard["utterance"].split())
    assert reply["utterance"] == heard["utterance"]
    assert spoken["text"] == reply["reply"] and spoken["audio"]


@settings(max_examples=400, deadline=None)
@given(
    st.dictionaries(
        st.sampled_from(["seq", "rate", "sensors", "samples", "data", "format", "extra"]),
        st.none()
        | st.booleans()
        | st.integers(-5, 2**54)
        | st.floats(allow_nan=False, allow_infinity=False)
        | st.text(max_size=3)
        | st.sampled_from(["f32le", "i16le", "AAAA"])
        | st.lists(st.text(max_size=3) | st.integers(), max_size=4)
        | st.lists(
            st.lists(st.floats(allow_nan=False, allow_infinity=False), max_size=3), max_size=3
        ),
    )
)
@example({"seq": 3, "rate": 100, "sensors": ["head"], "samples": [[0.0]]})
@example({"seq": 3, "rate": 0, "sensors": ["head"], "samples": []})
@example({"seq": 3, "rate": 100, "sensors": ["head"], "data": "AAAA", "format": "f32le"})
def test_the_hand_written_touch_samples_check_accepts_only_what_the_schema_does(
    fields: dict[str, Any],
) -> None:
    body = {"type": "touch-samples", **fields}
    if fields == {"seq": 3, "rate": 100, "sensors": ["head"], "samples": [[0.0]]}:
        assert _touch_ok(body)
    if fields == {"seq": 3, "rate": 100, "sensors": ["head"], "data": "AAAA", "format": "f32le"}:
        assert _touch_ok(body)
    if _touch_ok(body):
        assert jsonschema.Draft202012Validator(schema("live-touch-samples")).is_valid(body)


def test_the_live_channel_section_documents_every_code_and_message() -> None:
    from pathlib import Path as _Path

    from empathy_rules.server._live import LIVE_ERRORS

    doc = (_Path(__file__).resolve().parents[1] / "docs" / "server.md").read_text("utf-8")
    section = doc[doc.index("## The live channel") : doc.index("## For developers")]
    for code in LIVE_ERRORS:
        assert f"| `{code}` |" in section, code
    for kind in (*CLIENT_TYPES, *SERVER_TYPES):
        assert f"`{kind}`" in section, kind


def test_a_slow_socket_is_closed_and_its_session_keeps_the_messages(web: Site) -> None:
    import asyncio

    from empathy_rules.server._live import SEND_QUEUE, Connection, LiveHub

    class Stuck:
        """A socket whose sends never finish (a robot that stopped reading)."""

        client = None
        closed_with: int | None = None

        async def send_text(self, text: str) -> None:
            await asyncio.Event().wait()

        async def close(self, code: int = 1000) -> None:
            self.closed_with = code

    async def scenario() -> tuple[Connection, Any]:
        hub = LiveHub.of(web.client.app.state)
        who = await hub.state.auth.authenticate(web.tokens["r1"], "test")
        summary = await hub.service.create(who, {})
        channel = hub.channel(summary["session"], who, summary["kind"], summary)
        conn = Connection(Stuck(), hub)  # type: ignore[arg-type]
        channel.socket, conn.channel = conn, channel
        sender = asyncio.create_task(conn.sender())
        for i in range(SEND_QUEUE + 5):
            channel.emit({"type": "recognised", "utterance": f"u{i}"})
        await asyncio.sleep(0)
        sender.cancel()
        return conn, channel

    conn, channel = web.client.portal.call(scenario)
    assert conn.closed and conn.slow and channel.socket is None
    assert len(channel.replay(0)) == SEND_QUEUE + 5  # nothing the session sent is lost


_VALUES = (
    st.none()
    | st.booleans()
    | st.integers(-5, 2**54)
    | st.floats(-1e13, 1e13, allow_nan=False)
    | st.text(max_size=4)
    | st.sampled_from(["AFFIRMATIVE", "pcm16", "gray8", "head", ""])
    | st.lists(st.integers(0, 3), max_size=2)
)


@settings(max_examples=300, deadline=None)
@given(kind=st.sampled_from(CLIENT_TYPES), data=st.data())
def test_the_quick_checks_accept_only_what_the_schemas_do(kind: str, data: st.DataObject) -> None:
    from empathy_rules.server._live import _quick

    quick = _quick(kind)
    found = schema(f"live-{kind}")
    names = [*found["properties"], "extra"]
    fields = data.draw(st.dictionaries(st.sampled_from(names), _VALUES))
    body = {**fields, "type": kind} if data.draw(st.booleans()) else fields
    if quick is not None and quick(body):
        assert jsonschema.Draft202012Validator(found).is_valid(body), body
    required = [k for k in found["required"] if k not in ("type", "seq")]
    valid = {"type": kind, "seq": 1, **{k: _example(found["properties"][k]) for k in required}}
    if quick is not None and kind not in ("touch-samples", "hello"):
        assert quick(valid), valid  # the quick check does pass good messages


def _example(spec: dict[str, Any]) -> Any:
    if "enum" in spec:
        return spec["enum"][0]
    kind = spec.get("type")
    kind = kind[0] if isinstance(kind, list) else kind
    return {
        "string": "a" * max(1, spec.get("minLength", 0)),
        "integer": spec.get("minimum", 1),
        "number": spec.get("minimum", 8),
    }.get(str(kind))


def test_a_turn_the_store_refused_is_answered_again(web: Site) -> None:
    from empathy_rules.server import WireError

    service = web.client.app.state.sessions
    real = service.answer
    calls: list[int] = []

    async def flaky(*args: Any, **kwargs: Any) -> Any:
        calls.append(1)
        if len(calls) == 1:
            raise WireError("store-unavailable", "the store is away for a moment")
        return await real(*args, **kwargs)

    service.answer = flaky
    with connect(web) as ws:
        robot = Robot(ws)
        session = robot.hello(web.tokens["r1"], create={"answer_window": 30})["session"]
        robot.send("ask", question=HEAD)
        robot.until("say")
        robot.send("touch", position="head")
        robot.send("text", utterance="Yes.")
        assert robot.recv()["code"] == "store-unavailable"
        reply = robot.until("reply")  # a second later, without the robot doing anything
    assert reply["touch"] == "TOUCHED" and len(calls) == 2
    assert [r["element"] for r in log_of(web, session)].count("ROBOT RESPONSE") == 1
