"""A lean WebSocket protocol for uvicorn: ``serve`` runs every socket on it.

uvicorn's own WebSocket implementations hand each frame through the ``websockets`` (or
``wsproto``) state machine and pause and resume reading around every message. With 1,000
robots streaming touch samples, that framing cost the server more CPU than the turns: about
60 µs of a small message's 80 (a bare asyncio protocol reading the same frames: 20 µs). This
protocol parses RFC 6455 frames in one loop over the bytes received, unmasks them with
``websockets``' C helper, hands each message to the application through the ASGI queue, and
pauses reading only when the application falls ``ws_max_queue`` messages behind.

It also offers the application a send that needs no task and no ``await``: the ASGI
extension :data:`DIRECT_SEND` in the scope, a callable that writes one text message now and
returns the bytes still waiting in the socket's write buffer (-1 once the socket is closing),
so the live channel can tell a slow reader. Everything else is plain ASGI.

Supported: text and binary messages, fragmented or not; ping and pong; the closing handshake;
keepalive pings (uvicorn's ``ws_ping_interval`` and ``ws_ping_timeout``); ``ws_max_size``;
subprotocols. Not supported: extensions (permessage-deflate is declined, as RFC 6455 allows;
on loopback or a LAN it only costs CPU) and the denial-response extension
(``websocket.http.response``): a connection the application refuses gets ``403``.
"""

from __future__ import annotations

import asyncio
import base64
import binascii
import hashlib
import logging
import os
from collections.abc import Callable
from typing import Any, cast

_c_mask: Callable[[bytes, bytes], bytes] | None
try:
    from websockets.speedups import apply_mask as _c_mask
except ImportError:  # pragma: no cover - websockets comes with the server extra
    _c_mask = None

__all__ = ["DIRECT_SEND", "LiveWebSocketProtocol", "apply_mask"]

DIRECT_SEND = "empathy_rules.direct_send"
"""The ASGI scope extension holding the synchronous text send (see the module text)."""
GUID = b"258EAFA5-E914-47DA-95CA-C5AB0DC85B11"
MAX_HEAD = 64 * 1024
"""Largest handshake request (bytes)."""
CLOSE_TIMEOUT = 10.0
"""Seconds to wait for the peer's closing frame after ours."""

log = logging.getLogger("uvicorn.error")


