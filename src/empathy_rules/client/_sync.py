"""The blocking client: :class:`RobotClient` (HTTP) and :class:`LiveSocket` (WebSocket)."""

from __future__ import annotations

import contextlib
import inspect
import time
from collections.abc import Callable, Mapping, Sequence
from types import TracebackType
from typing import Any

from empathy_rules.client._common import (
    ClientError,
    Retry,
    SocketState,
    error_of,
    idempotent,
    is_wanted,
)

__all__ = ["LiveSocket", "RobotClient"]


def _httpx() -> Any:
    try:
        import httpx  # noqa: PLC0415 - the `server` extra
    except ImportError:
        raise ClientError(
            "missing-extra", "the client needs httpx: pip install 'empathy-rules[server]'"
        ) from None
    return httpx


class RobotClient:
    """The HTTP API for one robot (or operator) token."""

    def __init__(
        self, url: str, token: str, *, timeout: float = 10.0, retry: Retry | None = None
    ) -> None:
        self.url = url.rstrip("/")
        self.token = token
        self.timeout = timeout
        self.retry = Retry() if retry is None else retry
        """When a refused request is sent again (``overloaded``: after its ``retry_after``)."""
        self._http = _httpx().Client(
            base_url=self.url, headers={"Authorization": f"Bearer {token}"}, timeout=timeout
        )

    def __enter__(self) -> RobotClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the HTTP connections."""
        self._http.close()

    def request(self, method: str, path: str, body: Mapping[str, Any] | None = None) -> Any:
        """One request; the JSON answer, or :class:`ClientError` with the server's code (sent
        again while the server says it is overloaded, as :attr:`retry` allows)."""
        waited, attempt = 0.0, 0
        while True:
            response = self._http.request(method, path, json=None if body is None else dict(body))
            if response.status_code < 400:
                break
            error = error_of(
                response.status_code, response.text, response.headers.get("retry-after")
            )
            wait = self.retry.delay(error, attempt, waited, idempotent=idempotent(method, path))
            time.sleep(wait)
            waited, attempt = waited + wait, attempt + 1
        if "ndjson" in response.headers.get("content-type", ""):
            import json  # noqa: PLC0415

            return [json.loads(line) for line in response.text.splitlines() if line.strip()]
        return response.json() if response.content else None

    def create_session(self, **body: Any) -> dict[str, Any]:
        """``POST /v1/sessions``."""
        found: dict[str, Any] = self.request("POST", "/v1/sessions", body)
        return found

    def ask(self, session: str, question: str | None = None) -> dict[str, Any]:
        """``POST /v1/sessions/{id}/ask``."""
        body = {} if question is None else {"question": question}
        found: dict[str, Any] = self.request("POST", f"/v1/sessions/{session}/ask", body)
        return found

    def answer(
        self,
        session: str,
        turn: int,
        utterance: str | None,
        touches: Sequence[Mapping[str, Any]] = (),
        said_at: float | None = None,
    ) -> dict[str, Any]:
        """``POST /v1/sessions/{id}/answer`` (times in seconds after the question)."""
        body: dict[str, Any] = {"turn": turn, "utterance": utterance, "touches": list(touches)}
        if said_at is not None:
            body["said_at"] = said_at
        found: dict[str, Any] = self.request("POST", f"/v1/sessions/{session}/answer", body)
        return found

    def emotion(
        self, session: str, features: Mapping[str, Any], at: float | None = None
    ) -> dict[str, Any]:
        """``POST /v1/sessions/{id}/emotion``: one step of the emotion model."""
        body: dict[str, Any] = {"features": dict(features)}
        if at is not None:
            body["at"] = at
        found: dict[str, Any] = self.request("POST", f"/v1/sessions/{session}/emotion", body)
        return found

    def log(self, session: str) -> list[dict[str, Any]]:
        """``GET /v1/sessions/{id}/log``: the session's records."""
        found: list[dict[str, Any]] = self.request("GET", f"/v1/sessions/{session}/log")
        return found

    def live(self, **hello: Any) -> LiveSocket:
        """A connected :class:`LiveSocket` (hello with ``create=``, ``session=`` or ``room=``)."""
        socket = LiveSocket(self.url, self.token, timeout=self.timeout, retry=self.retry)
        socket.connect(**hello)
        return socket


