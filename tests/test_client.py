"""The robot client (sync and asyncio) and ``robot-sim`` against a real uvicorn on loopback."""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("uvicorn")
pytest.importorskip("websockets")

import uvicorn

from empathy_rules import load_default
from empathy_rules.client import AsyncRobotClient, ClientError, LiveSocket, RobotClient, live_url
from empathy_rules.server import ServerConfig, create_app, open_store
from tests.conftest import RunCli
from tests.server_support import (
    add_principals,
    free_port,
    needs_redis,
    redis_server,
    uvicorn_thread,
)

HEAD = "REQUEST/TOUCH/HEAD"


class Served:
    def __init__(self, url: str, tokens: dict[str, str], app: Any) -> None:
        self.url, self.tokens, self.app = url, tokens, app


@contextlib.contextmanager
def serving(folder: Path) -> Iterator[Served]:
    """The app on uvicorn in a thread, on 127.0.0.1 and a free port; stopped afterwards."""
    store = f"sqlite:///{folder / 'client.sqlite3'}"
    tokens = add_principals(store, r1="robot", r2="robot", op="operator")
    app = create_app(load_default(), open_store(store), config=ServerConfig())
    app.state.live_grace = 0.3
    port = free_port()
    config = uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning", lifespan="on")
    with uvicorn_thread(config):
        yield Served(f"http://127.0.0.1:{port}", tokens, app)


@pytest.fixture(scope="module")
def served(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Served]:
    with serving(tmp_path_factory.mktemp("client")) as s:
        yield s


def test_live_url() -> None:
    assert live_url("http://h:1") == "ws://h:1/v1/live"
    assert live_url("https://h/base/") == "wss://h/base/v1/live"
    with pytest.raises(ValueError, match="not an http"):
        live_url("ftp://h")


def test_sync_client_http_and_live(served: Served) -> None:
    with RobotClient(served.url, served.tokens["r1"]) as robot:
        session = robot.create_session(policy="combined", seed=1)["session"]
        asked = robot.ask(session, HEAD)
        reply = robot.answer(session, asked["turn"], "Yes.", [{"position": "head", "at": 0.2}])
        assert reply["touch"] == "TOUCHED"
        assert [r["element"] for r in robot.log(session)][-1] == "ROBOT RESPONSE"
        with pytest.raises(ClientError) as refused:
            robot.answer(session, 9, "Yes.")
        assert refused.value.code in {"turn-out-of-order", "no-pending-turn"}
        with robot.live(create={"policy": "combined"}) as live:
            say = live.ask(HEAD)
            assert say["turn"] == 1 and say["text"]
            live.send("touch", position="left-hand")
            answered = live.text("OK.")
            assert answered is not None and answered["touch"] == "MIS-TOUCHED"
            live.ack()


def test_sync_socket_resumes_after_a_drop(served: Served) -> None:
    robot = RobotClient(served.url, served.tokens["r1"])
    live = robot.live(create={"answer_window": 0.3})
    live.ask(HEAD)
    live.drop()  # vanished mid-turn; the server closes the window without us
    time.sleep(0.8)
    welcome = live.resume()
    assert welcome["resumed"] is True and welcome["replayed"] == 1
    assert live.expect("reply")["touch"] == "NON-TOUCHED"
    live.close()
    robot.close()


def test_async_client(served: Served) -> None:
    async def play() -> dict[str, Any]:
        async with AsyncRobotClient(served.url, served.tokens["r2"]) as robot:
            live = await robot.live(create={"policy": "dbc"})
            await live.ask("QUESTION/HUNGRY")
            reply = await live.text("Yes, I am hungry.")
            await live.close(close_session=True)
            assert reply is not None
            with pytest.raises(ClientError) as refused:
                await robot.ask("s-0000000000000000", HEAD)
            assert refused.value.code == "session-not-found"
            return reply

    reply = asyncio.run(play())
    assert reply["policy"] == "dbc" and reply["answer"]


