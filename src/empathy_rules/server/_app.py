"""The Starlette application: the route list, the error handling, the lifespan.

``create_app(kb, store, config=...)`` builds the SessionService and puts it (and the
authenticator, metrics and settings) on ``app.state`` for every endpoint, the live channel's
included. Every error reaches the client as ``{"error": {"code", "message"}}``; a bug is
logged here with its traceback and answered ``internal-error`` without one.
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import importlib
import json
import logging
import math
import os
import time
from collections.abc import AsyncIterator, Callable
from typing import TYPE_CHECKING, Any

from starlette.applications import Starlette
from starlette.exceptions import HTTPException
from starlette.requests import ClientDisconnect, Request
from starlette.responses import JSONResponse, Response
from starlette.routing import BaseRoute, Route
from starlette.types import ASGIApp, Message, Receive, Scope, Send
from starlette.websockets import WebSocket

from empathy_rules.server import _http as http
from empathy_rules.server._auth import Authenticator, FailureLimiter
from empathy_rules.server._config import ServerConfig
from empathy_rules.server._errors import WireError, error_body
from empathy_rules.server._metrics import Metrics
from empathy_rules.server._sessions import SessionService
from empathy_rules.server._store import Store, open_store

if TYPE_CHECKING:
    from empathy_rules import KnowledgeBase

__all__ = ["CONFIG_ENV", "GC_THRESHOLDS", "app_from_env", "create_app", "routes", "tune_gc"]

CONFIG_ENV = "EMPATHY_RULES_SERVE_CONFIG"
LIVE_PATH = "/v1/live"
"""The live channel's path (``server._live.live_routes`` declares the same route)."""
log = logging.getLogger("empathy_rules.server")


def _optional_routes(module: str, function: str) -> list[BaseRoute]:
    """Routes another part of the server adds (the live channel, the pages), if present."""
    try:
        found = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name == module:
            return []
        raise
    make: Callable[[], list[BaseRoute]] = getattr(found, function)
    return list(make())


def routes() -> list[BaseRoute]:
    """Every route, top to bottom."""
    return [
        Route("/healthz", http.healthz, methods=["GET"]),
        Route("/metrics", http.metrics, methods=["GET"]),
        Route("/v1/openapi.json", http.openapi, methods=["GET"]),
        Route("/v1/profile", http.profile, methods=["GET"]),
        Route("/v1/sessions", http.create_session, methods=["POST"]),
        Route("/v1/sessions", http.list_sessions, methods=["GET"]),
        Route("/v1/sessions/{session}", http.get_session, methods=["GET"]),
        Route("/v1/sessions/{session}/ask", http.ask, methods=["POST"]),
        Route("/v1/sessions/{session}/answer", http.answer, methods=["POST"]),
        Route("/v1/sessions/{session}/wizard", http.wizard, methods=["POST"]),
        Route("/v1/sessions/{session}/emotion", http.emotion_step, methods=["POST"]),
        Route("/v1/sessions/{session}/close", http.close_session, methods=["POST"]),
        Route("/v1/sessions/{session}/log", http.session_log, methods=["GET"]),
        *_optional_routes("empathy_rules.server._live", "live_routes"),
        *_optional_routes("empathy_rules.server._platform", "platform_routes"),
    ]


def _error(code: str, message: str, status: int) -> Response:
    return JSONResponse(error_body(code, message), status_code=status)


async def _wire_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, WireError)
    if not exc.counted:
        request.app.state.metrics.error(exc.code)
    headers = {"Retry-After": "1"} if exc.status in (429, 503) else None
    if exc.retry_after is not None:  # whole seconds in the header, the exact wait in the body
        headers = {"Retry-After": str(max(1, math.ceil(exc.retry_after)))}
    response = JSONResponse(exc.to_json(), status_code=exc.status)
    if headers:
        response.headers.update(headers)
    return response


async def _http_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, HTTPException)
    code = {404: "not-found", 405: "method-not-allowed"}.get(exc.status_code, "invalid-field")
    request.app.state.metrics.error(code)
    message = {
        "not-found": f"no route {request.method} {request.url.path[:200]}",
        "method-not-allowed": f"{request.url.path[:200]} does not take {request.method}",
    }.get(code, str(exc.detail))
    return _error(code, message, exc.status_code)


class _Guard:
    """Opens the store on first use and turns any escaped exception into ``internal-error``."""

    def __init__(self, app: ASGIApp, store: Store, metrics: Metrics) -> None:
        self.app = app
        self.store = store
        self.metrics = metrics
        self.opened = False

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        if not self.opened:
            await self.store.open()
            self.opened = True
        if scope["type"] == "websocket" and scope.get("path") == LIVE_PATH:
            await self._live(scope, receive, send)
            return
        started = False

        async def tracked(message: Message) -> None:
            nonlocal started
            if message["type"] in ("http.response.start", "websocket.accept"):
                started = True
            await send(message)

        begun = time.perf_counter()
        try:
            await self.app(scope, receive, tracked)
            if scope["type"] == "http":
                endpoint = getattr(scope.get("endpoint"), "__name__", "unrouted")
                self.metrics.request(endpoint, time.perf_counter() - begun)
        except ClientDisconnect:  # the client left mid-body: nobody to answer, nothing applied
            return
        except Exception:
            log.exception("internal error on %s %s", scope.get("method", "WS"), scope.get("path"))
            self.metrics.error("internal-error")
            if scope["type"] == "http" and not started:
                body = json.dumps(error_body("internal-error", "a bug in the server; see its log"))
                await send({"type": "http.response.start", "status": 500,
                            "headers": [(b"content-type", b"application/json")]})  # fmt: skip
                await send({"type": "http.response.body", "body": body.encode()})

    async def _live(self, scope: Scope, receive: Receive, send: Send) -> None:
        """The live channel straight from here: its socket's every message skips the router
        and the exception middleware's wrappers (the channel answers its own errors)."""
        from empathy_rules.server._live import live_endpoint  # noqa: PLC0415

        try:
            await live_endpoint(WebSocket(scope, receive, send), receive)
        except Exception:
            log.exception("internal error on the live channel")
            self.metrics.error("internal-error")


