"""Helpers for the server tests: stores with principals, a real uvicorn, a real redis-server."""

from __future__ import annotations

import asyncio
import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from empathy_rules.server import new_token, open_store, token_hash

REDIS = shutil.which("redis-server")
needs_redis = pytest.mark.skipif(
    REDIS is None, reason="redis-server is not installed (Debian package redis-server)"
)


@contextlib.contextmanager
def uvicorn_thread(config: Any) -> Iterator[Any]:
    """uvicorn serving ``config`` on a daemon thread, started; stopped when the block ends."""
    import uvicorn

    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("uvicorn did not start")
        time.sleep(0.02)
    try:
        yield server
    finally:
        server.should_exit = True
        thread.join(20)


def kept_messages(url: str, session: str) -> list[tuple[int, str]]:
    """The messages the store at ``url`` keeps for ``session``: (sequence number, JSON text)."""

    async def read() -> list[tuple[int, str]]:
        store = open_store(url)
        await store.open()
        try:
            return await store.kept(session, 0)
        finally:
            await store.close()

    return asyncio.run(read())


def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def add_principals(url: str, **roles: str) -> dict[str, str]:
    """Add each ``name=role`` to the store at ``url``; returns name -> token."""
    tokens = {name: new_token() for name in roles}

    async def add() -> None:
        store = open_store(url)
        await store.open()
        try:
            for name, role in roles.items():
                await store.add_principal(name, role, token_hash(tokens[name]))
        finally:
            await store.close()

    asyncio.run(add())
    return tokens


def auth(token: str) -> dict[str, str]:
    """The Authorization header of a token."""
    return {"Authorization": f"Bearer {token}"}


def wait_port(
    port: int, timeout: float = 20.0, process: subprocess.Popen[Any] | None = None
) -> None:
    """Wait until something accepts connections on 127.0.0.1:port."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process is not None and process.poll() is not None:
            raise RuntimeError(f"the process exited with {process.returncode}")
        with contextlib.suppress(OSError), socket.create_connection(("127.0.0.1", port), 0.2):
            return
        time.sleep(0.05)
    raise TimeoutError(f"nothing listens on 127.0.0.1:{port}")


class RedisServer:
    """A redis-server of the test's own, on a free port in a temporary folder."""

    def __init__(self, folder: Path, *, durable: bool = False) -> None:
        self.folder = folder
        self.port = free_port()
        self.durable = durable
        self.process: subprocess.Popen[bytes] | None = None

    @property
    def url(self) -> str:
        return f"redis://127.0.0.1:{self.port}/0"

    def start(self) -> None:
        assert REDIS is not None
        persistence = (
            ["--appendonly", "yes", "--appendfsync", "always", "--save", ""]
            if self.durable
            else ["--save", "", "--appendonly", "no"]
        )
        self.process = subprocess.Popen(
            [REDIS, "--port", str(self.port), "--bind", "127.0.0.1", "--dir", str(self.folder),
             "--protected-mode", "yes", *persistence],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )  # fmt: skip
        wait_port(self.port, process=self.process)

    def stop(self, sig: int = signal.SIGTERM) -> None:
        if self.process is not None and self.process.poll() is None:
            self.process.send_signal(sig)
            self.process.wait(10)
        self.process = None


@contextlib.contextmanager
def redis_server(folder: Path, *, durable: bool = False) -> Iterator[RedisServer]:
    """A started redis-server, stopped afterwards."""
    server = RedisServer(folder, durable=durable)
    server.start()
    try:
        yield server
    finally:
        server.stop()


class Uvicorn:
    """``empathy-rules serve`` in a subprocess on 127.0.0.1 and a free port."""

    def __init__(self, store: str, *, workers: int = 1, extra: tuple[str, ...] = ()) -> None:
        self.store = store
        self.port = free_port()
        self.workers = workers
        self.extra = extra
        self.process: subprocess.Popen[bytes] | None = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def start(self) -> None:
        env = {**os.environ, "EMPATHY_RULES_CACHE": os.environ.get("EMPATHY_RULES_CACHE", "off")}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "empathy_rules", "serve", "--host", "127.0.0.1",
             "--port", str(self.port), "--store", self.store, "--workers", str(self.workers),
             *self.extra],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            start_new_session=True,
        )  # fmt: skip
        wait_port(self.port, 60.0, self.process)

    def kill(self, sig: int = signal.SIGKILL) -> None:
        """Signal the server's whole process group (uvicorn and its workers)."""
        if self.process is not None and self.process.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.process.pid, sig)
            self.process.wait(20)
        if self.process is not None and self.process.stderr is not None:
            self.process.stderr.close()
        self.process = None


@contextlib.contextmanager
def uvicorn_server(store: str, **options: Any) -> Iterator[Uvicorn]:
    """A started server, stopped (SIGTERM) afterwards."""
    server = Uvicorn(store, **options)
    server.start()
    try:
        yield server
    finally:
        server.kill(signal.SIGTERM)


class Site:
    """A TestClient on a fresh SQLite store with robots ``r1``, ``r2`` and operator ``op``."""

    def __init__(self, client: Any, tokens: dict[str, str], url: str) -> None:
        self.client = client
        self.tokens = tokens
        self.url = url

    def headers(self, who: str = "r1") -> dict[str, str]:
        return auth(self.tokens[who])

    def post(self, path: str, body: Any = None, who: str = "r1", **kw: Any) -> Any:
        return self.client.post(
            path, json=body if body is not None else {}, headers=self.headers(who), **kw
        )

    def get(self, path: str, who: str = "r1") -> Any:
        return self.client.get(path, headers=self.headers(who))

    def session(self, who: str = "r1", **body: Any) -> str:
        response = self.post("/v1/sessions", body, who)
        assert response.status_code == 201, response.text
        session: str = response.json()["session"]
        return session


@contextlib.contextmanager
def site(folder: Path, url: str | None = None, kb: Any = None, **config: Any) -> Iterator[Site]:
    """A started app (lifespan run) on its own store (on the bundled rules unless ``kb``)."""
    from starlette.testclient import TestClient

    from empathy_rules import load_default
    from empathy_rules.server import ServerConfig, create_app

    url = url or f"sqlite:///{folder / 'server.sqlite3'}"
    tokens = add_principals(url, r1="robot", r2="robot", op="operator")
    app = create_app(kb or load_default(), open_store(url), config=ServerConfig(**config))
    with TestClient(app, raise_server_exceptions=False) as client:
        yield Site(client, tokens, url)