def apply_mask(data: bytes, mask: bytes) -> bytes:
    """``data`` XOR the 4-byte ``mask`` repeated (RFC 6455 §5.3)."""
    if _c_mask is not None:
        found: bytes = _c_mask(data, mask)
        return found
    size = len(data)  # pragma: no cover - one big-integer XOR, still fast
    key = (mask * (size // 4 + 1))[:size]
    value = int.from_bytes(data, "little") ^ int.from_bytes(key, "little")
    return value.to_bytes(size, "little")


def accept_key(key: bytes) -> bytes:
    """``Sec-WebSocket-Accept`` for a client's ``Sec-WebSocket-Key``."""
    return base64.b64encode(hashlib.sha1(key + GUID).digest())


def frame(opcode: int, payload: bytes) -> bytes:
    """One unmasked, final server frame."""
    size = len(payload)
    if size < 126:
        return bytes((0x80 | opcode, size)) + payload
    if size < 65536:
        return bytes((0x80 | opcode, 126)) + size.to_bytes(2, "big") + payload
    return bytes((0x80 | opcode, 127)) + size.to_bytes(8, "big") + payload


_CLOSE_CODES = frozenset({1000, 1001, 1002, 1003, 1007, 1008, 1009, 1010, 1011, 1012, 1013, 1014})
"""Closing codes RFC 6455 §7.4 lets a peer send (and 3000-4999)."""


class ClientDisconnected(OSError):
    """A send on a socket whose peer has gone (Starlette reads an ``OSError`` as a
    disconnect, as it does uvicorn's own)."""


def _address(transport: asyncio.BaseTransport, name: str) -> tuple[str, int] | None:
    found = transport.get_extra_info(name)
    if isinstance(found, tuple | list) and len(found) >= 2:
        return str(found[0]), int(found[1])
    return None


class _Failed(Exception):
    """The peer broke the protocol: close with ``code``."""

    def __init__(self, code: int, reason: str) -> None:
        super().__init__(reason)
        self.code, self.reason = code, reason


class LiveWebSocketProtocol(asyncio.Protocol):
    """uvicorn's ``ws`` protocol class (``uvicorn.run(..., ws="empathy_rules.server.
    _websocket:LiveWebSocketProtocol")``): the handshake, frames and the ASGI interface."""

    def __init__(
        self,
        config: Any,
        server_state: Any,
        app_state: dict[str, Any],
        _loop: asyncio.AbstractEventLoop | None = None,
    ) -> None:
        if not config.loaded:
            config.load()  # pragma: no cover
        self.config = config
        self.app = config.loaded_app
        self.loop = _loop or asyncio.get_event_loop()
        self.app_state = app_state
        self.connections: set[Any] = server_state.connections
        self.tasks: set[asyncio.Task[None]] = server_state.tasks
        self.default_headers: list[tuple[bytes, bytes]] = server_state.default_headers
        self.max_size: int = config.ws_max_size
        self.max_queue: int = max(1, int(config.ws_max_queue))
        self.transport: asyncio.Transport | None = None
        self.scope: dict[str, Any] | None = None
        self.queue: asyncio.Queue[dict[str, Any]] = asyncio.Queue()
        self.buffer = b""
        self.key = b""
        self.accepted = False
        self.close_sent = False
        self.disconnected = False
        self.read_paused = False
        self.writable = asyncio.Event()
        self.writable.set()
        self.fragments: list[bytes] = []
        self.fragment_opcode = 0
        self.fragment_size = 0
        self.close_timer: asyncio.TimerHandle | None = None
        self.ping_timer: asyncio.TimerHandle | None = None
        self.ping_payload: bytes | None = None

    # -- asyncio.Protocol ----------------------------------------------------------------
    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        """The socket (handed over by uvicorn's HTTP protocol on the upgrade)."""
        self.connections.add(self)
        self.transport = cast("asyncio.Transport", transport)  # uvloop's is no subclass

    def connection_lost(self, exc: Exception | None) -> None:
        """The socket closed: the application hears ``websocket.disconnect``."""
        self._stop_timers()
        if not self.disconnected:
            code = 1005 if self.accepted else 1006
            self.queue.put_nowait({"type": "websocket.disconnect", "code": code})
        self.connections.discard(self)
        self.disconnected = True
        self.writable.set()
        if exc is None and self.transport is not None:
            self.transport.close()

    def eof_received(self) -> None:
        """The peer half-closed: the transport closes (``connection_lost`` follows)."""

    def pause_writing(self) -> None:
        """The write buffer is over its high-water mark."""
        self.writable.clear()

    def resume_writing(self) -> None:
        """The write buffer drained."""
        self.writable.set()

    def retire(self, within: float) -> None:
        """uvicorn's lame duck: a WebSocket cannot ask its client to reconnect elsewhere."""

    def shutdown(self) -> None:
        """The server stops: close with 1012 (service restart)."""
        self._stop_timers()
        if self.transport is None:
            return
        if self.accepted and not self.close_sent:
            self.disconnected = True
            self.queue.put_nowait({"type": "websocket.disconnect", "code": 1012})
            self.transport.write(frame(0x8, (1012).to_bytes(2, "big")))
            self.close_sent = True
        elif not self.accepted:
            self._respond(500, b"Internal Server Error")
        self.transport.close()

    def data_received(self, data: bytes) -> None:
        """Bytes from the socket: the handshake request first, then frames."""
        if self.buffer:
            data, self.buffer = self.buffer + data, b""
        if self.scope is None:
            end = data.find(b"\r\n\r\n")
            if end < 0:
                if len(data) > MAX_HEAD:
                    self._respond(431, b"Request header too large")
                    self._abort()
                else:
                    self.buffer = data
                return
            self._handshake(data[:end])
            data = data[end + 4 :]
            if not data or self.transport is None or self.transport.is_closing():
                return
        if self.close_sent and self.disconnected:
            return
        try:
            used = self._frames(data)
        except _Failed as exc:
            self._fail(exc.code, exc.reason)
            return
        if used < len(data):
            self.buffer = data[used:]

    # -- frames --------------------------------------------------------------------------
    def _frames(self, data: bytes) -> int:
        """Handle every whole frame in ``data``; the bytes used (the rest waits for more)."""
        pos, size = 0, len(data)
        while size - pos >= 6:
            first, second = data[pos], data[pos + 1]
            if first & 0x70:
                raise _Failed(1002, "reserved bits set: no extension was agreed")
            if not second & 0x80:
                raise _Failed(1002, "a client frame must be masked")
            length, head = second & 0x7F, pos + 2
            if length == 126:
                length, head = int.from_bytes(data[head : head + 2], "big"), head + 2
            elif length == 127:
                if size - pos < 10:
                    break
                length, head = int.from_bytes(data[head : head + 8], "big"), head + 8
            if length + self.fragment_size > self.max_size:
                raise _Failed(1009, f"a message over {self.max_size} bytes")
            end = head + 4 + length
            if end > size:
                break
            payload = apply_mask(data[head + 4 : end], data[head : head + 4])
            pos = end
            self._frame(first, payload)
            if self.close_sent:
                return size
        return pos

    def _frame(self, first: int, payload: bytes) -> None:
        opcode, fin = first & 0x0F, first & 0x80
        if opcode >= 0x8:
            self._control(opcode, bool(fin), payload)
        elif opcode == 0x0:
            if not self.fragment_opcode:
                raise _Failed(1002, "a continuation frame without a message")
            self.fragments.append(payload)
            self.fragment_size += len(payload)
            if fin:
                opcode, payload = self.fragment_opcode, b"".join(self.fragments)
                self.fragments, self.fragment_opcode, self.fragment_size = [], 0, 0
                self._message(opcode, payload)
        elif opcode not in (0x1, 0x2):
            raise _Failed(1002, f"unknown opcode {opcode}")
        elif self.fragment_opcode:
            raise _Failed(1002, "a new message inside a fragmented one")
        elif fin:
            self._message(opcode, payload)
        else:
            self.fragments, self.fragment_opcode = [payload], opcode
            self.fragment_size = len(payload)

    def _control(self, opcode: int, fin: bool, payload: bytes) -> None:
        if not fin or len(payload) > 125:
            raise _Failed(1002, "a control frame must be final and at most 125 bytes")
        if opcode == 0x8:
            self._peer_close(payload)
        elif opcode == 0x9:
            self._write(0xA, payload)
        elif opcode == 0xA:
            if payload == self.ping_payload:
                self.ping_payload = None
        else:
            raise _Failed(1002, f"unknown opcode {opcode}")

    def _message(self, opcode: int, payload: bytes) -> None:
        if self.close_sent:  # past our closing frame: only the peer's reply matters
            return
        if opcode == 0x1:
            try:
                event: dict[str, Any] = {"type": "websocket.receive", "text": payload.decode()}
            except UnicodeDecodeError:
                raise _Failed(1007, "a text message that is not UTF-8") from None
        else:
            event = {"type": "websocket.receive", "bytes": payload}
        self.queue.put_nowait(event)
        if not self.read_paused and self.queue.qsize() >= self.max_queue:
            self.read_paused = True
            assert self.transport is not None
            self.transport.pause_reading()

    def _peer_close(self, payload: bytes) -> None:
        if len(payload) == 1:
            raise _Failed(1002, "a closing frame of one byte")
        code = int.from_bytes(payload[:2], "big") if payload else 1005
        if payload and not (code in _CLOSE_CODES or 3000 <= code <= 4999):
            raise _Failed(1002, f"closing code {code} is not one a peer may send")
        try:
            reason = payload[2:].decode()
        except UnicodeDecodeError:
            raise _Failed(1007, "a closing reason that is not UTF-8") from None
        assert self.transport is not None
        if not self.close_sent:
            self.queue.put_nowait({"type": "websocket.disconnect", "code": code, "reason": reason})
            self.disconnected = True
            self._write(0x8, payload[:2])
            self.close_sent = True
        self.transport.close()

    def _fail(self, code: int, reason: str) -> None:
        """Close because the peer broke the protocol (RFC 6455 §7.1.7)."""
        if not self.close_sent and self.transport is not None:
            self.queue.put_nowait({"type": "websocket.disconnect", "code": code, "reason": reason})
            self.disconnected = True
            self._write(0x8, code.to_bytes(2, "big") + reason.encode()[:120])
            self.close_sent = True
        self._abort()

    def _write(self, opcode: int, payload: bytes) -> None:
        if self.transport is not None and not self.transport.is_closing():
            self.transport.write(frame(opcode, payload))

    def _abort(self) -> None:
        if self.transport is not None:
            self.transport.close()

    # -- the handshake -------------------------------------------------------------------
    def _handshake(self, head: bytes) -> None:
        """Check the upgrade request; start the application (it accepts or refuses)."""
        lines = head.split(b"\r\n")
        parts = lines[0].split(b" ")
        headers: list[tuple[bytes, bytes]] = []
        for line in lines[1:]:
            name, sep, value = line.partition(b":")
            if not sep:
                self._respond(400, b"Malformed request header")
                return self._abort()
            headers.append((name.strip().lower(), value.strip()))
        found = dict(headers)
        key = found.get(b"sec-websocket-key", b"")
        try:
            valid_key = len(base64.b64decode(key, validate=True)) == 16
        except (binascii.Error, ValueError):
            valid_key = False
        if (
            len(parts) != 3
            or parts[0] != b"GET"
            or b"websocket" not in found.get(b"upgrade", b"").lower()
            or b"upgrade" not in found.get(b"connection", b"").lower()
            or not valid_key
        ):
            self._respond(400, b"Failed to open a WebSocket connection: invalid request.\n")
            return self._abort()
        if found.get(b"sec-websocket-version") != b"13":
            self._respond(
                426, b"Unsupported WebSocket version", [(b"sec-websocket-version", b"13")]
            )
            return self._abort()
        self.key = key
        self.scope = self._scope(parts[1], headers)
        self.queue.put_nowait({"type": "websocket.connect"})
        task = self.loop.create_task(self.run_asgi())
        task.add_done_callback(self.tasks.discard)
        self.tasks.add(task)
        return None

    def _scope(self, target: bytes, headers: list[tuple[bytes, bytes]]) -> dict[str, Any]:
        assert self.transport is not None
        raw_path, _, query = target.partition(b"?")
        root = self.config.root_path
        subprotocols = [
            token.strip()
            for name, value in headers
            if name == b"sec-websocket-protocol"
            for token in value.decode("latin-1").split(",")
            if token.strip()
        ]
        from urllib.parse import unquote  # noqa: PLC0415 - once per socket

        return {
            "type": "websocket",
            "asgi": {"version": self.config.asgi_version, "spec_version": "2.4"},
            "http_version": "1.1",
            "scheme": "wss" if self.transport.get_extra_info("sslcontext") else "ws",
            "server": _address(self.transport, "sockname"),
            "client": _address(self.transport, "peername"),
            "root_path": root,
            "path": root + unquote(raw_path.decode("latin-1")),
            "raw_path": root.encode("ascii") + raw_path,
            "query_string": query,
            "headers": headers,
            "subprotocols": subprotocols,
            "state": self.app_state.copy(),
            "extensions": {DIRECT_SEND: self.send_text_now},
        }

    def _respond(
        self, status: int, body: bytes, headers: list[tuple[bytes, bytes]] | None = None
    ) -> None:
        """A plain HTTP response instead of the upgrade (the socket then closes)."""
        from http import HTTPStatus  # noqa: PLC0415 - refusals only

        if self.transport is None or self.transport.is_closing():
            return
        lines = [f"HTTP/1.1 {status} {HTTPStatus(status).phrase}".encode()]
        for name, value in [*self.default_headers, *(headers or [])]:
            lines.append(name + b": " + value)
        lines += [b"connection: close", b"content-type: text/plain; charset=utf-8"]
        lines.append(b"content-length: " + str(len(body)).encode())
        self.transport.write(b"\r\n".join(lines) + b"\r\n\r\n" + body)
        self.close_sent = True

    def _accept(self, message: dict[str, Any]) -> None:
        assert self.transport is not None
        lines = [
            b"HTTP/1.1 101 Switching Protocols",
            b"upgrade: websocket",
            b"connection: Upgrade",
            b"sec-websocket-accept: " + accept_key(self.key),
        ]
        for name, value in [*self.default_headers, *message.get("headers", [])]:
            lines.append(bytes(name) + b": " + bytes(value))
        if message.get("subprotocol"):
            lines.append(b"sec-websocket-protocol: " + str(message["subprotocol"]).encode())
        self.transport.write(b"\r\n".join(lines) + b"\r\n\r\n")
        self.accepted = True
        self._schedule_ping()

    # -- the ASGI side -------------------------------------------------------------------
    async def run_asgi(self) -> None:
        """Run the application on this socket's scope."""
        assert self.scope is not None
        try:
            result = await self.app(self.scope, self.receive, self.send)
        except ClientDisconnected:
            pass
        except BaseException:
            log.exception("Exception in ASGI application\n")
            if not self.accepted:
                self._respond(500, b"Internal Server Error")
        else:
            if not self.accepted and not self.close_sent:
                log.error("ASGI callable returned without completing handshake.")
                self._respond(500, b"Internal Server Error")
            elif result is not None:
                log.error("ASGI callable should return None, but returned '%s'.", result)
        if self.close_timer is None:
            self._abort()

    async def receive(self) -> dict[str, Any]:
        """The next ASGI event (reading resumes once the queue is half empty)."""
        message = await self.queue.get()
        if self.read_paused and self.queue.qsize() <= self.max_queue // 2:
            self.read_paused = False
            if self.transport is not None:
                self.transport.resume_reading()
        return message

    async def send(self, message: dict[str, Any]) -> None:
        """An ASGI event from the application: accept, a message, or close."""
        await self.writable.wait()
        kind = message["type"]
        if self.disconnected:
            raise ClientDisconnected()
        if not self.accepted:
            if kind == "websocket.accept":
                self._accept(message)
            elif kind == "websocket.close":
                self.queue.put_nowait({"type": "websocket.disconnect", "code": 1006})
                self._respond(403, b"")
                self._abort()
            else:
                raise RuntimeError(f"Expected ASGI message 'websocket.accept', got '{kind}'.")
            return
        if self.close_sent:
            raise ClientDisconnected()
        if kind == "websocket.send":
            text = message.get("text")
            if text is not None:
                self._write(0x1, text.encode())
            else:
                self._write(0x2, bytes(message.get("bytes") or b""))
        elif kind == "websocket.close":
            code, reason = int(message.get("code", 1000)), str(message.get("reason") or "")
            self.queue.put_nowait({"type": "websocket.disconnect", "code": code, "reason": reason})
            self._write(0x8, code.to_bytes(2, "big") + reason.encode()[:123])
            self.close_sent = True
            if self.read_paused and self.transport is not None:
                self.read_paused = False
                self.transport.resume_reading()
            self.close_timer = self.loop.call_later(CLOSE_TIMEOUT, self._abort)
        else:
            raise RuntimeError(f"Unexpected ASGI message '{kind}' on a WebSocket.")

    def send_text_now(self, text: str) -> int:
        """Write one text message now (the :data:`DIRECT_SEND` extension): the bytes then
        waiting in the write buffer, or -1 when the socket is closing or closed."""
        transport = self.transport
        if not self.accepted or self.close_sent or transport is None or transport.is_closing():
            return -1
        transport.write(frame(0x1, text.encode()))
        size: int = transport.get_write_buffer_size()
        return size

    # -- keepalive -----------------------------------------------------------------------
    def _schedule_ping(self) -> None:
        interval = self.config.ws_ping_interval
        if interval is not None and interval > 0 and not self.close_sent:
            self.ping_timer = self.loop.call_later(float(interval), self._ping)

    def _ping(self) -> None:
        """Ping the peer; if the previous ping is still unanswered after the timeout, close."""
        self.ping_timer = None
        if self.close_sent or self.transport is None or self.transport.is_closing():
            return
        self.ping_payload = os.urandom(4)
        self._write(0x9, self.ping_payload)
        timeout = self.config.ws_ping_timeout
        if timeout is None:
            self._schedule_ping()
            return
        self.ping_timer = self.loop.call_later(float(timeout), self._pong_due)

    def _pong_due(self) -> None:
        self.ping_timer = None
        if self.ping_payload is not None:
            self._fail(1011, "keepalive ping timeout")
            return
        interval = float(self.config.ws_ping_interval or 0) - float(self.config.ws_ping_timeout)
        self.ping_timer = self.loop.call_later(max(0.0, interval), self._ping)

    def _stop_timers(self) -> None:
        for timer in (self.ping_timer, self.close_timer):
            if timer is not None:
                timer.cancel()
        self.ping_timer = self.close_timer = None


SendText = Callable[[str], int]
"""The type of the :data:`DIRECT_SEND` extension."""