@pytest.mark.slow
def test_robot_sim_plays_a_conversation_and_a_game(
    served: Served, cli: RunCli, tmp_path: Path
) -> None:
    script = tmp_path / "turns.yaml"
    script.write_text(
        "turns:\n"
        "  - {question: REQUEST/TOUCH/HEAD, say: 'Yes, of course.', touch: head, after: 0}\n"
        "  - {question: REQUEST/TOUCH/HEAD, say: 'No.', touch: abdomen, after: 0}\n"
    )
    code, out, err = cli(
        "robot-sim", "--url", served.url, "--token", served.tokens["r1"], "--script", str(script)
    )
    assert code == 0, err
    assert "TOUCHED" in out and "MIS-TOUCHED" in out
    code, out, err = cli(
        "robot-sim", "--url", served.url, "--token", served.tokens["r1"], "--turns", "2",
        "--participant", "cooperative", "--samples", "--delay", "0", "--json",
    )  # fmt: skip
    assert code == 0, err
    assert out.count('"type": "reply"') == 2 and '"touch": "TOUCHED"' in out
    code, out, err = cli(
        "robot-sim", "--url", served.url, "--token", served.tokens["r2"], "--participant", "low",
        "--seconds", "1",
    )  # fmt: skip
    assert code == 0, err
    assert out.count("step ") >= 9
    code, _, err = cli("robot-sim", "--url", served.url, "--token", "wrong")
    assert code == 1 and "unauthorized" in err


@contextlib.contextmanager
def serving_store(store: str) -> Iterator[Served]:
    """The app on its own uvicorn thread over an existing store URL."""
    app = create_app(load_default(), open_store(store), config=ServerConfig())
    port = free_port()
    config = uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning", lifespan="on")
    with uvicorn_thread(config):
        yield Served(f"http://127.0.0.1:{port}", {}, app)


@needs_redis
def test_a_robot_resumes_its_live_session_on_another_server_process(tmp_path: Path) -> None:
    """Scale-out: the socket drops from one server, the robot resumes on another on Redis."""
    with redis_server(tmp_path) as redis:
        tokens = add_principals(redis.url, r1="robot")
        with serving_store(redis.url) as one, serving_store(redis.url) as two:
            first = LiveSocket(one.url, tokens["r1"])
            first.connect(create={"answer_window": 30, "seed": 3})
            say = first.ask(HEAD)
            touched = first.send("touch", position="head")
            first.send("ping")
            first.expect("pong")  # the touch was applied ...
            time.sleep(0.3)  # ... and its turn's inputs noted in the store (batched, ms)
            first.drop()  # gone mid-turn; the next connection lands on the other process
            again = LiveSocket(two.url, tokens["r1"])
            again.numbers = first.numbers  # the robot keeps its numbering
            welcome = again.connect(resume=True)
            assert welcome["resumed"] is True and welcome["pending"]["turn"] == say["turn"]
            # the open turn's inputs are in the store: this process has the touch already
            assert welcome["last_client_seq"] == touched
            reply = again.text("Yes, of course.")  # so the robot sends only what came after
            again.close()
            assert reply is not None and reply["turn"] == say["turn"]
            assert (reply["answer"], reply["touch"]) == ("AFFIRMATIVE", "TOUCHED")
            log = RobotClient(two.url, tokens["r1"]).log(str(first.session))
    elements = [r["element"] for r in log]
    assert elements == ["ROBOT APPROACH", "HUMAN REACTION", "ROBOT RESPONSE"]


def test_the_starlette_test_client_imports_without_a_deprecation_warning() -> None:
    """The test extra brings httpx2, starlette.testclient's supported transport (on plain
    httpx it warns that it is deprecated, a ``StarletteDeprecationWarning``, which is a
    UserWarning); no filter hides it: every warning is an error here."""
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-W", "error", "-c", "import starlette.testclient"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]
