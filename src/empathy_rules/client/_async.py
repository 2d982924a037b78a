"""The asyncio client: :class:`AsyncRobotClient` (HTTP) and :class:`AsyncLiveSocket`."""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import Awaitable, Callable, Mapping, Sequence
from typing import Any

from empathy_rules.client._common import (
    ClientError,
    Retry,
    SocketState,
    error_of,
    idempotent,
    is_wanted,
)
from empathy_rules.client._sync import _httpx

__all__ = ["AsyncLiveSocket", "AsyncRobotClient"]


class AsyncRobotClient:
    """The HTTP API for one token, on asyncio (``async with`` closes it)."""

    def __init__(
        self, url: str, token: str, *, timeout: float = 10.0, retry: Retry | None = None
    ) -> None:
        self.url = url.rstrip("/")
        self.token = token
        self.timeout = timeout
        self.retry = Retry() if retry is None else retry
        """When a refused request is sent again (``overloaded``: after its ``retry_after``)."""
        self._http = _httpx().AsyncClient(
            base_url=self.url, headers={"Authorization": f"Bearer {token}"}, timeout=timeout
        )

    async def __aenter__(self) -> AsyncRobotClient:
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.aclose()

    async def aclose(self) -> None:
        """Close the HTTP connections."""
        await self._http.aclose()

    async def request(self, method: str, path: str, body: Mapping[str, Any] | None = None) -> Any:
        """One request; the JSON answer, or :class:`ClientError` with the server's code (sent
        again while the server says it is overloaded, as :attr:`retry` allows)."""
        waited, attempt = 0.0, 0
        payload = None if body is None else dict(body)
        while True:
            response = await self._http.request(method, path, json=payload)
            if response.status_code < 400:
                break
            error = error_of(
                response.status_code, response.text, response.headers.get("retry-after")
            )
            wait = self.retry.delay(error, attempt, waited, idempotent=idempotent(method, path))
            await asyncio.sleep(wait)
            waited, attempt = waited + wait, attempt + 1
        if "ndjson" in response.headers.get("content-type", ""):
            import json  # noqa: PLC0415

            return [json.loads(line) for line in response.text.splitlines() if line.strip()]
        return response.json() if response.content else None

    async def create_session(self, **body: Any) -> dict[str, Any]:
        """``POST /v1/sessions``."""
        found: dict[str, Any] = await self.request("POST", "/v1/sessions", body)
        return found

    async def ask(self, session: str, question: str | None = None) -> dict[str, Any]:
        """``POST /v1/sessions/{id}/ask``."""
        body = {} if question is None else {"question": question}
        found: dict[str, Any] = await self.request("POST", f"/v1/sessions/{session}/ask", body)
        return found

    async def answer(
        self,
        session: str,
        turn: int,
        utterance: str | None,
        touches: Sequence[Mapping[str, Any]] = (),
        said_at: float | None = None,
    ) -> dict[str, Any]:
        """``POST /v1/sessions/{id}/answer``."""
        body: dict[str, Any] = {"turn": turn, "utterance": utterance, "touches": list(touches)}
        if said_at is not None:
            body["said_at"] = said_at
        found: dict[str, Any] = await self.request("POST", f"/v1/sessions/{session}/answer", body)
        return found

    async def log(self, session: str) -> list[dict[str, Any]]:
        """``GET /v1/sessions/{id}/log``."""
        found: list[dict[str, Any]] = await self.request("GET", f"/v1/sessions/{session}/log")
        return found

    async def live(self, **hello: Any) -> AsyncLiveSocket:
        """A connected :class:`AsyncLiveSocket` after ``hello``."""
        socket = AsyncLiveSocket(self.url, self.token, timeout=self.timeout, retry=self.retry)
        await socket.connect(**hello)
        return socket


