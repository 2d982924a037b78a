"""Fuzz: thousands of random and mutated HTTP requests; never a 5xx, always a code."""

from __future__ import annotations

import asyncio
import json
import random
import time
from collections import Counter
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("starlette")

import httpx

from empathy_rules import load_default
from empathy_rules.server import CATALOGUE, ServerConfig, create_app, open_store
from tests.server_support import add_principals, auth

REQUESTS = 5_000
SECONDS = 90.0  # a bound, not a speed assertion: the loop stops early rather than hang CI

VALUES: list[Any] = [
    None, True, False, 0, -1, 1, 2, 10**30, 0.5, -1e308, 1e-320, "", "x", "head", "left-hand",
    "REQUEST/TOUCH/HEAD", "AFFIRMATIVE", "MIS-TOUCHED", "é\u0000\ud7ff", "a" * 3000, [], [1],
    {}, {"position": "head"}, [{"position": "head", "at": 1}], {"a": {"b": {"c": []}}},
]  # fmt: skip
RAW = [b"", b"{", b"}", b"null", b"[]", b'{"turn": NaN}', b'{"turn": -Infinity}', b"\xff",
       b'{"turn": 1e999}', b'{"a":' * 200, b'"' + b"x" * 70000 + b'"', b"{}" * 50,
       b'{"turn": 1, "turn": "2"}', b'{"features": {"pitch_variance": 1e400}}']  # fmt: skip
FIELDS = ["kind", "policy", "seed", "script", "answer_window", "question", "turn", "utterance",
          "touches", "said_at", "answer", "touch", "touched", "features", "at", "game", "model",
          "feedback", "label", "behaviour", "wizard", "speech_order", "room", "bogus"]  # fmt: skip


def _valid(rng: random.Random, sid: str, turn: int) -> tuple[str, str, Any]:
    choices = [
        ("POST", "/v1/sessions", {"policy": rng.choice(["combined", "tbc", "dbc"]), "seed": 1}),
        ("POST", "/v1/sessions", {"kind": "emotion-game", "game": "one-player"}),
        ("POST", f"/v1/sessions/{sid}/ask", {"question": "REQUEST/TOUCH/HEAD"}),
        ("POST", f"/v1/sessions/{sid}/answer",
         {"turn": turn, "utterance": "Yes.", "touches": [{"position": "head", "at": 0.5}]}),
        ("POST", f"/v1/sessions/{sid}/wizard", {"turn": turn, "answer": "NEGATIVE",
                                               "touch": "NON-TOUCHED"}),
        ("POST", f"/v1/sessions/{sid}/emotion", {"features": {"facing": True}, "at": 1.0}),
        ("GET", f"/v1/sessions/{sid}", None),
        ("GET", f"/v1/sessions/{sid}/log", None),
        ("GET", "/v1/sessions", None),
        ("GET", "/v1/profile", None),
    ]  # fmt: skip
    return rng.choice(choices)


def _mutate(rng: random.Random, body: Any) -> Any:
    if not isinstance(body, dict) or rng.random() < 0.1:
        return rng.choice(VALUES)
    body = dict(body)
    for _ in range(rng.randint(1, 3)):
        action = rng.random()
        if action < 0.4 and body:
            body[rng.choice(list(body))] = rng.choice(VALUES)
        elif action < 0.7:
            body[rng.choice(FIELDS)] = rng.choice(VALUES)
        elif body:
            body.pop(rng.choice(list(body)))
    return body


class _Web:
    """The app behind an in-process httpx client (no threads: thousands of requests fast)."""

    def __init__(self, client: Any, tokens: dict[str, str]) -> None:
        self.client = client
        self.tokens = tokens

    def headers(self, who: str = "r1") -> dict[str, str]:
        return auth(self.tokens[who])


