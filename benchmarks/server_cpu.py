"""Benchmark: the live server's CPU per message and per turn, in one process, no sockets.

The server's own WebSocket protocol (``server._websocket``) is driven through in-memory
transports: each robot's frames go straight into ``data_received`` and its replies are read
from what the transport was given, so the figures are the server's Python and SQLite work
alone (no kernel, no load generator), measured as this thread's CPU time (the event loop's)
and, for turns, the whole process's (a store's own threads included). It is the steady
figure to compare changes by on a busy machine; ``benchmarks/server.py`` is the whole system.

    python benchmarks/server_cpu.py [--robots 300] [--rounds 40] [--store sqlite:///PATH]
        [--samples json|f32le|i16le|...] [--wave N]

Reported: µs of server CPU per touch-samples message (25 rows × 6 sensors, ``--samples``: JSON
rows or a packed form) and per full turn (ask → say, touch + text → reply, ack), the SQLite
writes and batches per turn, and the same turn in-process on a ``Conversation`` (with its log)
for scale. The collector is set up as ``serve`` sets it (``tune_gc``); its collections while
the turns ran are reported per generation (how many per 1,000 turns, their mean and largest
CPU ms: each is a pause of every socket). ``--wave N`` starts the turns N robots at a time
(a server at 500 turns/s holds a few at once; all at once fills the young generation with
in-flight steps). Prints JSON.
"""

from __future__ import annotations

import argparse
import asyncio
import base64
import contextlib
import gc
import json
import os
import sys
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace
from typing import Any

from _timing import write_json

HEAD = "REQUEST/TOUCH/HEAD"
SENSORS = ["head", "left-hand", "right-hand", "left-foot", "right-foot", "abdomen"]


class Transport:
    """An in-memory transport: what the server writes is kept; nothing blocks."""

    def __init__(self) -> None:
        self.out: list[bytes] = []
        self.closed = False

    def write(self, data: bytes) -> None:
        self.out.append(data)

    def get_write_buffer_size(self) -> int:
        return 0

    def is_closing(self) -> bool:
        return self.closed

    def close(self) -> None:
        self.closed = True

    def get_extra_info(self, name: str, default: Any = None) -> Any:
        return ("127.0.0.1", 1) if name in ("peername", "sockname") else default

    def pause_reading(self) -> None:
        """Never needed here (the benchmark waits for every reply)."""

    def resume_reading(self) -> None:
        """See :meth:`pause_reading`."""


def masked(text: str) -> bytes:
    """One client text frame (a zero mask leaves the payload as it is)."""
    payload = text.encode()
    size = len(payload)
    if size < 126:
        head = bytes((0x81, 0x80 | size))
    elif size < 65536:
        head = bytes((0x81, 0x80 | 126)) + size.to_bytes(2, "big")
    else:
        head = bytes((0x81, 0x80 | 127)) + size.to_bytes(8, "big")
    return head + b"\0\0\0\0" + payload


class Robot:
    """One simulated robot on one in-memory socket."""

    def __init__(self, protocol: Any, transport: Transport, token: str) -> None:
        self.protocol, self.transport, self.token = protocol, transport, token
        self.seq = 0
        self.server_seq = 0

    def send(self, kind: str, fields: str = "") -> None:
        if kind not in ("ack", "ping"):
            self.seq += 1
        comma = "," if fields else ""
        self.protocol.data_received(masked(f'{{"type":"{kind}","seq":{self.seq}{comma}{fields}}}'))

    def take(self) -> list[bytes]:
        out, self.transport.out = self.transport.out, []
        return out


async def until(robots: list[Robot], kind: bytes, limit: float = 30.0) -> None:
    """Run the loop until every robot has been sent a message of ``kind``."""
    waiting = {id(r): r for r in robots}
    deadline = time.monotonic() + limit
    while waiting:
        await asyncio.sleep(0)
        for key, robot in list(waiting.items()):
            for data in robot.take():
                if kind in data:
                    at = data.rfind(b'"seq":')
                    if at >= 0 and kind in (b'"type":"say"', b'"type":"reply"'):
                        robot.server_seq = int(data[at + 6 : data.rfind(b"}")])
                    waiting.pop(key, None)
        if time.monotonic() > deadline:
            raise TimeoutError(f"{len(waiting)} robots got no {kind!r}")


