"""The server's own WebSocket protocol (``serve`` runs every socket on it) against real clients.

Each test runs uvicorn in a thread on 127.0.0.1 with ``ws=LiveWebSocketProtocol`` and talks to
it with the ``websockets`` client or raw bytes: the handshake, messages of every size and shape,
control frames, the closing handshake, protocol violations, keepalive, and a live turn.
"""

from __future__ import annotations

import base64
import contextlib
import itertools
import os
import socket
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("uvicorn")
pytest.importorskip("websockets")

import uvicorn
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

from empathy_rules import load_default
from empathy_rules.server import LiveWebSocketProtocol, ServerConfig, create_app, open_store
from empathy_rules.server._websocket import DIRECT_SEND, accept_key
from tests.server_support import add_principals, free_port, uvicorn_thread

PROTOCOL = "empathy_rules.server:LiveWebSocketProtocol"


async def echo(scope: dict[str, Any], receive: Any, send: Any) -> None:
    """An ASGI app: accept (or refuse ``/refuse``), then echo each message; ``close:N`` closes
    with code N; ``direct:`` answers through the direct-send extension."""
    if scope["type"] == "lifespan":
        while (await receive())["type"] != "lifespan.shutdown":
            await send({"type": "lifespan.startup.complete"})
        await send({"type": "lifespan.shutdown.complete"})
        return
    assert (await receive())["type"] == "websocket.connect"
    if scope["path"] == "/refuse":
        await send({"type": "websocket.close"})
        return
    await send({"type": "websocket.accept", "subprotocol": (scope["subprotocols"] or [None])[0]})
    while True:
        event = await receive()
        if event["type"] == "websocket.disconnect":
            return
        text = event.get("text")
        if text is not None and text.startswith("close:"):
            await send({"type": "websocket.close", "code": int(text[6:]), "reason": "asked"})
            return
        if text is not None and text.startswith("direct:"):
            assert scope["extensions"][DIRECT_SEND](text.upper()) >= 0
            continue
        if text is not None and text == "path":
            text = f"{scope['path']}?{scope['query_string'].decode()}"
        await send({"type": "websocket.send", "text": text, "bytes": event.get("bytes")})


@contextlib.contextmanager
def running(app: Any, **options: Any) -> Iterator[int]:
    """``app`` on uvicorn with the server's protocol, in a thread; its port."""
    port = free_port()
    config = uvicorn.Config(
        app, host="127.0.0.1", port=port, ws=PROTOCOL, log_level="warning", **options
    )
    with uvicorn_thread(config):
        yield port


@pytest.fixture(scope="module")
def port() -> Iterator[int]:
    with running(echo, ws_max_size=256 * 1024) as found:
        yield found


def request(path: str = "/x", key: bytes | None = None, version: bytes = b"13") -> bytes:
    """A WebSocket upgrade request."""
    key = base64.b64encode(os.urandom(16)) if key is None else key
    return (
        b"GET " + path.encode() + b" HTTP/1.1\r\nHost: t\r\nUpgrade: websocket\r\n"
        b"Connection: Upgrade\r\nSec-WebSocket-Key: " + key + b"\r\n"
        b"Sec-WebSocket-Version: " + version + b"\r\n\r\n"
    )


def handshake(port: int, head: bytes) -> tuple[socket.socket, bytes]:
    """A raw socket that sent ``head``, and the server's answer (up to its blank line)."""
    sock = socket.create_connection(("127.0.0.1", port), 5)
    sock.sendall(head)
    answer = b""
    while b"\r\n\r\n" not in answer:
        chunk = sock.recv(4096)
        if not chunk:
            break
        answer += chunk
    return sock, answer


def raw(port: int) -> socket.socket:
    """A raw socket that completed the handshake (its accept key checked)."""
    key = base64.b64encode(os.urandom(16))
    sock, answer = handshake(port, request(key=key))
    assert answer.startswith(b"HTTP/1.1 101"), answer
    assert b"sec-websocket-accept: " + accept_key(key) in answer
    return sock


def masked(opcode: int, payload: bytes, *, fin: bool = True, mask: bool = True) -> bytes:
    """One client frame."""
    key = os.urandom(4) if mask else b""
    size = len(payload)
    head = bytes([(0x80 if fin else 0) | opcode])
    flag = 0x80 if mask else 0
    if size < 126:
        head += bytes([flag | size])
    else:
        head += bytes([flag | 126]) + size.to_bytes(2, "big")
    body = bytes(b ^ key[i % 4] for i, b in enumerate(payload)) if mask else payload
    return head + key + body


def closing_code(sock: socket.socket) -> int:
    """The code of the closing frame the server sends next (skipping other frames)."""
    data = b""
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        chunk = sock.recv(65536)
        if not chunk:
            break
        data += chunk
        while len(data) >= 4:
            opcode, size, head = data[0] & 0x0F, data[1] & 0x7F, 2
            if size == 126:
                size, head = int.from_bytes(data[2:4], "big"), 4
            if opcode == 0x8:
                return int.from_bytes(data[2:4], "big")
            if len(data) < head + size:
                break
            data = data[head + size :]
    raise AssertionError("no closing frame")


