"""Fuzzing the live channel: thousands of random and mutated messages on one session.

Every message gets an ``error`` with a code and a sentence, or its normal answer; nothing is
an ``internal-error``; every server message matches its schema; the socket stays open; and
afterwards the session still plays a normal turn and its log holds each component once.
"""

from __future__ import annotations

import json
import random
import time
from collections import Counter
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("starlette")

import jsonschema

from empathy_rules.server._bodies import schema
from empathy_rules.server._errors import CATALOGUE
from empathy_rules.server._live import CLIENT_TYPES, LIVE_ERRORS
from tests.server_support import site

MESSAGES = 5000
SECONDS = 120.0  # the loop stops here whatever the count (bounded in time)
SENSORS = ["head", "left-hand", "right-hand", "left-foot", "right-foot", "abdomen"]
QUESTIONS = ["REQUEST/TOUCH/HEAD", "QUESTION/HUNGRY", "QUESTION/PAIN", "NO/SUCH/QUESTION"]
VALID: list[dict[str, Any]] = [
    {"type": "ask", "question": "REQUEST/TOUCH/HEAD"},
    {"type": "ask"},
    {"type": "text", "utterance": "Yes, of course."},
    {"type": "text", "utterance": "No.", "turn": 1},
    {"type": "touch", "position": "head", "at": 0.5, "duration": 0.2, "pressure": 0.7},
    {"type": "touch-samples", "rate": 100, "sensors": SENSORS, "samples": [[0.0] * 6] * 5},
    {"type": "audio", "rate": 16000, "format": "pcm16", "data": "AAAAAA=="},
    {"type": "audio-end"},
    {"type": "features", "at": 1.0, "features": {"facing": True, "pitch_variance": 3.0}},
    {"type": "frame", "at": 1.0, "width": 8, "height": 8, "format": "gray8", "data": "A" * 88},
    {"type": "wizard", "turn": 1, "answer": "AFFIRMATIVE"},
    {"type": "watch"},
    {"type": "ack", "ack": 3},
    {"type": "hello", "token": "nope"},
]
ODD_VALUES: list[Any] = [
    None, True, False, 0, -1, 2**64, 1.5, -1e308, "", "x" * 3000, "ü\u0000\ud7ff", [], [1, [2]],
    {}, {"a": {"b": [None]}}, "head", "REQUEST/TOUCH/HEAD", 1e-320,
]  # fmt: skip


def mutate(rng: random.Random, seq: int) -> str | bytes:
    """One random or mutated message (text, occasionally bytes)."""
    roll = rng.random()
    if roll < 0.03:
        return bytes(rng.randrange(256) for _ in range(rng.randrange(1, 40)))
    if roll < 0.08:
        return "".join(
            rng.choice('{}[]":,0123456789abc \\tnNaIf-') for _ in range(rng.randrange(60))
        )
    if roll < 0.10:
        number = rng.choice(["NaN", "Infinity", "-Infinity", "1e999"])
        return f'{{"type": "text", "seq": {seq}, "utterance": "a", "at": {number}}}'
    if roll < 0.11:
        return "[" * rng.randrange(1, 5000)
    message = dict(rng.choice(VALID))
    message["seq"] = seq if rng.random() < 0.9 else rng.choice(ODD_VALUES)
    for _ in range(rng.randrange(0, 3)):
        action = rng.random()
        keys = list(message)
        if action < 0.3 and keys:
            message.pop(rng.choice(keys))
        elif action < 0.6 and keys:
            message[rng.choice(keys)] = rng.choice(ODD_VALUES)
        elif action < 0.75:
            message[rng.choice(["mood", "turn", "at", "type"])] = rng.choice(ODD_VALUES)
        elif action < 0.85:
            message["type"] = rng.choice([*CLIENT_TYPES, "nope", "HELLO", "say", "reply"])
        elif action < 0.92 and message.get("type") == "ask":
            message["question"] = rng.choice(QUESTIONS)
        else:
            message["samples"] = [
                [rng.choice([0.0, 1.0, 1e300, -5]) for _ in range(rng.choice([1, 6, 7]))]
            ]
    if message.get("type") in ("bye", "ping"):  # a bye ends the socket; pings mark the drains
        message["type"] = "ack"
    return json.dumps(message)


@pytest.mark.slow
def test_thousands_of_random_messages_never_break_the_session(tmp_path: Path) -> None:
    rng = random.Random(20261218)
    codes: Counter[str] = Counter()
    kinds: Counter[str] = Counter()
    with site(tmp_path) as web:
        web.client.app.state.live_grace = 0.0
        with web.client.websocket_connect("/v1/live") as ws:
            ws.send_text(json.dumps({"type": "hello", "seq": 1, "token": web.tokens["r1"],
                                     "create": {"answer_window": 0.05}}))  # fmt: skip
            session = ws.receive_json()["session"]
            started = time.monotonic()
            sent = 0
            seq = 1
            while sent < MESSAGES and time.monotonic() - started < SECONDS:
                seq += 1
                data = mutate(rng, seq)
                if isinstance(data, bytes):
                    ws.send_bytes(data)
                else:
                    ws.send_text(data)
                sent += 1
                if sent % 50 == 0:  # a ping marks the point every earlier message was handled
                    ws.send_text(json.dumps({"type": "ping", "seq": 0}))
                    _drain(ws, kinds, codes)
            ws.send_text(json.dumps({"type": "ping", "seq": 0}))
            _drain(ws, kinds, codes)
            time.sleep(0.3)  # a turn the fuzz left open closes on its timer
            ws.send_text(json.dumps({"type": "ping", "seq": 0}))
            _drain(ws, kinds, codes)
            web.client.app.state.live.grace = 60.0  # the last turn waits for its (late) answer
            seq = 10**9
            ws.send_text(json.dumps({"type": "ask", "seq": seq, "question": "QUESTION/HUNGRY"}))
            _drain(ws, kinds, codes, until="say")
            ws.send_text(json.dumps({"type": "text", "seq": seq + 1, "utterance": "Yes."}))
            final = _drain(ws, kinds, codes, until="reply")
        log = [
            json.loads(line) for line in web.get(f"/v1/sessions/{session}/log").text.splitlines()
        ]
    assert sent >= MESSAGES, f"only {sent} messages in {SECONDS} s"
    assert codes["internal-error"] == 0, codes
    assert set(codes) <= set(LIVE_ERRORS) | set(CATALOGUE), codes
    assert final["utterance"] == "Yes." and final["late"] in (False, True), {
        k: final[k] for k in ("turn", "utterance", "late", "wizard", "reply")
    }
    approach = [r["component"] for r in log if r["element"] == "ROBOT APPROACH"]
    response = [r["component"] for r in log if r["element"] == "ROBOT RESPONSE"]
    assert len(approach) == len(set(approach)) and len(response) == len(set(response))
    assert set(response) <= set(approach)
    assert kinds["reply"] == len(response), (kinds, len(response))
    print(f"{sent} messages: {dict(codes.most_common())}; replies {kinds['reply']}")


def _drain(
    ws: Any, kinds: Counter[str], codes: Counter[str], until: str = "pong"
) -> dict[str, Any]:
    while True:
        message: dict[str, Any] = ws.receive_json()
        jsonschema.Draft202012Validator(schema(f"live-{message['type']}")).validate(message)
        kinds[message["type"]] += 1
        if message["type"] == "error":
            codes[message["code"]] += 1
            assert message["message"] and "Traceback" not in message["message"]
            assert not message.get("fatal"), message
        if message["type"] == until:
            return message