async def connect(count: int, url: str) -> tuple[list[Robot], Any]:
    """``count`` robots welcomed on their own sessions of a fresh app on ``url``."""
    import uvicorn

    from empathy_rules import load_default
    from empathy_rules.server import create_app, new_token, open_store, token_hash
    from empathy_rules.server._websocket import LiveWebSocketProtocol

    store = open_store(url)
    app = create_app(load_default(), store)
    await store.open()
    tokens = [new_token() for _ in range(count)]
    for i, token in enumerate(tokens):
        await store.add_principal(f"cpu-{i}", "robot", token_hash(token))
    config = uvicorn.Config(app, log_level="error", ws_ping_interval=None)
    config.load()
    state = SimpleNamespace(connections=set(), tasks=set(), default_headers=[])
    robots = []
    for token in tokens:
        protocol = LiveWebSocketProtocol(config, state, {})
        transport = Transport()
        protocol.connection_made(transport)  # type: ignore[arg-type]
        protocol.data_received(
            b"GET /v1/live HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
            b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n"
        )
        robots.append(Robot(protocol, transport, token))
    await until(robots, b"101 Switching")
    for i, robot in enumerate(robots):
        robot.send("hello", f'"token":"{robot.token}","create":{{"policy":"combined","seed":{i}}}')
    await until(robots, b'"type":"welcome"')
    return robots, store


def samples_fields(form: str = "json") -> str:
    """One touch-samples message's fields: 25 rows × 6 sensors, JSON rows or ``form`` packed."""
    rows = [[0.0] * len(SENSORS)] * 25
    sensors = json.dumps(SENSORS, separators=(",", ":"))
    if form == "json":
        return f'"rate":100,"sensors":{sensors},"samples":{json.dumps(rows, separators=(",", ":"))}'
    import numpy as np

    dtype = {"f32le": "<f4", "f64le": "<f8", "i16le": "<i2", "u16le": "<u2"}[form]
    data = base64.b64encode(np.asarray(rows, dtype=dtype).tobytes()).decode()
    return f'"rate":100,"sensors":{sensors},"format":"{form}","data":"{data}"'


class Pauses:
    """The collector's collections (CPU time of each, by generation) while installed."""

    def __init__(self) -> None:
        self.by_gen: dict[int, list[float]] = {}
        self._began = 0.0

    def __call__(self, phase: str, info: dict[str, Any]) -> None:
        if phase == "start":
            self._began = time.thread_time()
        else:
            spent = time.thread_time() - self._began
            self.by_gen.setdefault(info["generation"], []).append(spent)

    def report(self, turns: int) -> dict[str, Any]:
        return {
            f"gen{gen}": {
                "per_1000_turns": round(1000 * len(spent) / turns, 2),
                "mean_ms": round(1e3 * sum(spent) / len(spent), 2),
                "max_ms": round(1e3 * max(spent), 2),
            }
            for gen, spent in sorted(self.by_gen.items())
        }


async def measure(robots: list[Robot], store: Any, args: argparse.Namespace) -> dict[str, Any]:
    """CPU per samples message and per turn (this thread's, which runs the server's loop)."""
    rounds, wave = args.rounds, args.wave or len(robots)
    fields = samples_fields(args.samples)
    for _ in range(2):  # warm: the touch streams exist, the engines are cached
        for robot in robots:
            robot.send("touch-samples", fields)
        await turns(robots, wave)
    began = time.thread_time()
    for _ in range(rounds):
        for robot in robots:
            robot.send("touch-samples", fields)
        for _ in range(3):
            await asyncio.sleep(0)
    samples_cpu = time.thread_time() - began
    writer = getattr(store, "_writer", None)
    writes0 = getattr(writer, "writes", 0)
    batches0 = getattr(writer, "batches", 0)
    pauses = Pauses()
    gc.callbacks.append(pauses)
    began, all_began = time.thread_time(), time.process_time()
    for _ in range(rounds):
        await turns(robots, wave)
    turn_cpu = time.thread_time() - began
    all_cpu = time.process_time() - all_began
    gc.callbacks.remove(pauses)
    count = rounds * len(robots)
    return {
        "samples_format": args.samples,
        "wave": wave,
        "server_cpu_us_per_sample_message": round(1e6 * samples_cpu / count, 1),
        "server_cpu_us_per_turn": round(1e6 * turn_cpu / count, 1),
        "server_cpu_us_per_turn_all_threads": round(1e6 * all_cpu / count, 1),
        "sqlite_writes_per_turn": round((getattr(writer, "writes", 0) - writes0) / count, 2),
        "sqlite_batches_per_turn": round((getattr(writer, "batches", 0) - batches0) / count, 3),
        "collections_during_turns": pauses.report(count),
    }


