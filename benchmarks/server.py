"""Benchmark: many simulated robots on the live channel over loopback.

Each robot holds one WebSocket, streams raw touch samples (the profile's 100 Hz × 6 sensors, in
chunks of ``--chunk`` seconds) and plays a full turn every ``--period`` seconds: ``ask`` →
``say``, then a touch event and ``text`` → ``reply``. A turn's latency is the server's part of it:
ask→say plus answer→reply. Reported: p50/p99 turn latency, the server's CPU (per cent of one
core) and memory per robot, and the ratio of p50 to the same turn in-process. Then the same
load on Redis with one server process and with two, and a closed-loop run (turns back to back)
on each for the throughput and how it scales. Everything runs on 127.0.0.1 and stops by
itself (bounded robots, seconds and turns). Prints JSON.

    python benchmarks/server.py [--robots 1000] [--seconds 30] [--chunk 0.25] [--skip-redis]
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import random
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


def add_robots(url: str, count: int) -> list[str]:
    """``count`` robot tokens in the store at ``url``."""
    from empathy_rules.server import new_token, open_store, token_hash

    tokens = [new_token() for _ in range(count)]

    async def add() -> None:
        store = open_store(url)
        await store.open()
        try:
            for i, token in enumerate(tokens):
                await store.add_principal(f"bench-{i}", "robot", token_hash(token))
        finally:
            await store.close()

    asyncio.run(add())
    return tokens


@contextlib.contextmanager
def serve(store: str, workers: int) -> Iterator[tuple[int, subprocess.Popen[bytes]]]:
    """``empathy-rules serve`` on a free loopback port; stopped afterwards."""
    port = free_port()
    process = subprocess.Popen(
        [sys.executable, "-m", "empathy_rules", "serve", "--host", "127.0.0.1", "--port",
         str(port), "--store", store, "--workers", str(workers), "--log-level", "error"],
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


class Robot:
    """One simulated robot: its socket, numbering and latency samples."""

    def __init__(self, index: int, token: str) -> None:
        self.index = index
        self.token = token
        self.seq = 0
        self.ws: Any = None
        self.waiting: dict[str, asyncio.Future[dict[str, Any]]] = {}
        self.errors: dict[str, int] = {}
        self.turns: list[float] = []
        self.sent_samples = 0

    def text(self, kind: str, fields: str = "") -> str:
        self.seq += 1
        return f'{{"type":"{kind}","seq":{self.seq}{"," if fields else ""}{fields}}}'

    async def reader(self) -> None:
        async for raw in self.ws:
            message = json.loads(raw)
            kind = message.get("type")
            if kind == "error":
                self.errors[message["code"]] = self.errors.get(message["code"], 0) + 1
            future = self.waiting.pop(kind, None)
            if future is not None and not future.done():
                future.set_result(message)

    def expect(self, kind: str) -> asyncio.Future[dict[str, Any]]:
        future: asyncio.Future[dict[str, Any]] = asyncio.get_running_loop().create_future()
        self.waiting[kind] = future
        return future


async def run_robot(robot: Robot, url: str, period: float, chunk: float, stop: float,
                    closed_loop: bool) -> None:  # fmt: skip
    """Connect, then turns every ``period`` s and samples every ``chunk`` s until ``stop``."""
    from websockets.asyncio.client import connect

    robot.ws = await connect(url, compression=None, max_size=2**22, open_timeout=60)
    reader = asyncio.create_task(robot.reader())
    welcome = robot.expect("welcome")
    hello = f'"token":"{robot.token}","create":{{"policy":"combined","seed":{robot.index}}}'
    await robot.ws.send(robot.text("hello", hello))
    await asyncio.wait_for(welcome, 60)
    rows = json.dumps([[0.0] * len(SENSORS)] * max(1, round(100 * chunk)))
    samples = f'"rate":100,"sensors":{json.dumps(SENSORS)},"samples":{rows}'
    sampler = None if closed_loop else asyncio.create_task(_sampler(robot, samples, chunk, stop))
    rng = random.Random(robot.index)
    await asyncio.sleep(0 if closed_loop else rng.uniform(0, period))
    try:
        while time.monotonic() < stop:
            started = time.monotonic()
            await _turn(robot)
            if not closed_loop:
                await asyncio.sleep(max(0.0, started + period - time.monotonic()))
    finally:
        if sampler is not None:
            sampler.cancel()
        with contextlib.suppress(Exception):
            await robot.ws.send(robot.text("bye"))
            await robot.ws.close()
        reader.cancel()


async def _turn(robot: Robot) -> None:
    say = robot.expect("say")
    t0 = time.perf_counter()
    await robot.ws.send(robot.text("ask", f'"question":"{HEAD}"'))
    await asyncio.wait_for(say, 30)
    asked = time.perf_counter() - t0
    reply = robot.expect("reply")
    t1 = time.perf_counter()
    await robot.ws.send(robot.text("touch", '"position":"head"'))
    await robot.ws.send(robot.text("text", '"utterance":"Yes, of course."'))
    await asyncio.wait_for(reply, 30)
    robot.turns.append(asked + time.perf_counter() - t1)
    await robot.ws.send(robot.text("ack", f'"ack":{robot.seq}'))


async def _sampler(robot: Robot, samples: str, chunk: float, stop: float) -> None:
    next_at = time.monotonic()
    while time.monotonic() < stop:
        await robot.ws.send(robot.text("touch-samples", samples))
        robot.sent_samples += round(100 * chunk) * len(SENSORS)
        next_at += chunk
        await asyncio.sleep(max(0.0, next_at - time.monotonic()))


async def load(url: str, tokens: list[str], args: argparse.Namespace, closed_loop: bool,
               pid: int) -> dict[str, Any]:  # fmt: skip
    """Run the robots; latency, CPU and memory figures."""
    idle_cpu, idle_rss = usage(pid)
    own0 = time.process_time()
    robots = [Robot(i, t) for i, t in enumerate(tokens)]
    ramp = time.monotonic()
    stop = ramp + args.ramp + args.seconds
    tasks = []
    for robot in robots:  # connect at a bounded rate
        tasks.append(asyncio.create_task(
            run_robot(robot, url, args.period, args.chunk, stop, closed_loop)))  # fmt: skip
        await asyncio.sleep(args.ramp * 0.8 / len(robots))
    await asyncio.sleep(max(0.0, ramp + args.ramp - time.monotonic()))
    for robot in robots:
        robot.turns.clear()  # measure after the ramp
    cpu0, _ = usage(pid)
    measured = time.monotonic()
    results = await asyncio.gather(*tasks, return_exceptions=True)
    elapsed = time.monotonic() - measured
    cpu1, rss = usage(pid)
    own = time.process_time() - own0
    turns = sorted(t for r in robots for t in r.turns)
    errors: dict[str, int] = {}
    for r in robots:
        for code, n in r.errors.items():
            errors[code] = errors.get(code, 0) + n
    failed = [repr(x)[:120] for x in results if isinstance(x, BaseException)]
    return {
        "robots": len(robots),
        "closed_loop": closed_loop,
        "seconds": round(elapsed, 2),
        "turns": len(turns),
        "turns_per_s": round(len(turns) / elapsed, 1),
        "turn_p50_ms": _ms(turns, 0.5),
        "turn_p99_ms": _ms(turns, 0.99),
        "turn_max_ms": _ms(turns, 1.0),
        "touch_samples_per_s": round(sum(r.sent_samples for r in robots) / (elapsed + args.ramp)),
        "server_cpu_cores": round((cpu1 - cpu0) / elapsed, 3),
        "server_cpu_per_robot_pct_of_core": round(100 * (cpu1 - cpu0) / elapsed / len(robots), 4),
        "server_cpu_ms_per_turn_with_its_samples": (
            round(1000 * (cpu1 - cpu0) / len(turns), 3) if turns else None
        ),
        "load_generator_cpu_cores": round(own / (elapsed + args.ramp), 3),
        "machine_load_average_1min": round(os.getloadavg()[0], 2),
        "server_rss_mib": round(rss / 2**20, 1),
        "server_rss_per_robot_kib": round((rss - idle_rss) / len(robots) / 1024, 1),
        "idle_server_cpu_s": round(idle_cpu, 2),
        "errors": errors,
        "robots_failed": len(failed),
        "failures": failed[:3],
    }


def _ms(values: list[float], q: float) -> float | None:
    if not values:
        return None
    index = min(len(values) - 1, max(0, round(q * (len(values) - 1))))
    return round(1000 * values[index], 2)


def in_process_turn(repeat: int = 3000) -> float:
    """Median seconds of the same turn (ask + respond) on a Conversation in this process."""
    from empathy_rules import Conversation, Touch, load_default

    kb = load_default()
    conversation = Conversation(kb, policy="combined", seed=1)
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        turn = conversation.ask(HEAD)
        conversation.respond(turn, "Yes, of course.", [Touch("head")])
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def phase(store: str, workers: int, robots: int, args: argparse.Namespace,
          closed_loop: bool = False) -> dict[str, Any]:  # fmt: skip
    """One load run against a fresh server."""
    tokens = add_robots(store, robots)
    with serve(store, workers) as (port, process):
        result = asyncio.run(load(f"ws://127.0.0.1:{port}/v1/live", tokens, args, closed_loop,
                                  process.pid))  # fmt: skip
    return {"store": store.split(":", 1)[0], "workers": workers, **result}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=1000)
    parser.add_argument("--seconds", type=float, default=30.0, help="measured seconds per run")
    parser.add_argument("--ramp", type=float, default=10.0, help="seconds to connect the robots")
    parser.add_argument("--period", type=float, default=2.0, help="seconds between turns")
    parser.add_argument("--chunk", type=float, default=0.25, help="seconds of samples a message")
    parser.add_argument("--closed-robots", type=int, default=50, help="robots of the closed loop")
    parser.add_argument("--skip-redis", action="store_true")
    args = parser.parse_args()
    if not (1 <= args.robots <= 5000 and 1 <= args.seconds <= 600 and args.chunk >= 0.01):
        parser.error("robots 1..5000, seconds 1..600, chunk >= 0.01")
    inproc = in_process_turn()
    report: dict[str, Any] = {
        "machine_cpus": os.cpu_count(),
        "machine_load_average_1min_at_start": round(os.getloadavg()[0], 2),
        "chunk_s": args.chunk,
        "period_s": args.period,
        "in_process_turn_ms": round(1000 * inproc, 4),
        "target_p99_ms": 50.0,
    }
    with tempfile.TemporaryDirectory() as folder:
        sqlite = f"sqlite:///{Path(folder) / 'bench.sqlite3'}"
        main_run = phase(sqlite, 1, args.robots, args)
        main_run["p50_over_in_process"] = (
            None if main_run["turn_p50_ms"] is None
            else round(main_run["turn_p50_ms"] / (1000 * inproc), 1)
        )  # fmt: skip
        report["sqlite_1_process"] = main_run
        if not args.skip_redis and shutil.which("redis-server"):
            for workers in (1, 2):
                with redis(Path(folder)) as url:
                    report[f"redis_{workers}_process_load"] = phase(url, workers, args.robots, args)
                with redis(Path(folder)) as url:
                    report[f"redis_{workers}_process_closed_loop"] = phase(
                        url, workers, args.closed_robots, args, closed_loop=True
                    )
            one = report["redis_1_process_closed_loop"]["turns_per_s"]
            two = report["redis_2_process_closed_loop"]["turns_per_s"]
            report["redis_throughput_scaling_2_over_1"] = round(two / one, 2) if one else None
        elif not args.skip_redis:
            report["redis"] = "skipped: redis-server is not installed"
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
