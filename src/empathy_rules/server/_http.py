"""The HTTP endpoints: each parses and checks its body, asks the SessionService, answers JSON.

Dependencies come from ``request.app.state`` (set by :func:`create_app`): ``sessions``
(the SessionService), ``auth`` (the Authenticator), ``metrics``, ``config`` and ``kb``.
"""

from __future__ import annotations

import asyncio
from importlib import resources
from typing import Any

from starlette.requests import Request
from starlette.responses import JSONResponse, PlainTextResponse, Response

from empathy_rules.server._auth import Principal, bearer
from empathy_rules.server._bodies import parse_json, validate
from empathy_rules.server._errors import WireError
from empathy_rules.server._gate import exposition
from empathy_rules.server._json import dumps

__all__ = [
    "answer",
    "ask",
    "close_session",
    "create_session",
    "emotion_step",
    "get_session",
    "healthz",
    "list_sessions",
    "metrics",
    "openapi",
    "profile",
    "read_body",
    "session_log",
    "who",
    "wizard",
]


class _JSON(JSONResponse):
    """JSON without NaN, in UTF-8."""

    def render(self, content: Any) -> bytes:
        return dumps(content).encode("utf-8")


async def who(request: Request) -> Principal:
    """The request's principal (``Authorization: Bearer TOKEN``)."""
    address = request.client.host if request.client else "unknown"
    token = bearer(request.headers.get("authorization"))
    principal: Principal = await request.app.state.auth.authenticate(token, address)
    return principal


async def read_body(request: Request, name: str) -> dict[str, Any]:
    """The request's JSON body, within the size limit, checked against schema ``name``."""
    limit: int = request.app.state.config.max_body
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > limit:
        raise WireError("body-too-large", f"the body is over the limit of {limit} bytes")
    seconds: float = request.app.state.config.body_timeout
    try:
        async with asyncio.timeout(seconds):
            data = await _read(request, limit)
    except TimeoutError:
        raise WireError(
            "request-timeout", f"the body did not arrive within {seconds:g} s"
        ) from None
    return validate(name, parse_json(data))


async def _read(request: Request, limit: int) -> bytes:
    chunks: list[bytes] = []
    size = 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise WireError("body-too-large", f"the body is over the limit of {limit} bytes")
        chunks.append(chunk)
    return b"".join(chunks)


def _session(request: Request) -> str:
    return str(request.path_params["session"])


# -- service endpoints ------------------------------------------------------------------------
async def healthz(request: Request) -> Response:
    """``{"status": "ok"}`` when the store answers (503 ``store-unavailable`` otherwise)."""
    if not await request.app.state.sessions.store.ping():
        raise WireError("store-unavailable", "the session store does not answer")
    return _JSON({"status": "ok"})


async def metrics(request: Request) -> Response:
    """Prometheus text (operator token)."""
    principal = await who(request)
    if not principal.is_operator:
        raise WireError("forbidden", "only an operator token may read the metrics")
    try:
        open_sessions: int | None = await request.app.state.sessions.store.open_sessions()
    except WireError:
        open_sessions = None
    sessions = request.app.state.sessions
    text = request.app.state.metrics.render(open_sessions)
    text += exposition(sessions.admission, getattr(sessions.store, "slots", None))
    return PlainTextResponse(text, media_type="text/plain; version=0.0.4")


async def openapi(request: Request) -> Response:
    """The OpenAPI description of this API."""
    text = resources.files("empathy_rules.server").joinpath("openapi.json").read_text("utf-8")
    return Response(text, media_type="application/json")


async def profile(request: Request) -> Response:
    """The device profile: touch positions, sample rates, feature names (for drawing zones)."""
    await who(request)
    return _JSON(request.app.state.profile)


# -- sessions ---------------------------------------------------------------------------------
async def create_session(request: Request) -> Response:
    """``POST /v1/sessions`` -> 201 with the session's summary."""
    principal = await who(request)
    request.app.state.sessions.door("create", f"+{principal.name}")  # before the body
    body = await read_body(request, "create-session")
    return _JSON(await request.app.state.sessions.create(principal, body), status_code=201)


async def list_sessions(request: Request) -> Response:
    """``GET /v1/sessions``: the sessions this token may see."""
    principal = await who(request)
    return _JSON({"sessions": await request.app.state.sessions.list(principal)})


async def get_session(request: Request) -> Response:
    """``GET /v1/sessions/{id}``."""
    principal = await who(request)
    return _JSON(await request.app.state.sessions.get(principal, _session(request)))


async def ask(request: Request) -> Response:
    """``POST /v1/sessions/{id}/ask`` ``{"question"?}``."""
    principal = await who(request)
    request.app.state.sessions.door("ask", _session(request))  # before the body is read
    body = await read_body(request, "ask")
    reply = await request.app.state.sessions.ask(
        principal, _session(request), body.get("question"), checked=True
    )
    return _JSON(reply)


async def answer(request: Request) -> Response:
    """``POST /v1/sessions/{id}/answer`` ``{"turn", "utterance", "touches", "said_at"?}``."""
    principal = await who(request)
    body = await read_body(request, "answer")
    reply = await request.app.state.sessions.answer(
        principal,
        _session(request),
        int(body["turn"]),
        body.get("utterance"),
        body.get("touches", []),
        body.get("said_at"),
        checked=True,
    )
    return _JSON(reply)


async def wizard(request: Request) -> Response:
    """``POST /v1/sessions/{id}/wizard`` (operator) ``{"turn", "answer", "touch"?, "touched"?}``."""
    principal = await who(request)
    body = await read_body(request, "wizard")
    reply = await request.app.state.sessions.wizard(
        principal,
        _session(request),
        int(body["turn"]),
        body["answer"],
        body.get("touch"),
        body.get("touched"),
        body.get("utterance"),
    )
    return _JSON(reply)


async def emotion_step(request: Request) -> Response:
    """``POST /v1/sessions/{id}/emotion`` ``{"features": {...}, "at"?}``: one model step."""
    principal = await who(request)
    body = await read_body(request, "emotion-step")
    reply = await request.app.state.sessions.emotion_step(
        principal, _session(request), body["features"], body.get("at")
    )
    return _JSON(reply)


async def close_session(request: Request) -> Response:
    """``POST /v1/sessions/{id}/close``."""
    principal = await who(request)
    await read_body(request, "close")
    await request.app.state.sessions.close(principal, _session(request))
    return _JSON({"session": _session(request), "closed": True})


async def session_log(request: Request) -> Response:
    """``GET /v1/sessions/{id}/log``: JSON Lines, the format ``empathy-rules metrics`` reads."""
    principal = await who(request)
    lines = await request.app.state.sessions.log_lines(principal, _session(request))
    return Response(
        "".join(line + "\n" for line in lines), media_type="application/x-ndjson; charset=utf-8"
    )
