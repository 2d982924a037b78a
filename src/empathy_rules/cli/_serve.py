"""``empathy-rules serve``: the robot server (Starlette on uvicorn; the ``server`` extra)."""

from __future__ import annotations

import argparse
import asyncio
import ipaddress
import os
from typing import TextIO

from empathy_rules.cli._common import add_rules_option, bounded_int
from empathy_rules.errors import InputError

NAME = "serve"
WEBSOCKETS = {
    "builtin": "empathy_rules.server:LiveWebSocketProtocol",
    "uvicorn": "websockets-sansio",
}
"""``--websocket`` choices -> uvicorn's ``ws`` setting."""
HELP = "run the robot server: HTTP + WebSocket API for many robots (loopback by default)"


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"`{text}` is not a port number") from None
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"`{text}` is not a port number (0-65535)")
    return value


def _workers(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"`{text}` is not a number of workers") from None
    if not 1 <= value <= 64:
        raise argparse.ArgumentTypeError(f"`{text}`: workers must be from 1 to 64")
    return value


def _seconds(text: str) -> float:
    """A number (its range is the server's to check: ``ServerConfig``, E690/E691)."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"`{text}` is not a number of seconds") from None


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    add_rules_option(parser)
    parser.add_argument("--host", default="127.0.0.1", help="address to bind (default loopback)")
    parser.add_argument("--port", type=_port, default=8765, help="TCP port (default 8765)")
    parser.add_argument(
        "--store",
        metavar="URL",
        help="sqlite:///PATH (default: a file in the user's data directory) or "
        "redis://HOST:PORT/DB (several processes or machines share it)",
    )
    parser.add_argument(
        "--workers", type=_workers, default=1, help="server processes on this machine (default 1)"
    )
    parser.add_argument(
        "--max-body",
        type=bounded_int(1024, 64 * 1024 * 1024),
        default=64 * 1024,
        metavar="BYTES",
        help="request body limit",
    )
    parser.add_argument(
        "--overload-retry-max",
        type=_seconds,
        default=10.0,
        metavar="SECONDS",
        help="the longest retry_after an `overloaded` refusal advises (default 10)",
    )
    parser.add_argument(
        "--overload-pace-window",
        type=_seconds,
        default=0.5,
        metavar="SECONDS",
        help="seconds over which served work is counted to pace refused robots (default 0.5)",
    )
    parser.add_argument(
        "--log-level", default="warning", choices=("critical", "error", "warning", "info", "debug")
    )
    parser.add_argument(
        "--websocket",
        default="builtin",
        choices=tuple(WEBSOCKETS),
        help="WebSocket implementation: the server's own lean one (default) or uvicorn's "
        "websockets-sansio; neither compresses messages",
    )


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Check the rules and the store, then serve until interrupted."""
    try:
        import starlette  # noqa: F401, PLC0415
        import uvicorn  # noqa: PLC0415
    except ImportError as exc:
        raise InputError(
            f"serving needs the `server` extra ({exc.name} is missing): "
            "pip install 'empathy-rules[server]'"
        ) from None
    from empathy_rules import load  # noqa: PLC0415
    from empathy_rules.server import (  # noqa: PLC0415
        CONFIG_ENV,
        ServerConfig,
        create_app,
        default_store_url,
        open_store,
        tune_gc,
    )

    if args.max_body < 1024:
        raise InputError("--max-body must be at least 1024 bytes")
    url = args.store or default_store_url()
    config = ServerConfig(  # checks its settings (InputError) before anything starts
        rules=args.rules, host=args.host, port=args.port, store=url, workers=args.workers,
        max_body=args.max_body, overload_retry_max=args.overload_retry_max,
        overload_pace_window=args.overload_pace_window,
    )  # fmt: skip
    kb = load(args.rules)  # a RuleSetError is printed by the CLI core
    asyncio.run(_check_store(url))
    if not _loopback(args.host):
        err.write(f"empathy-rules serve: binding {args.host}: reachable from other machines\n")
    out.write(f"empathy-rules serve: http://{args.host}:{args.port} (store {url})\n")
    out.flush()
    options = {
        "host": args.host,
        "port": args.port,
        "log_level": args.log_level,
        "ws": WEBSOCKETS[args.websocket],
        "ws_per_message_deflate": False,  # compression costs CPU per message, saves no time here
    }
    if args.workers == 1:
        app = create_app(kb, open_store(url), config=config)
        tune_gc()
        uvicorn.run(app, **options)
    else:
        os.environ[CONFIG_ENV] = config.to_json()
        uvicorn.run(
            "empathy_rules.server:app_from_env", factory=True, workers=args.workers, **options
        )
    return 0


async def _check_store(url: str) -> None:
    from empathy_rules.server import WireError, open_store  # noqa: PLC0415

    store = open_store(url)
    try:
        await store.open()
        if not await store.ping():
            raise InputError(f"the store {url} does not answer")
    except WireError as exc:
        raise InputError(exc.message) from None
    finally:
        await store.close()


def _loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False