class AsyncLiveSocket(SocketState):
    """The live channel on asyncio: numbered messages, acknowledgements, resume."""

    async def connect(self, *, resume: bool = False, **hello: Any) -> dict[str, Any]:
        """Open the socket and say hello; ``resume`` continues after the last message seen."""
        from websockets.asyncio.client import connect  # noqa: PLC0415

        self._hello = dict(hello) or self._hello
        self._ws = await connect(
            self.url, open_timeout=self.timeout, max_size=4 * 1024 * 1024, compression=None
        )
        ws = self._ws

        async def say_hello() -> None:
            await ws.send(self.numbers.hello(self.token, self._hello, resume))

        self.welcome = await self._retried(say_hello, "welcome")
        return self.welcome

    async def _retried(
        self,
        send: Callable[[], Awaitable[Any]],
        kind: str,
        where: Callable[[dict[str, Any]], bool] | None = None,
    ) -> dict[str, Any]:
        """Send, then expect ``kind``; sent again while refused as :attr:`retry` allows."""
        waited, attempt = 0.0, 0
        while True:
            await send()
            try:
                return await self.expect(kind, where=where)
            except ClientError as error:
                wait = self.retry.delay(error, attempt, waited, idempotent=True)
            await asyncio.sleep(wait)
            waited, attempt = waited + wait, attempt + 1

    async def resume(self) -> dict[str, Any]:
        """Reconnect and resume: the server replays what was not seen."""
        await self.drop()
        return await self.connect(resume=True)

    async def drop(self) -> None:
        """Close the socket without ``bye``."""
        if self._ws is not None:
            with contextlib.suppress(Exception):
                await self._ws.close()
            self._ws = None

    async def __aenter__(self) -> AsyncLiveSocket:
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    async def close(self, *, close_session: bool = False) -> None:
        """Say ``bye`` and close."""
        if self._ws is not None:
            with contextlib.suppress(Exception):
                await self.send("bye", close=close_session)
            await self.drop()

    async def send(self, kind: str, **fields: Any) -> int:
        """Send one message; its ``seq``."""
        if self._ws is None:
            raise ClientError("not-connected", "connect() first")
        await self._ws.send(self.numbers.message(kind, fields))
        return self.numbers.seq

    async def recv(self, timeout: float | None = None) -> dict[str, Any]:
        """The next message (read-ahead ones first)."""
        if self.numbers.pending:
            return self.numbers.pending.popleft()
        if self._ws is None:
            raise ClientError("not-connected", "connect() first")
        text = await asyncio.wait_for(self._ws.recv(), self.timeout if timeout is None else timeout)
        return self.numbers.received(text)

    async def expect(
        self,
        kind: str,
        *,
        timeout: float | None = None,
        where: Callable[[dict[str, Any]], bool] | None = None,
    ) -> dict[str, Any]:
        """Read until a ``kind`` message (matching ``where``); an ``error`` raises."""
        deadline = time.monotonic() + (self.timeout if timeout is None else timeout)
        skipped: list[dict[str, Any]] = []
        try:
            while True:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise ClientError("timeout", f"no `{kind}` message in time")
                try:
                    message = await self.recv(left)
                except TimeoutError:
                    raise ClientError("timeout", f"no `{kind}` message in time") from None
                if is_wanted(message, kind, where):
                    return message
                skipped.append(message)
        finally:
            self.numbers.pending.extendleft(reversed(skipped))

    async def ack(self) -> None:
        """Acknowledge every stream message seen."""
        await self.send("ack", ack=self.numbers.server_seq)

    async def ask(self, question: str | None = None) -> dict[str, Any]:
        """Ask; the ``say`` of the question."""
        fields = {} if question is None else {"question": question}

        async def ask() -> None:
            await self.send("ask", **fields)

        return await self._retried(ask, "say", lambda m: "question" in m)

    async def text(self, utterance: str, *, wait: bool = True) -> dict[str, Any] | None:
        """Send an utterance; with ``wait`` the ``reply`` of the turn."""
        await self.send("text", utterance=utterance)
        return await self.expect("reply") if wait else None