def test_messages_of_every_size_and_shape_come_back_whole(port: int) -> None:
    with connect(f"ws://127.0.0.1:{port}/x", compression=None) as ws:
        for size in (0, 1, 125, 126, 127, 65535, 65536, 200_000):
            text = "é" * (size // 2) + "a" * (size % 2)
            ws.send(text)
            assert ws.recv(timeout=10) == text
        ws.send(b"\x00\xff" * 100)
        assert ws.recv(timeout=10) == b"\x00\xff" * 100
        ws.send([b"\x01", b"\x02" * 70_000])  # fragmented binary
        assert ws.recv(timeout=10) == b"\x01" + b"\x02" * 70_000
        ws.send(["frag", "mented ", "message"])  # a fragmented message
        assert ws.recv(timeout=10) == "fragmented message"
        ws.ping(b"hi").wait(10)
        ws.send("direct:on the extension")
        assert ws.recv(timeout=10) == "DIRECT:ON THE EXTENSION"


def test_the_scope_has_the_path_query_and_chosen_subprotocol(port: int) -> None:
    with connect(f"ws://127.0.0.1:{port}/a%20b?q=1", subprotocols=["v1"]) as ws:  # type: ignore[list-item]
        assert ws.subprotocol == "v1"
        ws.send("path")
        assert ws.recv(timeout=10) == "/a b?q=1"


def test_compression_offered_by_the_client_is_declined(port: int) -> None:
    with connect(f"ws://127.0.0.1:{port}/x") as ws:  # websockets offers permessage-deflate
        assert ws.response is not None
        assert "sec-websocket-extensions" not in ws.response.headers
        ws.send("plain")
        assert ws.recv(timeout=10) == "plain"


def test_a_message_over_the_size_limit_closes_the_clients_socket_with_1009(port: int) -> None:
    with connect(f"ws://127.0.0.1:{port}/x", compression=None, max_size=None) as ws:
        ws.send("x" * (300 * 1024))
        with pytest.raises(ConnectionClosed) as closed:
            ws.recv(timeout=10)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 1009


def test_the_closing_handshake_both_ways(port: int) -> None:
    with connect(f"ws://127.0.0.1:{port}/x") as ws:
        ws.send("close:4001")
        with pytest.raises(ConnectionClosed) as closed:
            ws.recv(timeout=10)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 4001
    with connect(f"ws://127.0.0.1:{port}/x") as ws:
        ws.close(4002, "bye")
        assert ws.close_code == 4002  # the server echoed our code


def test_a_refused_connection_is_403_and_a_broken_handshake_400(port: int) -> None:
    for head, status in (
        (request("/refuse"), b"403"),
        (request(key=b"short"), b"400"),
        (request(version=b"8"), b"426"),
        (request().replace(b"Sec-WebSocket-Key", b"X-Other"), b"400"),  # no key at all
        (request().replace(b"Sec-WebSocket-Version: 13\r\n", b""), b"426"),  # no version
    ):
        sock, answer = handshake(port, head)
        sock.close()
        assert answer.startswith(b"HTTP/1.1 " + status), answer


@pytest.mark.parametrize(
    ("frames", "code"),
    [
        ([masked(0x1, b"\xff\xfe")], 1007),  # text that is not UTF-8
        ([masked(0x1, b"plain", mask=False)], 1002),  # an unmasked client frame
        ([masked(0x0, b"lost")], 1002),  # a continuation without a message
        ([masked(0x1, b"a", fin=False), masked(0x1, b"b")], 1002),  # a message inside one
        ([masked(0x9, b"x", fin=False)], 1002),  # a fragmented control frame
        ([masked(0x9, b"x" * 126)], 1002),  # a control frame over 125 bytes
        ([masked(0x8, (1005).to_bytes(2, "big"))], 1002),  # a code a peer may not send
        ([masked(0x8, (2999).to_bytes(2, "big"))], 1002),  # an unassigned code
        ([masked(0x8, b"\x03\xe8\xff")], 1007),  # a reason that is not UTF-8
        ([masked(0x8, b"\x03")], 1002),  # a one-byte closing frame
        ([masked(0x3, b"")], 1002),  # a reserved opcode
        ([bytes([0x81 | 0x40, 0x80]) + b"\0\0\0\0"], 1002),  # a reserved bit
        (  # a fragmented message over the size limit
            [masked(0x2, b"x" * 65000, fin=False)] + [masked(0x0, b"x" * 65000, fin=False)] * 4,
            1009,
        ),
        ([bytes([0x82, 0x80 | 127]) + (1 << 20).to_bytes(8, "big")], 1009),  # a big header
    ],
)
def test_a_protocol_violation_closes_with_its_code(
    port: int, frames: list[bytes], code: int
) -> None:
    sock = raw(port)
    with contextlib.suppress(OSError):
        for data in frames:
            sock.sendall(data)
    assert closing_code(sock) == code
    sock.close()


def test_a_peer_that_does_not_answer_pings_is_closed() -> None:
    with running(echo, ws_ping_interval=0.2, ws_ping_timeout=0.3) as found:
        with connect(f"ws://127.0.0.1:{found}/x") as ws:  # websockets answers pings itself
            time.sleep(1.2)
            ws.send("still here")
            assert ws.recv(timeout=10) == "still here"
        sock = raw(found)  # a raw socket never answers
        assert closing_code(sock) == 1011
        sock.close()


def test_a_live_turn_and_its_resume_on_the_servers_protocol(tmp_path: Path) -> None:
    from empathy_rules.client import ClientError, RobotClient

    store = f"sqlite:///{tmp_path / 'ws.sqlite3'}"
    tokens = add_principals(store, r1="robot")
    app = create_app(load_default(), open_store(store), config=ServerConfig())
    with running(app, lifespan="on") as found:
        robot = RobotClient(f"http://127.0.0.1:{found}", tokens["r1"])
        with robot.live(create={"policy": "combined", "seed": 1}) as live:
            say = live.ask("REQUEST/TOUCH/HEAD")
            live.send("touch", position="head")
            reply = live.text("Yes, of course.")
            assert reply is not None
            assert reply["turn"] == say["turn"] and reply["touch"] == "TOUCHED"
            live.send("touch-samples", rate=100, sensors=["head"], samples=[[0.0]])
            with pytest.raises(ClientError) as refused:
                live.expect("pong")
            assert refused.value.code == "invalid-field"  # the profile has six sensors
            live.drop()
            welcome = live.resume()  # a new socket continues the session
            assert welcome["resumed"] and welcome["last_seq"] == 2  # say and reply
            session = live.session
        assert session is not None
        log = robot.log(session)
        assert [r["element"] for r in log] == ["ROBOT APPROACH", "HUMAN REACTION", "ROBOT RESPONSE"]


def test_the_protocol_is_what_serve_runs() -> None:
    from empathy_rules.cli._serve import WEBSOCKETS

    assert WEBSOCKETS["builtin"] == PROTOCOL
    assert PROTOCOL.rsplit(":", 1)[1] == LiveWebSocketProtocol.__name__


def _message_frames(payload: bytes, cuts: list[int], ping: bool) -> bytes:
    """A binary message as frames: fragmented at ``cuts``, with a ping between fragments."""
    bounds = [0, *sorted({c for c in cuts if 0 < c < len(payload)}), len(payload)]
    parts = [payload[a:b] for a, b in itertools.pairwise(bounds)] or [b""]
    frames = []
    for i, part in enumerate(parts):
        frames.append(masked(0x2 if i == 0 else 0x0, part, fin=i == len(parts) - 1))
        if ping and i == 0:
            frames.append(masked(0x9, b"p"))
    return b"".join(frames)


def _server_messages(sock: socket.socket, count: int) -> list[bytes]:
    """The payloads of the next ``count`` data frames the server sends (pongs skipped)."""
    data = b""
    found: list[bytes] = []
    deadline = time.monotonic() + 10
    while len(found) < count and time.monotonic() < deadline:
        chunk = sock.recv(65536)
        assert chunk, "the server closed the socket"
        data += chunk
        while len(data) >= 2:
            opcode, size, head = data[0] & 0x0F, data[1] & 0x7F, 2
            if size == 126:
                size, head = int.from_bytes(data[2:4], "big"), 4
            if len(data) < head + size:
                break
            if opcode != 0xA:
                found.append(data[head : head + size])
            data = data[head + size :]
    return found


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    st.lists(
        st.tuples(
            st.binary(max_size=40) | st.binary(min_size=126, max_size=400),  # both header sizes
            st.lists(st.integers(1, 399), max_size=3),
            st.booleans(),
        ),
        min_size=1,
        max_size=4,
    ),
    st.data(),
)
def test_frames_cut_at_any_byte_come_back_as_the_same_messages(
    port: int, messages: list[tuple[bytes, list[int], bool]], data: st.DataObject
) -> None:
    """However the socket's reads cut the frames (inside a header, a mask or a payload), the
    application gets the same messages: the parser keeps partial frames across reads."""
    stream = b"".join(_message_frames(p, cuts, ping) for p, cuts, ping in messages)
    reads = sorted(data.draw(st.sets(st.integers(1, len(stream) - 1), max_size=12)))
    sock = raw(port)
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    try:
        for a, b in itertools.pairwise([0, *reads, len(stream)]):
            sock.sendall(stream[a:b])
            time.sleep(0.002)  # loopback delivers each piece as its own read, mostly
        assert _server_messages(sock, len(messages)) == [p for p, _, _ in messages]
    finally:
        sock.close()