def _profile(kb: KnowledgeBase) -> dict[str, Any]:
    profiles = kb.section("device-profiles")
    chosen = profiles.get("default") or next(iter(profiles.values()), None)
    if chosen is None:
        return {"profile": None, "touch": None, "features": []}
    touch = chosen.touch
    return {
        "profile": chosen.name,
        "step_rate": chosen.step_rate,
        "touch": None
        if touch is None
        else {
            "sample_rate": touch.sample_rate,
            "sensors": [{"id": s, "position": p} for s, p in chosen.sensors.items()],
        },
        "microphone": None
        if chosen.microphone is None
        else {"sample_rate": chosen.microphone.sample_rate},
        "features": sorted(chosen.features),
    }


def create_app(
    kb: KnowledgeBase,
    store: Store,
    *,
    config: ServerConfig | None = None,
    synthesizer: Any = None,
) -> Starlette:
    """The ASGI application serving ``kb`` from ``store``."""
    config = ServerConfig() if config is None else config
    metrics = Metrics()
    metrics.store_stats = getattr(store, "stats", None)
    sessions = SessionService(kb, store, synthesizer=synthesizer, observe=metrics.observe)
    sessions.admission.lag_limit = config.overload_lag
    pacer = sessions.admission.pacer  # shared with the store's step slots, when it has them
    pacer.longest, pacer.window = config.overload_retry_max, config.overload_pace_window

    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        await store.open()
        yield
        await store.close()

    app = Starlette(
        routes=routes(),
        exception_handlers={WireError: _wire_error, HTTPException: _http_error},
        lifespan=lifespan,
    )
    app.router.redirect_slashes = False  # `/v1/sessions/` is a 404 with a code, not a redirect
    app.state.kb = kb
    app.state.config = config
    app.state.metrics = metrics
    app.state.sessions = sessions
    app.state.profile = _profile(kb)
    app.state.auth = Authenticator(
        store,
        limiter=FailureLimiter(config.auth_failures, config.auth_window),
        ttl=config.token_ttl,
    )
    app.add_middleware(_Guard, store=store, metrics=metrics)
    return app


def app_from_env() -> Starlette:
    """The app a worker process builds from ``$EMPATHY_RULES_SERVE_CONFIG`` (``serve``)."""
    from empathy_rules import load  # noqa: PLC0415

    config = ServerConfig.from_json(os.environ.get(CONFIG_ENV, "{}"))
    app = create_app(load(config.rules), open_store(config.store), config=config)
    tune_gc()
    return app


GC_THRESHOLDS = (10_000, 10, 100)
"""The collector's thresholds in a server process (Python's: 700, 10, 10)."""
SWEEP_EVERY = 600.0
"""Seconds between a server process's full sweeps of the frozen objects (see :func:`tune_gc`)."""


def tune_gc() -> None:
    """Set up a server process's garbage collector once its rule set is loaded.

    What is alive now (the rule set, the compiled engines: tens of thousands of objects) is
    frozen out of every later collection, and collections run less often. After each young
    collection what survived it is frozen too (``gc.freeze``, which moves lists, no walk):
    a turn's garbage is acyclic and freed by reference counting, so what outlives a young
    collection is long-lived (sessions, channels) or soon freed by its count, and walking it
    again in each older collection paused every socket for 10-100 ms. Every
    :data:`SWEEP_EVERY` seconds a full sweep (unfreeze, collect, freeze) runs on the event
    loop, so cycles that die frozen are still freed."""
    gc.collect()
    gc.freeze()
    gc.set_threshold(*GC_THRESHOLDS)
    if _NURSERY.after_collection not in gc.callbacks:
        gc.callbacks.append(_NURSERY.after_collection)


class _Nursery:
    """The collector callback of :func:`tune_gc` (survivors frozen, a sweep now and then).
    Nothing here walks the frozen objects (``gc.get_freeze_count`` does: 20 ms a call)."""

    def __init__(self) -> None:
        self.sweeps = 0
        self.sweeping = False
        self.loop: asyncio.AbstractEventLoop | None = None

    def after_collection(self, phase: str, info: dict[str, Any]) -> None:
        if phase != "stop" or self.sweeping:
            return
        gc.freeze()
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:  # another thread allocated (a store's): the loop's turn comes
            return
        if loop is not self.loop:  # the next sweep, on this loop
            self.loop = loop
            loop.call_later(SWEEP_EVERY, self.sweep)

    def sweep(self) -> None:
        """Collect every object once (the frozen included), then freeze what is left."""
        self.sweeping = True
        try:
            gc.unfreeze()
            gc.collect()
            gc.freeze()
        finally:
            self.sweeping = False
        self.sweeps += 1
        self.loop = None  # the next collection schedules the next sweep


_NURSERY = _Nursery()
