"""The robot server: many robots talk to one dialogue server over HTTP and WebSocket.

``create_app(kb, store, config=...)`` builds the Starlette application; ``empathy-rules serve``
runs it on uvicorn. Needs the ``server`` extra (starlette, uvicorn, redis). See
``docs/server.md`` for the wire protocol.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from empathy_rules._lazy import lazy_exports

if TYPE_CHECKING:
    from empathy_rules.server._app import CONFIG_ENV, app_from_env, create_app, tune_gc
    from empathy_rules.server._auth import Principal, new_token, token_hash
    from empathy_rules.server._config import ServerConfig
    from empathy_rules.server._errors import CATALOGUE, Conflict, WireError
    from empathy_rules.server._kinds import KINDS
    from empathy_rules.server._script import ScriptStep, SessionScript
    from empathy_rules.server._sessions import SessionService
    from empathy_rules.server._store import Store, default_store_url, open_store
    from empathy_rules.server._websocket import LiveWebSocketProtocol

__all__ = [
    "CATALOGUE",
    "CONFIG_ENV",
    "KINDS",
    "Conflict",
    "LiveWebSocketProtocol",
    "Principal",
    "ScriptStep",
    "ServerConfig",
    "SessionScript",
    "SessionService",
    "Store",
    "WireError",
    "app_from_env",
    "create_app",
    "default_store_url",
    "new_token",
    "open_store",
    "token_hash",
    "tune_gc",
]

_WHERE: dict[str, str | tuple[str, str]] = {
    "create_app": "_app",
    "CONFIG_ENV": "_app",
    "app_from_env": "_app",
    "tune_gc": "_app",
    "LiveWebSocketProtocol": "_websocket",
    "Principal": "_auth",
    "new_token": "_auth",
    "token_hash": "_auth",
    "ServerConfig": "_config",
    "CATALOGUE": "_errors",
    "WireError": "_errors",
    "KINDS": "_kinds",
    "ScriptStep": "_script",
    "SessionScript": "_script",
    "SessionService": "_sessions",
    "Conflict": "_errors",
    "Store": "_store",
    "default_store_url": "_store",
    "open_store": "_store",
}

__getattr__, __dir__ = lazy_exports(__name__, _WHERE, __all__)
