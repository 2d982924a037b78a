"""Benchmark: many simulated robots on the live channel over loopback.

Each robot holds one WebSocket, streams raw touch samples (the profile's 100 Hz × 6 sensors, in
chunks of ``--chunk`` seconds) and plays a full turn every ``--period`` seconds: ``ask`` →
``say``, then a touch event and ``text`` → ``reply``. A turn's latency is the server's part of it:
ask→say plus answer→reply. Reported: p50/p99 turn latency, the server's CPU (per cent of one
core) and memory per robot, and the ratio of p50 to the same turn in-process. Then the same
load on Redis with one server process and with two, and a closed-loop run (turns back to back)
on each for the throughput and how it scales. Everything runs on 127.0.0.1 and stops by
itself (bounded robots, seconds and turns). Prints JSON.

    python benchmarks/server.py [--robots 1000] [--seconds 30] [--phases json,closed] [--skip-redis]
"""

from __future__ import annotations

import argparse
import asyncio
import base64
import contextlib
import json
import os
import random
import select
import shlex
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from _timing import write_json

HEAD = "REQUEST/TOUCH/HEAD"
SENSORS = ["head", "left-hand", "right-hand", "left-foot", "right-foot", "abdomen"]
TICK = os.sysconf("SC_CLK_TCK")


def free_port() -> int:
    """A free TCP port on 127.0.0.1."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def wait_port(port: int, timeout: float = 60.0) -> None:
    """Wait until something accepts connections on 127.0.0.1:port."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with contextlib.suppress(OSError), socket.create_connection(("127.0.0.1", port), 0.2):
            return
        time.sleep(0.05)
    raise TimeoutError(f"nothing listens on 127.0.0.1:{port}")


def add_robots(url: str, count: int, role: str = "robot") -> list[str]:
    """``count`` robot (or operator) tokens in the store at ``url``."""
    from empathy_rules.server import new_token, open_store, token_hash

    tokens = [new_token() for _ in range(count)]

    async def add() -> None:
        store = open_store(url)
        await store.open()
        try:
            for i, token in enumerate(tokens):
                await store.add_principal(f"bench-{role}-{i}", role, token_hash(token))
        finally:
            await store.close()

    asyncio.run(add())
    return tokens


@contextlib.contextmanager
def serve(store: str, workers: int,
          extra: str = "") -> Iterator[tuple[int, subprocess.Popen[bytes]]]:  # fmt: skip
    """``empathy-rules serve`` on a free loopback port; stopped afterwards."""
    port = free_port()
    process = subprocess.Popen(
        [sys.executable, "-m", "empathy_rules", "serve", "--host", "127.0.0.1", "--port",
         str(port), "--store", store, "--workers", str(workers), "--log-level", "error",
         *shlex.split(extra)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )  # fmt: skip
    try:
        wait_port(port)
        time.sleep(1.0 if workers > 1 else 0.2)
        yield port, process
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGTERM)
        process.wait(30)