async def turns(robots: list[Robot], wave: int) -> None:
    """One full turn on every robot, ``wave`` robots at once (as many robots' turns overlap
    on a server)."""
    for at in range(0, len(robots), wave):
        group = robots[at : at + wave]
        for robot in group:
            robot.send("ask", f'"question":"{HEAD}"')
        await until(group, b'"type":"say"')
        for robot in group:
            robot.send("touch", '"position":"head"')
            robot.send("text", '"utterance":"Yes, of course."')
        await until(group, b'"type":"reply"')
        for robot in group:
            robot.send("ack", f'"ack":{robot.server_seq}')
        await asyncio.sleep(0)


def in_process_turn_us(repeat: int = 2000) -> float:
    """CPU µs of the same turn on a Conversation writing its log to memory."""
    import io

    from empathy_rules import Conversation, InteractionLogWriter, Touch, load_default

    conversation = Conversation(
        load_default(), policy="combined", seed=1,
        log=InteractionLogWriter(io.StringIO(), durable=False),
    )  # fmt: skip
    began = time.thread_time()
    for _ in range(repeat):
        turn = conversation.ask(HEAD)
        conversation.respond(turn, "Yes, of course.", [Touch("head")])
    return 1e6 * (time.thread_time() - began) / repeat


async def close(robots: list[Robot], store: Any) -> None:
    """Say goodbye from every robot, then close the store."""
    for robot in robots:
        robot.send("bye")
    await asyncio.sleep(0.05)
    await store.close()


async def run(args: argparse.Namespace, url: str) -> dict[str, Any]:
    robots, store = await connect(args.robots, url)
    try:
        return await measure(robots, store, args)
    finally:
        await close(robots, store)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=300)
    parser.add_argument("--rounds", type=int, default=40, help="messages and turns per robot")
    parser.add_argument("--store", help="store URL (default: a fresh SQLite file)")
    forms = ["json", "f32le", "f64le", "i16le", "u16le"]
    parser.add_argument("--samples", default="json", choices=forms, help="JSON rows or packed")
    parser.add_argument("--wave", type=int, default=0, help="robots starting turns at once")
    parser.add_argument("--out", type=Path, help="also write the JSON here")
    args = parser.parse_args()
    if not (1 <= args.robots <= 5000 and 1 <= args.rounds <= 1000 and args.wave >= 0):
        parser.error("robots 1..5000, rounds 1..1000, wave >= 0")
    from empathy_rules import load_default
    from empathy_rules.server import tune_gc

    load_default()
    tune_gc()  # as `serve` does once its rule set is loaded
    runner: Any = asyncio.run
    with contextlib.suppress(ImportError):
        import uvloop

        runner = uvloop.run  # as `serve` runs (uvicorn picks uvloop up)
    with tempfile.TemporaryDirectory() as folder:
        url = args.store or f"sqlite:///{Path(folder) / 'cpu.sqlite3'}"
        result = runner(run(args, url))
    report = {
        "command": " ".join(["server_cpu.py", *sys.argv[1:]]),
        "robots": args.robots,
        "rounds": args.rounds,
        **result,
        "in_process_turn_with_log_us": round(in_process_turn_us(), 1),
        "machine_load_average_1min": round(os.getloadavg()[0], 2),
    }
    write_json(report, args.out)


if __name__ == "__main__":
    main()