class LiveSocket(SocketState):
    """The live channel, blocking: numbered messages, acknowledgements, resume."""

    def connect(self, *, resume: bool = False, **hello: Any) -> dict[str, Any]:
        """Open the socket and say hello; ``resume`` continues after the last message seen."""
        from websockets.sync.client import connect  # noqa: PLC0415

        self._hello = dict(hello) or self._hello
        options: dict[str, Any] = {"open_timeout": self.timeout, "max_size": 4 * 1024 * 1024}
        if "legacy" in inspect.signature(connect).parameters:
            options["legacy"] = True  # a plain connection object, not only a context manager
        self._ws = connect(self.url, compression=None, **options)
        self.welcome = self._retried(
            lambda: self._ws.send(self.numbers.hello(self.token, self._hello, resume)), "welcome"
        )
        return self.welcome

    def _retried(
        self,
        send: Callable[[], Any],
        kind: str,
        where: Callable[[dict[str, Any]], bool] | None = None,
    ) -> dict[str, Any]:
        """Send, then expect ``kind``; sent again while refused as :attr:`retry` allows (used
        for ``hello`` and ``ask``, which a refusal left unapplied or which are safe twice)."""
        waited, attempt = 0.0, 0
        while True:
            send()
            try:
                return self.expect(kind, where=where)
            except ClientError as error:
                wait = self.retry.delay(error, attempt, waited, idempotent=True)
            time.sleep(wait)
            waited, attempt = waited + wait, attempt + 1

    def resume(self) -> dict[str, Any]:
        """Reconnect and resume: the server replays what was not seen."""
        self.drop()
        return self.connect(resume=True)

    def drop(self) -> None:
        """Close the socket without ``bye`` (as a vanished robot would)."""
        if self._ws is not None:
            with contextlib.suppress(Exception):
                self._ws.close()
            self._ws = None

    def __enter__(self) -> LiveSocket:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    def close(self, *, close_session: bool = False) -> None:
        """Say ``bye`` and close."""
        if self._ws is not None:
            with contextlib.suppress(Exception):
                self.send("bye", close=close_session)
            self.drop()

    def send(self, kind: str, **fields: Any) -> int:
        """Send one message; its ``seq``."""
        if self._ws is None:
            raise ClientError("not-connected", "connect() first")
        self._ws.send(self.numbers.message(kind, fields))
        return self.numbers.seq

    def recv(self, timeout: float | None = None) -> dict[str, Any]:
        """The next message (read-ahead ones first)."""
        if self.numbers.pending:
            return self.numbers.pending.popleft()
        if self._ws is None:
            raise ClientError("not-connected", "connect() first")
        return self.numbers.received(
            self._ws.recv(timeout=self.timeout if timeout is None else timeout)
        )

    def expect(
        self,
        kind: str,
        *,
        timeout: float | None = None,
        where: Callable[[dict[str, Any]], bool] | None = None,
    ) -> dict[str, Any]:
        """Read until a ``kind`` message (matching ``where``); an ``error`` raises, others wait."""
        deadline = time.monotonic() + (self.timeout if timeout is None else timeout)
        skipped: list[dict[str, Any]] = []
        try:
            while True:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise ClientError("timeout", f"no `{kind}` message in time")
                message = self.recv(left)
                if is_wanted(message, kind, where):
                    return message
                skipped.append(message)
        finally:
            self.numbers.pending.extendleft(reversed(skipped))

    def ack(self) -> None:
        """Acknowledge every stream message seen."""
        self.send("ack", ack=self.numbers.server_seq)

    def ask(self, question: str | None = None) -> dict[str, Any]:
        """Ask; the ``say`` of the question."""
        fields = {} if question is None else {"question": question}
        return self._retried(lambda: self.send("ask", **fields), "say", lambda m: "question" in m)

    def text(self, utterance: str, *, wait: bool = True) -> dict[str, Any] | None:
        """Send an utterance; with ``wait`` the ``reply`` of the turn."""
        self.send("text", utterance=utterance)
        return self.expect("reply") if wait else None