@contextlib.contextmanager
def redis(folder: Path) -> Iterator[str]:
    """A redis-server of the benchmark's own on a free loopback port."""
    port = free_port()
    process = subprocess.Popen(
        ["redis-server", "--port", str(port), "--bind", "127.0.0.1", "--dir", str(folder),
         "--save", "", "--appendonly", "no"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )  # fmt: skip
    try:
        wait_port(port)
        yield f"redis://127.0.0.1:{port}/0"
    finally:
        process.terminate()
        process.wait(10)


def tree(pid: int) -> list[int]:
    """``pid`` and its descendants (uvicorn workers)."""
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            with contextlib.suppress(OSError, IndexError, ValueError):
                stat = (entry / "stat").read_text()
                parent = int(stat.rsplit(")", 1)[1].split()[1])
                children.setdefault(parent, []).append(int(entry.name))
    found, todo = [], [pid]
    while todo:
        current = todo.pop()
        found.append(current)
        todo += children.get(current, [])
    return found


def usage(pid: int) -> tuple[float, int]:
    """(CPU seconds, resident bytes) of ``pid`` and its descendants."""
    cpu, rss = 0.0, 0
    for p in tree(pid):
        with contextlib.suppress(OSError, IndexError, ValueError):
            fields = Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()
            cpu += (int(fields[11]) + int(fields[12])) / TICK
            for line in Path(f"/proc/{p}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    rss += int(line.split()[1]) * 1024
    return cpu, rss


# -- the load generator: separate processes, a bare WebSocket client each ------
class Robot(asyncio.Protocol):
    """One simulated robot on a bare WebSocket (RFC 6455 by hand: prebuilt masked frames with
    a zero mask, a small frame parser), so the generator spends little CPU per message."""

    def __init__(self, index: int, token: str, host: str, port: int) -> None:
        self.index, self.token, self.host, self.port = index, token, host, port
        self.seq = 0
        self.transport: Any = None
        self.buffer = bytearray()
        self.upgraded: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        self.waiting: dict[str, asyncio.Future[dict[str, Any]]] = {}
        self.errors: dict[str, int] = {}
        self.turns: list[tuple[float, float]] = []
        self.sent_samples = 0
        self.lost = False
        self.ask: str | None = None
        """The fields of the ask waiting for its ``say`` (sent again when ``overloaded``)."""
        self.ready = False
        """True once welcomed: the generator's sampler streams to it from then on."""
        self.server_seq = 0
        """The last stream message's number (what ``ack`` acknowledges)."""
        self.refused = 0
        """Refusals of the ask waiting for its ``say`` (the retry's backoff)."""
        self.timed_out = 0
        """Turns whose ``say`` or ``reply`` did not come within 30 s (counted at their wait)."""

    # asyncio.Protocol
    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        self.transport = transport
        key = base64.b64encode(os.urandom(16)).decode()
        self.transport.write(
            f"GET /v1/live HTTP/1.1\r\nHost: {self.host}:{self.port}\r\nUpgrade: websocket\r\n"
            f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13"
            "\r\n\r\n".encode()
        )

    def data_received(self, data: bytes) -> None:
        self.buffer += data
        if not self.upgraded.done():
            end = self.buffer.find(b"\r\n\r\n")
            if end < 0:
                return
            head = bytes(self.buffer[:end])
            del self.buffer[: end + 4]
            if b" 101 " not in head.split(b"\r\n", 1)[0]:
                self.upgraded.set_exception(ConnectionError(head[:80].decode("latin-1")))
                return
            self.upgraded.set_result(None)
        self._frames()

    def connection_lost(self, exc: Exception | None) -> None:
        self.lost = True
        for future in self.waiting.values():
            if not future.done():
                future.set_exception(ConnectionError("the server closed the socket"))

    def _frames(self) -> None:
        buffer = self.buffer
        while len(buffer) >= 2:
            opcode, size, start = buffer[0] & 0x0F, buffer[1] & 0x7F, 2
            if size == 126:
                if len(buffer) < 4:
                    return
                size, start = int.from_bytes(buffer[2:4], "big"), 4
            elif size == 127:
                if len(buffer) < 10:
                    return
                size, start = int.from_bytes(buffer[2:10], "big"), 10
            if len(buffer) < start + size:
                return
            payload = bytes(buffer[start : start + size])
            del buffer[: start + size]
            if opcode == 1:
                self._message(payload)
            elif opcode == 9:
                self._send(payload, 0xA)
            elif opcode == 8 and self.transport is not None:
                self.transport.close()

    def _message(self, payload: bytes) -> None:
        """One server message: its type read from the text's start (the server writes
        ``type`` first and ``seq`` last); only errors are decoded whole."""
        kind = ""
        if payload.startswith(b'{"type":"'):
            kind = payload[9 : payload.find(b'"', 9)].decode()
        message: dict[str, Any] = {}
        if kind in ("", "error", "welcome"):
            message = _loads(payload)
            kind = str(message.get("type"))
        if kind == "error":
            self.errors[message["code"]] = self.errors.get(message["code"], 0) + 1
            if message["code"] == "overloaded" and self.ask is not None and "say" in self.waiting:
                base = max(float(message.get("retry_after", 0.5)), 0.1 * 2.0**self.refused)
                wait = min(base, 10.0) * random.uniform(1.0, 1.5)  # as the client's Retry does
                self.refused += 1
                asyncio.get_running_loop().call_later(wait, self._ask_again)
        elif kind in ("say", "reply"):
            at = payload.rfind(b'"seq":')
            with contextlib.suppress(ValueError):
                self.server_seq = int(payload[at + 6 : -1])
        future = self.waiting.pop(kind, None)
        if future is not None and not future.done():
            future.set_result(message)

    def _send(self, payload: bytes, opcode: int = 1) -> None:
        size = len(payload)
        if size < 126:
            head = bytes((0x80 | opcode, 0x80 | size))
        elif size < 65536:
            head = bytes((0x80 | opcode, 0x80 | 126)) + size.to_bytes(2, "big")
        else:
            head = bytes((0x80 | opcode, 0x80 | 127)) + size.to_bytes(8, "big")
        if self.transport is None or self.lost:
            raise ConnectionError("the socket is closed")
        self.transport.write(head + b"\0\0\0\0" + payload)  # a zero mask leaves it as it is

    def _ask_again(self) -> None:
        if self.ask is not None and "say" in self.waiting and not self.lost:
            self.send("ask", self.ask)

    def send(self, kind: str, fields: str = "") -> None:
        if kind not in ("ack", "ping"):
            self.seq += 1
        comma = "," if fields else ""
        self._send(f'{{"type":"{kind}","seq":{self.seq}{comma}{fields}}}'.encode())

    def expect(self, kind: str) -> asyncio.Future[dict[str, Any]]:
        future: asyncio.Future[dict[str, Any]] = asyncio.get_running_loop().create_future()
        self.waiting[kind] = future
        return future

    def close(self) -> None:
        if self.transport is not None and not self.lost:
            self._send(b"\x03\xe8", 0x8)
            self.transport.close()


def _loads(payload: bytes) -> dict[str, Any]:
    try:
        import orjson

        found: dict[str, Any] = orjson.loads(payload)
    except ImportError:
        found = json.loads(payload)
    return found


def samples_fields(chunk: float, form: str) -> str:
    """The fields of one touch-samples message of ``chunk`` seconds (``json`` rows or packed)."""
    rows = [[0.0] * len(SENSORS)] * max(1, round(100 * chunk))
    sensors = json.dumps(SENSORS, separators=(",", ":"))
    if form == "json":
        return f'"rate":100,"sensors":{sensors},"samples":{json.dumps(rows, separators=(",", ":"))}'
    import numpy as np

    data = base64.b64encode(np.asarray(rows, dtype="<f4").tobytes()).decode()
    return f'"rate":100,"sensors":{sensors},"format":"{form}","data":"{data}"'


async def run_robot(robot: Robot, period: float, stop: float, mode: str) -> None:
    """Connect, then play a turn every ``period`` s (``mode`` "open"), back to back
    ("closed"), or none ("samples": the generator's sampler streams only) until ``stop``."""
    loop = asyncio.get_running_loop()
    await asyncio.wait_for(loop.create_connection(lambda: robot, robot.host, robot.port), 60)
    await asyncio.wait_for(robot.upgraded, 60)
    welcome = robot.expect("welcome")
    robot.send(
        "hello", f'"token":"{robot.token}","create":{{"policy":"combined","seed":{robot.index}}}'
    )
    await asyncio.wait_for(welcome, 60)
    robot.ready = True
    rng = random.Random(robot.index)
    await asyncio.sleep(rng.uniform(0, period) if mode == "open" else 0)
    try:
        while time.time() < stop:
            if mode == "samples":
                await asyncio.sleep(min(1.0, max(0.0, stop - time.time())))
                continue
            started = time.time()
            try:
                await _turn(robot)
            except TimeoutError:  # a turn that never came back still counts, at its wait
                robot.turns.append((started, time.time() - started))
                robot.timed_out += 1
                raise
            if mode == "open":
                await asyncio.sleep(max(0.0, started + period - time.time()))
    finally:
        robot.ready = False
        with contextlib.suppress(Exception):
            robot.send("bye")
            robot.close()


async def _turn(robot: Robot) -> None:
    say = robot.expect("say")
    started = time.time()
    t0 = time.perf_counter()
    robot.ask, robot.refused = f'"question":"{HEAD}"', 0
    robot.send("ask", robot.ask)
    await asyncio.wait_for(say, 30)
    robot.ask = None
    asked = time.perf_counter() - t0
    reply = robot.expect("reply")
    t1 = time.perf_counter()
    robot.send("touch", '"position":"head"')
    robot.send("text", '"utterance":"Yes, of course."')
    await asyncio.wait_for(reply, 30)
    robot.turns.append((started, asked + time.perf_counter() - t1))
    robot.send("ack", f'"ack":{robot.server_seq}')


async def sample_all(robots: list[Robot], samples: str, chunk: float, stop: float,
                     measured_from: float) -> None:  # fmt: skip
    """Every welcomed robot sends one ``chunk``-second touch-samples message per ``chunk``
    seconds, the robots spread over it: one task on a 10 ms tick for them all (not a timer
    per robot, which cost the generator more CPU than the messages)."""
    tick = 0.01
    slots = max(1, round(chunk / tick))
    groups = [robots[i::slots] for i in range(slots)]
    per_message = round(100 * chunk) * len(SENSORS)
    next_at, k = time.monotonic(), 0
    while time.time() < stop:
        counted = per_message if time.time() >= measured_from else 0
        for robot in groups[k % slots]:
            if robot.ready and not robot.lost:
                with contextlib.suppress(ConnectionError):
                    robot.send("touch-samples", samples)
                    robot.sent_samples += counted
        k += 1
        next_at += tick
        await asyncio.sleep(max(0.0, next_at - time.monotonic()))


async def loop_lag(measured_from: float, stop: float, lags: list[float]) -> None:
    """How late this generator's event loop runs a 10 ms timer, over the measured window: a
    generator that lags adds its lag to every turn it times."""
    while time.time() < stop:
        before = time.perf_counter()
        await asyncio.sleep(0.01)
        if time.time() >= measured_from:
            lags.append(time.perf_counter() - before - 0.01)


async def generate(job: dict[str, Any]) -> dict[str, Any]:
    """One generator process's robots (``job`` from the parent): turns and what it spent."""
    tokens: list[str] = job["tokens"]
    begin, ramp, stop, mode = job["begin"], job["ramp"], job["stop"], job["mode"]
    robots = [Robot(job["first"] + i, t, "127.0.0.1", job["port"]) for i, t in enumerate(tokens)]
    tasks = []
    await asyncio.sleep(max(0.0, begin - time.time()))
    if mode != "closed":
        samples = samples_fields(job["chunk"], job["samples"])
        sampler = asyncio.create_task(sample_all(robots, samples, job["chunk"], stop, begin + ramp))
    lags: list[float] = []
    lagging = asyncio.create_task(loop_lag(begin + ramp, stop, lags))
    for i, robot in enumerate(robots):  # connect at a bounded rate during the ramp
        tasks.append(asyncio.create_task(run_robot(robot, job["period"], stop, mode)))
        await asyncio.sleep(max(0.0, begin + ramp * 0.8 * (i + 1) / len(robots) - time.time()))
    results = await asyncio.gather(*tasks, return_exceptions=True)
    if mode != "closed":
        sampler.cancel()
    lagging.cancel()
    measured_from = begin + ramp
    errors: dict[str, int] = {}
    for r in robots:
        for code, n in r.errors.items():
            errors[code] = errors.get(code, 0) + n
    return {
        "turns": [t for r in robots for started, t in r.turns if started >= measured_from],
        "sent_samples": sum(r.sent_samples for r in robots),
        "timed_out": sum(r.timed_out for r in robots),
        "lags": sorted(lags),
        "errors": errors,
        "failures": [repr(x)[:120] for x in results if isinstance(x, BaseException)],
        "cpu_s": time.process_time(),
    }


def _generator_main() -> None:
    """``server.py --generator``: read a job (JSON) on stdin, print the result as JSON."""
    job = json.loads(sys.stdin.read())
    with contextlib.suppress(ImportError):
        import uvloop

        uvloop.install()
    data = memoryview((json.dumps(asyncio.run(generate(job))) + "\n").encode())
    # uvloop leaves stdout non-blocking, and a buffered write of more than the pipe's 64 KiB
    # was cut short there without an error: write the raw descriptor until all is out
    while data:
        try:
            data = data[os.write(1, data) :]
        except BlockingIOError:
            select.select([], [1], [])


async def _watch_server(pid: int, begin: float, ramp: float, stop: float) -> tuple[float, float]:
    """Server CPU seconds over the measured window, and its resident bytes at the end."""
    await asyncio.sleep(max(0.0, begin + ramp - time.time()))
    cpu0, _ = usage(pid)
    t0 = time.time()
    await asyncio.sleep(max(0.0, stop - time.time()))
    cpu1, rss = usage(pid)
    return (cpu1 - cpu0) / max(1e-9, time.time() - t0), rss


def _start_generators(port: int, tokens: list[str], args: argparse.Namespace, mode: str,
                      form: str, begin: float) -> list[subprocess.Popen[str]]:  # fmt: skip
    """``--generators`` processes, each given its share of the robots as a JSON job."""
    count = max(1, min(args.generators, len(tokens)))
    share = -(-len(tokens) // count)
    children = []
    for g in range(count):
        job = {
            "tokens": tokens[g * share : (g + 1) * share], "first": g * share, "port": port,
            "begin": begin, "ramp": args.ramp, "stop": begin + args.ramp + args.seconds,
            "period": args.period, "chunk": args.chunk, "mode": mode, "samples": form,
        }  # fmt: skip
        child = subprocess.Popen(
            [sys.executable, __file__, "--generator"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
        )  # fmt: skip
        assert child.stdin is not None
        child.stdin.write(json.dumps(job))
        child.stdin.close()
        children.append(child)
    return children


def _collect(children: list[subprocess.Popen[str]]) -> list[dict[str, Any]]:
    parts: list[dict[str, Any]] = []
    for child in children:
        assert child.stdout is not None
        out = child.stdout.read()
        child.wait(120)
        parts.append(json.loads(out) if out.strip() else {"turns": [], "sent_samples": 0,
                     "errors": {}, "failures": ["generator died"], "cpu_s": 0.0,
                     "timed_out": 0, "lags": []})  # fmt: skip
    return parts


def load(port: int, tokens: list[str], args: argparse.Namespace, mode: str,
         pid: int, form: str) -> dict[str, Any]:  # fmt: skip
    """Run the robots in ``--generators`` processes; latency, CPU and memory figures."""
    idle_cpu, idle_rss = usage(pid)
    begin = time.time() + 1.0
    children = _start_generators(port, tokens, args, mode, form, begin)
    cores, rss = asyncio.run(_watch_server(pid, begin, args.ramp, begin + args.ramp + args.seconds))
    load_average = os.getloadavg()[0]
    parts = _collect(children)
    turns = sorted(t for p in parts for t in p["turns"])
    errors: dict[str, int] = {}
    for p in parts:
        for code, n in p["errors"].items():
            errors[code] = errors.get(code, 0) + n
    failed = [f for p in parts for f in p["failures"]]
    sample_messages = sum(p["sent_samples"] for p in parts) / (round(100 * args.chunk) * 6)
    window = args.seconds + args.ramp  # the generators' own CPU is counted over all of it
    robots = len(tokens)
    return {
        "robots": robots, "mode": mode, "samples_format": None if mode == "closed" else form,
        "generator_processes": len(children), "seconds": round(args.seconds, 2),
        "offered_turns_per_s": round(robots / args.period, 1) if mode == "open" else None,
        "turns": len(turns), "turns_per_s": round(len(turns) / args.seconds, 1),
        "turn_p50_ms": _ms(turns, 0.5), "turn_p99_ms": _ms(turns, 0.99),
        "turn_max_ms": _ms(turns, 1.0),
        "touch_samples_per_s": round(sample_messages * round(100 * args.chunk) * 6 / args.seconds),
        "touch_sample_messages_per_s": round(sample_messages / args.seconds),
        "server_cpu_cores": round(cores, 3),
        "server_cpu_per_robot_pct_of_core": round(100 * cores / robots, 4),
        "server_cpu_ms_per_turn_with_its_samples": (
            round(1000 * cores * args.seconds / len(turns), 3) if turns else None
        ),
        "server_cpu_us_per_sample_message": (
            round(1e6 * cores * args.seconds / sample_messages, 1)
            if mode == "samples" and sample_messages
            else None
        ),
        "turns_timed_out": sum(p["timed_out"] for p in parts),
        "load_generator_cpu_cores": round(sum(p["cpu_s"] for p in parts) / (window + 1), 3),
        "load_generator_lag_p99_ms": _ms(sorted(x for p in parts for x in p["lags"]), 0.99),
        "load_generator_lag_max_ms": _ms(sorted(x for p in parts for x in p["lags"]), 1.0),
        "machine_load_average_1min": round(load_average, 2),
        "server_rss_mib": round(rss / 2**20, 1),
        "server_rss_per_robot_kib": round((rss - idle_rss) / robots / 1024, 1),
        "idle_server_cpu_s": round(idle_cpu, 2),
        "errors": errors, "robots_failed": len(failed), "failures": failed[:3],
    }  # fmt: skip


def _ms(values: list[float], q: float) -> float | None:
    if not values:
        return None
    index = min(len(values) - 1, max(0, round(q * (len(values) - 1))))
    return round(1000 * values[index], 2)


def in_process_turn(repeat: int = 3000, *, log: bool = False) -> float:
    """Median seconds of the same turn (ask + respond) on a Conversation in this process;
    ``log``: writing its interaction log to memory, as the server writes every turn's."""
    import io

    from empathy_rules import Conversation, InteractionLogWriter, Touch, load_default

    kb = load_default()
    writer = InteractionLogWriter(io.StringIO(), durable=False) if log else None
    conversation = Conversation(kb, policy="combined", seed=1, log=writer)
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        turn = conversation.ask(HEAD)
        conversation.respond(turn, "Yes, of course.", [Touch("head")])
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def phase(store: str, workers: int, robots: int, args: argparse.Namespace,
          mode: str = "open", form: str = "json") -> dict[str, Any]:  # fmt: skip
    """One load run against a fresh server (and a fresh store)."""
    tokens = add_robots(store, robots)
    operator = add_robots(store, 1, role="operator")[0]
    with serve(store, workers, args.serve_args) as (port, process):
        result = load(port, tokens, args, mode, process.pid, form)
        if store.startswith("sqlite:"):
            result["sqlite_processes"] = sqlite_counters(port, operator, workers)
    return {"store": store.split(":", 1)[0], "workers": workers, **result}


def sqlite_counters(port: int, token: str, workers: int) -> list[dict[str, float]]:
    """Each server process's SQLite counters from ``/metrics`` (read a few times: each
    request reaches one process): commits, writes, write-lock waits, checkpoints. They count
    the whole run, the ramp included."""
    import urllib.request

    seen: dict[str, dict[str, float]] = {}
    for _ in range(4 * workers):
        request = urllib.request.Request(
            f"http://127.0.0.1:{port}/metrics", headers={"Authorization": f"Bearer {token}"}
        )
        with contextlib.suppress(OSError), urllib.request.urlopen(request, timeout=10) as got:
            for line in got.read().decode().splitlines():
                if line.startswith("empathy_rules_sqlite_"):
                    name, _, value = line.rpartition(" ")
                    metric, _, process = name.partition("{")
                    found = seen.setdefault(process, {})
                    found[metric.removeprefix("empathy_rules_sqlite_")] = float(value)
    for found in seen.values():
        batches = found.get("commit_batches_total", 0.0)
        found["writes_per_batch"] = (
            round(found.get("commit_writes_total", 0.0) / batches, 2) if batches else 0.0
        )
    return list(seen.values())


def _with_ratio(run: dict[str, Any], inproc: float) -> dict[str, Any]:
    p50 = run["turn_p50_ms"]
    run["p50_over_in_process"] = None if p50 is None else round(p50 / (1000 * inproc), 1)
    return run


PHASES = ("json", "packed", "samples", "closed", "workers2", "redis")
"""``--phases``: SQLite 1 process with JSON rows; with packed samples (each ``--samples``
form after the first); samples only (server CPU per message); the closed loop; SQLite with
2 server processes; Redis with 1 and 2 processes (load and closed loop)."""


def _sqlite_phases(report: dict[str, Any], args: argparse.Namespace, folder: Path,
                   inproc: float) -> None:  # fmt: skip
    forms, robots = args.samples.split(","), args.robots

    def sqlite(name: str) -> str:
        return f"sqlite:///{folder / name}.sqlite3"

    if "json" in args.phases:
        report["sqlite_1_process"] = _with_ratio(
            phase(sqlite("json"), 1, robots, args, form=forms[0]), inproc
        )
    for form in forms[1:] if "packed" in args.phases else ():
        report[f"sqlite_1_process_{form}"] = _with_ratio(
            phase(sqlite(form), 1, robots, args, form=form), inproc
        )
    if "samples" in args.phases:
        report["sqlite_1_process_samples_only"] = phase(
            sqlite("samples"), 1, robots, args, mode="samples", form=forms[0]
        )
    if "closed" in args.phases:
        report["sqlite_1_process_closed_loop"] = _with_ratio(
            phase(sqlite("closed"), 1, args.closed_robots, args, mode="closed"), inproc
        )
    if "workers2" in args.phases:
        report["sqlite_2_processes"] = _with_ratio(
            phase(sqlite("workers2"), 2, robots, args, form=forms[0]), inproc
        )


def _redis_phases(report: dict[str, Any], args: argparse.Namespace, folder: Path,
                  inproc: float) -> None:  # fmt: skip
    if not shutil.which("redis-server"):
        report["redis"] = "skipped: redis-server is not installed"
        return
    form = args.samples.split(",")[0]
    for workers in (1, 2):
        with redis(folder) as url:
            report[f"redis_{workers}_process_load"] = _with_ratio(
                phase(url, workers, args.robots, args, form=form), inproc
            )
        with redis(folder) as url:
            report[f"redis_{workers}_process_closed_loop"] = phase(
                url, workers, args.closed_robots, args, mode="closed"
            )
    for kind in ("closed_loop", "load"):
        one = report[f"redis_1_process_{kind}"]["turns_per_s"]
        two = report[f"redis_2_process_{kind}"]["turns_per_s"]
        name = "throughput_scaling" if kind == "closed_loop" else "load_turns_per_s"
        report[f"redis_{name}_2_over_1"] = round(two / one, 2) if one else None


def _arguments() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add = parser.add_argument
    add("--robots", type=int, default=1000)
    add("--seconds", type=float, default=30.0, help="measured seconds per run")
    add("--ramp", type=float, default=10.0, help="seconds to connect the robots")
    add("--period", type=float, default=2.0, help="seconds between turns")
    add("--chunk", type=float, default=0.25, help="seconds of samples a message")
    add("--closed-robots", type=int, default=50, help="robots of the closed loop")
    add("--generators", type=int, default=2, help="load generator processes")
    add(
        "--samples",
        default="json,f32le",
        help="touch-samples forms, comma-separated: json "
        "(rows) and/or f32le, f64le, i16le, u16le (packed); the first is used elsewhere",
    )
    add("--phases", default=",".join(PHASES), help=f"runs, comma-separated: {', '.join(PHASES)}")
    add(
        "--serve-args",
        default="",
        help="extra `empathy-rules serve` arguments, e.g. '--websocket uvicorn'",
    )
    add("--skip-redis", action="store_true", help="leave out the redis phase")
    add("--out", type=Path, help="also write the JSON here")
    args = parser.parse_args()
    if not (1 <= args.robots <= 5000 and 1 <= args.seconds <= 600 and args.chunk >= 0.01
            and 1 <= args.generators <= 16):  # fmt: skip
        parser.error("robots 1..5000, seconds 1..600, chunk >= 0.01, generators 1..16")
    if not set(args.samples.split(",")) <= {"json", "f32le", "f64le", "i16le", "u16le"}:
        parser.error("--samples takes json, f32le, f64le, i16le, u16le")
    args.phases = set(args.phases.split(",")) - ({"redis"} if args.skip_redis else set())
    if not args.phases <= set(PHASES):
        parser.error(f"--phases takes {', '.join(PHASES)}")
    return args  # fmt: skip


def main() -> None:
    args = _arguments()
    inproc = in_process_turn()
    report: dict[str, Any] = {
        "command": " ".join([Path(sys.argv[0]).name, *sys.argv[1:]]),
        "machine_cpus": os.cpu_count(),
        "machine_load_average_1min_at_start": round(os.getloadavg()[0], 2),
        "chunk_s": args.chunk,
        "period_s": args.period,
        "serve_args": args.serve_args,
        "in_process_turn_ms": round(1000 * inproc, 4),
        "in_process_turn_with_log_ms": round(1000 * in_process_turn(log=True), 4),
        "target_p99_ms": 50.0,
    }
    with tempfile.TemporaryDirectory() as folder:
        _sqlite_phases(report, args, Path(folder), inproc)
        if "redis" in args.phases:
            _redis_phases(report, args, Path(folder), inproc)
    report["machine_load_average_1min_at_end"] = round(os.getloadavg()[0], 2)
    write_json(report, args.out)


if __name__ == "__main__":
    if sys.argv[1:] == ["--generator"]:
        _generator_main()
    else:
        main()
