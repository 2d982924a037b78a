"""The HTTP API through TestClient: sessions, turns, idempotency, ownership, errors."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest

pytest.importorskip("starlette")
pytest.importorskip("httpx")

import itertools

from empathy_rules import Conversation, load_default
from empathy_rules.experiments import read_interaction_logs
from tests.server_support import Site, site

HEAD = "REQUEST/TOUCH/HEAD"


@pytest.fixture
def web(tmp_path: Path) -> Iterator[Site]:
    with site(tmp_path) as s:
        yield s


def test_a_turn_gives_the_respond_json_fields_and_the_paper_reply(web: Site) -> None:
    sid = web.session(policy="combined", seed=1)
    asked = web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD}).json()
    assert asked["turn"] == 1 and asked["question"] == HEAD and asked["speech"]
    reply = web.post(
        f"/v1/sessions/{sid}/answer",
        {"turn": 1, "utterance": "Yes, of course.", "touches": [{"position": "head", "at": 1.2}]},
    )
    assert reply.status_code == 200
    body = reply.json()
    assert body["answer"] == "AFFIRMATIVE" and body["touch"] == "TOUCHED"
    assert body["reply"] == "Thanks, how nice of you. I can forget a headache."
    assert {"meaning", "trace", "policy", "late", "turn", "session"} <= set(body)
    assert body["late"] is False


def test_mis_touched_and_non_touched_replies(web: Site) -> None:
    sid = web.session()
    web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    left = web.post(
        f"/v1/sessions/{sid}/answer",
        {"turn": 1, "utterance": "Sure.", "touches": [{"position": "left-hand", "at": 0.5}]},
    ).json()
    assert left["touch"] == "MIS-TOUCHED"
    web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    none = web.post(f"/v1/sessions/{sid}/answer", {"turn": 2, "utterance": None}).json()
    assert none["touch"] == "NON-TOUCHED"


def test_a_late_answer_is_silence_and_the_record_says_so(web: Site) -> None:
    sid = web.session(answer_window=2.0)
    web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    late = web.post(
        f"/v1/sessions/{sid}/answer", {"turn": 1, "utterance": "Yes.", "said_at": 5.0}
    ).json()
    assert late["late"] is True and late["answer"] == "NOTHING"


def test_answer_is_idempotent_by_turn_and_logs_once(web: Site) -> None:
    sid = web.session(seed=3)
    web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    first = web.post(f"/v1/sessions/{sid}/answer", {"turn": 1, "utterance": "No."})
    again = web.post(f"/v1/sessions/{sid}/answer", {"turn": 1, "utterance": "Yes!"})
    assert again.status_code == 200 and again.json() == first.json()
    lines = web.get(f"/v1/sessions/{sid}/log").text.splitlines()
    assert [json.loads(line)["element"] for line in lines] == [
        "ROBOT APPROACH",
        "HUMAN REACTION",
        "ROBOT RESPONSE",
    ]


def test_repeated_ask_returns_the_pending_turn_and_another_question_is_refused(web: Site) -> None:
    sid = web.session()
    first = web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD}).json()
    assert web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD}).json() == first
    other = web.post(f"/v1/sessions/{sid}/ask", {"question": "QUESTION/TEMPERATURE/COLD"})
    assert other.status_code == 409 and other.json()["error"]["code"] == "turn-pending"


def test_turn_out_of_order_and_no_pending_turn(web: Site) -> None:
    sid = web.session()
    nothing = web.post(f"/v1/sessions/{sid}/answer", {"turn": 1})
    assert nothing.status_code == 409 and nothing.json()["error"]["code"] == "no-pending-turn"
    web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    ahead = web.post(f"/v1/sessions/{sid}/answer", {"turn": 7})
    assert ahead.status_code == 409
    assert ahead.json()["error"]["code"] == "turn-out-of-order"
    assert "pending turn is 1" in ahead.json()["error"]["message"]


def test_the_script_asks_in_order_then_is_finished(tmp_path: Path) -> None:
    with site(tmp_path) as web:
        sid = web.session(script="paper-000", policy="tbc")
        summary = web.get(f"/v1/sessions/{sid}").json()
        assert summary["policy"] == "tbc" and summary["script"] == "paper-000"
        for turn in range(1, 14):
            asked = web.post(f"/v1/sessions/{sid}/ask", {}).json()
            assert asked["question"] == HEAD and asked["turn"] == turn and asked["pause"] == 60
            web.post(f"/v1/sessions/{sid}/answer", {"turn": turn})
        done = web.post(f"/v1/sessions/{sid}/ask", {})
        assert done.status_code == 409 and done.json()["error"]["code"] == "script-finished"


def test_speech_variants_never_repeat_back_to_back(web: Site) -> None:
    sid = web.session(seed=5)
    spoken = []
    for turn in range(1, 9):
        spoken.append(web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD}).json()["speech"])
        web.post(f"/v1/sessions/{sid}/answer", {"turn": turn})
    assert all(a != b for a, b in itertools.pairwise(spoken))


def test_another_robots_session_is_404_and_the_operator_sees_all(web: Site) -> None:
    mine = web.session("r1")
    theirs = web.session("r2")
    for path in (f"/v1/sessions/{theirs}", f"/v1/sessions/{theirs}/log"):
        response = web.get(path, "r1")
        assert response.status_code == 404
        assert response.json()["error"]["code"] == "session-not-found"
    refused = web.post(f"/v1/sessions/{theirs}/ask", {"question": HEAD}, "r1")
    assert refused.status_code == 404
    listed = {s["session"] for s in web.get("/v1/sessions", "r1").json()["sessions"]}
    assert listed == {mine}
    everything = {s["session"] for s in web.get("/v1/sessions", "op").json()["sessions"]}
    assert everything == {mine, theirs}
    assert web.post(f"/v1/sessions/{theirs}/ask", {"question": HEAD}, "op").status_code == 200


def test_the_wizard_is_for_operators_and_its_reply_is_logged_as_wizard(web: Site) -> None:
    sid = web.session("r1")
    web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD}, "r1")
    robot = web.post(f"/v1/sessions/{sid}/wizard", {"turn": 1, "answer": "AFFIRMATIVE"}, "r1")
    assert robot.status_code == 403 and robot.json()["error"]["code"] == "forbidden"
    wizard = web.post(
        f"/v1/sessions/{sid}/wizard",
        {"turn": 1, "answer": "AFFIRMATIVE", "touch": "MIS-TOUCHED", "touched": "left-hand"},
        "op",
    )
    assert wizard.status_code == 200, wizard.text
    conversation = Conversation(load_default())
    expected = conversation.respond_attributes(
        conversation.ask(HEAD), answer="AFFIRMATIVE", touch="MIS-TOUCHED", touched="left-hand"
    )
    assert wizard.json()["reply"] == expected.text and wizard.json()["wizard"] is True
    records = [json.loads(x) for x in web.get(f"/v1/sessions/{sid}/log", "r1").text.splitlines()]
    assert records[-1]["wizard"] is True


def test_the_log_is_what_metrics_interactions_reads(web: Site, tmp_path: Path) -> None:
    sid = web.session(seed=2)
    for turn in range(1, 4):
        web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
        web.post(f"/v1/sessions/{sid}/answer", {"turn": turn, "utterance": "Yes."})
    response = web.get(f"/v1/sessions/{sid}/log")
    assert response.headers["content-type"].startswith("application/x-ndjson")
    path = tmp_path / "session.jsonl"
    path.write_text(response.text, encoding="utf-8")
    log = read_interaction_logs([path])
    assert [c.component for c in log.components] == [1, 2, 3]
    assert {c.session for c in log.components} == {sid}


def test_emotion_steps_move_the_state_and_keep_the_score(web: Site) -> None:
    sid = web.session(kind="emotion-game", game="one-player", feedback="motion+face")
    liked = {"facing": True, "pitch_variance": 30.0, "face_motion_variance": 0.5}
    steps = [web.post(f"/v1/sessions/{sid}/emotion", {"features": liked, "at": i / 10}).json()
             for i in range(60)]  # fmt: skip
    assert [s["step"] for s in steps] == list(range(60))
    assert steps[-1]["state"]["friend"] > steps[0]["state"]["friend"]
    assert steps[-1]["score"] == sum(max(0, s["level"]) for s in steps)
    conversation = web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    assert conversation.status_code == 409 and conversation.json()["error"]["code"] == "wrong-kind"
    bad = web.post(f"/v1/sessions/{sid}/emotion", {"features": {"pitch_variance": -1.0}})
    assert bad.status_code == 422 and bad.json()["error"]["code"] == "invalid-field"


def test_a_closed_session_takes_no_more_turns_but_keeps_its_log(web: Site) -> None:
    sid = web.session()
    web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    web.post(f"/v1/sessions/{sid}/answer", {"turn": 1})
    assert web.post(f"/v1/sessions/{sid}/close", {}).json() == {"session": sid, "closed": True}
    closed = web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    assert closed.status_code == 409 and closed.json()["error"]["code"] == "session-closed"
    assert len(web.get(f"/v1/sessions/{sid}/log").text.splitlines()) == 3


@pytest.mark.parametrize(
    ("body", "status", "code"),
    [
        (b"{", 400, "malformed-json"),
        (b'{"turn": NaN}', 400, "malformed-json"),
        (b'{"turn": Infinity}', 400, "malformed-json"),
        (b"[1, 2]", 400, "body-not-object"),
        (b'{"turn": "1"}', 422, "invalid-field"),
        (b'{"turn": true}', 422, "invalid-field"),
        (b'{"turn": 1, "touches": [{"position": 3}]}', 422, "invalid-field"),
        (b'{"turn": 1, "touches": [{"position": "tail"}]}', 422, "invalid-field"),
        (b'{"turn": 1, "touches": "head"}', 422, "invalid-field"),
        (b'{"turn": 1, "extra": 1}', 422, "unknown-field"),
        (b'{"turn": 1, "said_at": 1e999}', 400, "malformed-json"),
        (b'{"turn": 1, "said_at": -1}', 422, "invalid-field"),
        (b"\xff\xfe", 400, "malformed-json"),
        (b'{"turn": ' + b"[" * 5000 + b"]" * 5000 + b"}", 400, "malformed-json"),
    ],
)
def test_bad_answer_bodies_are_4xx_with_a_code(
    web: Site, body: bytes, status: int, code: str
) -> None:
    sid = web.session()
    web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    response = web.client.post(f"/v1/sessions/{sid}/answer", content=body, headers=web.headers())
    assert response.status_code == status, response.text
    error = response.json()["error"]
    assert error["code"] == code and error["message"]


def test_unknown_names_are_422_with_their_code(web: Site) -> None:
    sid = web.session()
    cases = [
        ("/v1/sessions", {"policy": "tcb"}, "unknown-policy"),
        ("/v1/sessions", {"script": "paper-999"}, "unknown-script"),
        ("/v1/sessions", {"kind": "emotion-game", "model": "nobody"}, "unknown-model"),
        ("/v1/sessions", {"kind": "chat"}, "invalid-field"),
        (f"/v1/sessions/{sid}/ask", {"question": "REQUEST/TOUCH/HAED"}, "unknown-question"),
        (f"/v1/sessions/{sid}/ask", {}, "invalid-field"),
    ]
    for path, body, code in cases:
        response = web.post(path, body)
        assert response.status_code == 422, (path, body, response.text)
        assert response.json()["error"]["code"] == code
    assert (
        "did you mean"
        in web.post(f"/v1/sessions/{sid}/ask", {"question": "REQUEST/TOUCH/HAED"}).json()["error"][
            "message"
        ]
    )


def test_an_oversized_body_is_413(tmp_path: Path) -> None:
    with site(tmp_path, max_body=2048) as web:
        big = web.post("/v1/sessions", {"label": "x" * 4000})
        assert big.status_code == 413 and big.json()["error"]["code"] == "body-too-large"
        chunked = web.client.post(
            "/v1/sessions",
            content=iter([b'{"label": "', b"x" * 3000, b'"}']),
            headers=web.headers(),
        )
        assert chunked.status_code == 413


def test_routes_and_methods_that_do_not_exist(web: Site) -> None:
    assert web.get("/v1/nothing").json()["error"]["code"] == "not-found"
    wrong = web.get("/v1/sessions/s-1/ask")
    assert wrong.status_code == 405 and wrong.json()["error"]["code"] == "method-not-allowed"
    assert web.get("/v1/sessions/" + "x" * 300).status_code == 404


def test_health_metrics_profile_and_openapi(web: Site) -> None:
    sid = web.session()
    web.post(f"/v1/sessions/{sid}/ask", {"question": HEAD})
    web.post(f"/v1/sessions/{sid}/answer", {"turn": 1})
    web.post(f"/v1/sessions/{sid}/answer", {"turn": 1})  # a replay is not a turn
    web.post(f"/v1/sessions/{sid}/answer", {"turn": 9})
    assert web.client.get("/healthz").json() == {"status": "ok"}
    assert web.get("/metrics", "r1").status_code == 403
    text = web.get("/metrics", "op").text
    assert "empathy_rules_turns_total 1\n" in text
    assert 'empathy_rules_errors_total{code="turn-out-of-order"} 1' in text
    assert 'empathy_rules_operation_seconds_bucket{operation="answer",le="+Inf"} 1' in text
    assert "empathy_rules_open_sessions 1" in text
    assert 'empathy_rules_http_request_seconds_count{endpoint="answer"} 3' in text
    profile = web.get("/v1/profile").json()
    assert {s["id"] for s in profile["touch"]["sensors"]} >= {"head", "left-hand"}
    api = web.client.get("/v1/openapi.json").json()
    assert api["openapi"].startswith("3.") and "/v1/sessions/{session}/answer" in api["paths"]


def test_a_client_that_vanishes_mid_body_changes_nothing(tmp_path: Path) -> None:
    import asyncio

    from empathy_rules.server import ServerConfig, create_app, open_store
    from tests.server_support import add_principals

    url = f"sqlite:///{tmp_path / 'gone.sqlite3'}"
    tokens = add_principals(url, r1="robot")
    app = create_app(load_default(), open_store(url), config=ServerConfig())
    sent: list[dict[str, object]] = []
    messages: list[dict[str, object]] = [
        {"type": "http.request", "body": b'{"kind": "conv', "more_body": True},
        {"type": "http.disconnect"},
    ]

    async def receive() -> dict[str, object]:
        gone: dict[str, object] = {"type": "http.disconnect"}
        return messages.pop(0) if messages else gone

    async def send(message: dict[str, object]) -> None:
        sent.append(message)

    scope = {
        "type": "http", "method": "POST", "path": "/v1/sessions", "raw_path": b"/v1/sessions",
        "query_string": b"", "root_path": "", "scheme": "http", "http_version": "1.1",
        "headers": [(b"authorization", f"Bearer {tokens['r1']}".encode())],
        "client": ("127.0.0.1", 5000), "server": ("127.0.0.1", 8765),
    }  # fmt: skip

    async def run() -> int:
        await app(scope, receive, send)  # type: ignore[arg-type]
        store = open_store(url)
        await store.open()
        try:
            return len(await store.sessions(None))
        finally:
            await store.close()

    assert asyncio.run(run()) == 0
    assert not [m for m in sent if m.get("status") == 500]


def test_a_slow_body_is_408_and_the_server_goes_on(tmp_path: Path) -> None:
    import asyncio

    from empathy_rules.server import ServerConfig, create_app, open_store
    from tests.server_support import add_principals

    url = f"sqlite:///{tmp_path / 'slow.sqlite3'}"
    tokens = add_principals(url, r1="robot")
    app = create_app(load_default(), open_store(url), config=ServerConfig(body_timeout=0.2))
    sent: list[dict[str, object]] = []
    first: list[dict[str, object]] = [{"type": "http.request", "body": b"{", "more_body": True}]

    async def receive() -> dict[str, object]:
        if first:
            return first.pop()
        await asyncio.sleep(30)  # the rest never comes
        return {"type": "http.disconnect"}

    async def send(message: dict[str, object]) -> None:
        sent.append(message)

    scope = {
        "type": "http", "method": "POST", "path": "/v1/sessions", "raw_path": b"/v1/sessions",
        "query_string": b"", "root_path": "", "scheme": "http", "http_version": "1.1",
        "headers": [(b"authorization", f"Bearer {tokens['r1']}".encode())],
        "client": ("127.0.0.1", 5000), "server": ("127.0.0.1", 8765),
    }  # fmt: skip
    asyncio.run(asyncio.wait_for(app(scope, receive, send), 10))  # type: ignore[arg-type]
    assert [m["status"] for m in sent if m["type"] == "http.response.start"] == [408]
    body = json.loads(b"".join(m.get("body", b"") for m in sent if "body" in m))  # type: ignore[misc]
    assert body["error"]["code"] == "request-timeout"


def test_the_sqlite_store_is_private_to_its_owner(tmp_path: Path) -> None:
    import stat

    with site(tmp_path):
        pass
    mode = (tmp_path / "server.sqlite3").stat().st_mode
    assert stat.S_IMODE(mode) == 0o600