async def _request(web: _Web, rng: random.Random, sid: str, turn: int) -> Any:
    method, path, body = _valid(rng, sid, turn)
    headers = web.headers(rng.choice(["r1", "r1", "r1", "r2", "op"]))
    roll = rng.random()
    if roll < 0.05:
        headers = {"Authorization": rng.choice(["", "Bearer", "Bearer x", "Token y"])}
    elif roll < 0.10:
        path = rng.choice(["/v1", "/v1/sessions/", f"/v1/sessions/{sid}/ask/x", "/v2/sessions",
                           f"/v1/sessions/{'z' * 100}/answer", "/v1/sessions/%00/log"])  # fmt: skip
    elif roll < 0.15:
        method = rng.choice(["PUT", "DELETE", "PATCH", "GET", "POST"])
    if rng.random() < 0.15:
        content = rng.choice(RAW)
    elif rng.random() < 0.15:
        data = bytearray(json.dumps(body if body is not None else {}).encode())
        for _ in range(rng.randint(1, 4)):
            if data:
                data[rng.randrange(len(data))] = rng.randrange(256)
        content = bytes(data)
    else:
        mutated = body if rng.random() < 0.3 else _mutate(rng, body)
        content = json.dumps(mutated).encode()
    if method == "GET":
        return await web.client.request(method, path, headers=headers)
    return await web.client.request(method, path, headers=headers, content=content)


async def _fuzz(web: _Web, rng: random.Random) -> tuple[int, Counter[int], Counter[str], str]:
    statuses: Counter[int] = Counter()
    codes: Counter[str] = Counter()
    created = await web.client.post("/v1/sessions", json={"seed": 1}, headers=web.headers())
    sid = created.json()["session"]
    deadline = time.monotonic() + SECONDS
    sent, turn = 0, 1
    while sent < REQUESTS and time.monotonic() < deadline:
        response = await _request(web, rng, sid, turn)
        sent += 1
        statuses[response.status_code] += 1
        if response.status_code >= 400:
            error = response.json()["error"]
            assert error["code"] in CATALOGUE and error["message"], response.text
            codes[error["code"]] += 1
        elif response.headers["content-type"].startswith("application/json"):
            reply = response.json()
            if reply.get("session") == sid and "reply" in reply:
                turn = reply["turn"] + 1
    return sent, statuses, codes, sid


def test_thousands_of_bad_requests_get_codes_and_the_session_survives(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'fuzz.sqlite3'}"
    tokens = add_principals(url, r1="robot", r2="robot", op="operator")
    config = ServerConfig(auth_failures=10**9, max_body=16 * 1024)
    app = create_app(load_default(), open_store(url), config=config)

    async def run() -> tuple[int, Counter[int], Counter[str], list[dict[str, Any]]]:
        transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
        async with httpx.AsyncClient(transport=transport, base_url="http://fuzz") as client:
            web = _Web(client, tokens)
            sent, statuses, codes, sid = await _fuzz(web, random.Random(20261218))
            await client.post(f"/v1/sessions/{sid}/close", json={}, headers=web.headers("op"))
            log = await client.get(f"/v1/sessions/{sid}/log", headers=web.headers("op"))
            return sent, statuses, codes, [json.loads(x) for x in log.text.splitlines()]

    sent, statuses, codes, records = asyncio.run(run())
    assert sent >= REQUESTS, f"only {sent} requests within the bound"
    assert not [s for s in statuses if s >= 500], (statuses, codes)
    assert statuses[200] + statuses[201] > 500 and sum(codes.values()) > 2000
    # the session still answers and its log holds each completed component exactly once
    seen = Counter((r["component"], r["element"]) for r in records)
    assert seen and max(seen.values()) == 1
    responses = {c for c, e in seen if e == "ROBOT RESPONSE"}
    assert len(responses) > 20
    assert all((c, "HUMAN REACTION") in seen and (c, "ROBOT APPROACH") in seen for c in responses)
    print(f"\nfuzz: {sent} requests, statuses {dict(sorted(statuses.items()))}")
