"""Benchmark: Redis round trips and CPU per live turn, in one process, no sockets to robots.

The server's live protocol is driven in memory as in ``server_cpu.py`` (its robots and
transports), on a Redis store (a redis-server of its own on a free loopback port unless
``--store`` names one). Round trips are counted in redis-py itself (every command sent alone
and every pipeline sent is one), so the count needs nothing from the server's code and the
same script measures any tree. Reported per full turn (ask → say, touch + text → reply,
ack): round trips, the commands sent (alone or in pipelines), the server's CPU (the event
loop's thread; the robots wait for the server's writes instead of polling, so waiting on
Redis is not counted) and redis-server's CPU (from ``INFO cpu``). Robots play their turns in groups
of ``--group`` at once (all of them by default; 1: one robot at a time, nothing overlaps).

    python benchmarks/server_redis_steps.py [--robots 200] [--rounds 10] [--group N] [--store URL]

These figures are steady on a loaded machine (counts, and CPU time rather than wall time);
``benchmarks/server.py --phases redis`` is the whole system over real sockets.
"""

from __future__ import annotations

import argparse
import asyncio
import collections
import contextlib
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import server
import server_cpu
from _timing import write_json

SENT: collections.Counter[str] = collections.Counter()
"""Round trips (``round_trips``, ``pipelines``) and commands by name, while counting."""


def count_round_trips() -> None:
    """Wrap redis-py's asyncio client: a command sent alone or a pipeline is one round trip."""
    from redis.asyncio import client

    alone: Any = client.Redis.execute_command

    async def execute_command(self: Any, *args: Any, **options: Any) -> Any:
        SENT["round_trips"] += 1
        SENT[str(args[0]).upper()] += 1
        return await alone(self, *args, **options)

    piped: Any = client.Pipeline.execute

    async def execute(self: Any, *args: Any, **options: Any) -> Any:
        SENT["round_trips"] += 1
        SENT["pipelines"] += 1
        for command in self.command_stack:
            name = command.args[0] if hasattr(command, "args") else command[0][0]
            SENT[f"piped {str(name).upper()}"] += 1
        return await piped(self, *args, **options)

    client.Redis.execute_command = execute_command  # type: ignore[method-assign]
    client.Pipeline.execute = execute  # type: ignore[method-assign]


DIRTY: set[Any] = set()
"""Transports written to since the robots last looked (so waiting costs no polling)."""
WRITTEN: asyncio.Event | None = None


def wait_without_polling() -> None:
    """Make ``server_cpu``'s robots wait for the server's writes instead of polling every
    loop turn: on Redis a step waits on the network, and polling would be counted as the
    server's CPU (the measure is this thread's time)."""
    write = server_cpu.Transport.write

    def written(self: Any, data: bytes) -> None:
        write(self, data)
        DIRTY.add(self)
        if WRITTEN is not None:
            WRITTEN.set()

    async def until(robots: list[Any], kind: bytes, limit: float = 30.0) -> None:
        global WRITTEN  # noqa: PLW0603 - one event per loop (made in it)
        WRITTEN = WRITTEN or asyncio.Event()
        waiting = {id(r.transport): r for r in robots}
        deadline = time.monotonic() + limit
        while waiting:
            WRITTEN.clear()
            for transport in [t for t in DIRTY if id(t) in waiting]:
                DIRTY.discard(transport)
                robot = waiting[id(transport)]
                for data in robot.take():
                    if kind in data:
                        at = data.rfind(b'"seq":')
                        if at >= 0 and kind in (b'"type":"say"', b'"type":"reply"'):
                            robot.server_seq = int(data[at + 6 : data.rfind(b"}")])
                        waiting.pop(id(transport), None)
            if waiting:
                await asyncio.wait_for(WRITTEN.wait(), max(0.0, deadline - time.monotonic()))

    server_cpu.Transport.write = written  # type: ignore[method-assign]
    server_cpu.until = until


async def run(args: argparse.Namespace, url: str) -> dict[str, Any]:
    robots, store = await server_cpu.connect(args.robots, url)
    try:
        for _ in range(2):  # warm: scripts loaded, engines cached, every session cached
            await server_cpu.turns(robots, len(robots))
        await asyncio.sleep(0.2)
        SENT.clear()
        before = await store.redis.info("cpu")
        began = time.thread_time()
        for _ in range(args.rounds):
            await server_cpu.turns(robots, args.group)
        cpu = time.thread_time() - began
        await asyncio.sleep(0.1)  # the after-send batches
        after = await store.redis.info("cpu")
        sent = dict(SENT)
        turns = args.rounds * len(robots)
        redis_cpu = sum(after[k] - before[k] for k in ("used_cpu_user", "used_cpu_sys"))
        return {
            "round_trips_per_turn": round(sent.pop("round_trips", 0) / turns, 3),
            "pipelines_per_turn": round(sent.pop("pipelines", 0) / turns, 3),
            "commands_per_turn": {k: round(v / turns, 3) for k, v in sorted(sent.items())},
            "server_cpu_us_per_turn": round(1e6 * cpu / turns, 1),
            "redis_cpu_us_per_turn": round(1e6 * redis_cpu / turns, 1),
        }
    finally:
        await server_cpu.close(robots, store)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=10, help="turns per robot")
    parser.add_argument("--group", type=int, help="robots playing a turn at once (all)")
    parser.add_argument(
        "--store", help="an empty Redis database's URL (default: a redis-server of its own)"
    )
    parser.add_argument("--out", type=Path, help="also write the JSON here")
    args = parser.parse_args()
    args.group = args.group or args.robots
    if not (1 <= args.robots <= 5000 and 1 <= args.rounds <= 1000 and args.group >= 1):
        parser.error("robots 1..5000, rounds 1..1000, group at least 1")
    if args.store is None and not shutil.which("redis-server"):
        parser.error("redis-server is not installed (or give --store redis://...)")
    count_round_trips()
    wait_without_polling()
    runner: Any = asyncio.run
    with contextlib.suppress(ImportError):
        import uvloop

        runner = uvloop.run  # as `serve` runs
    with tempfile.TemporaryDirectory() as folder, contextlib.ExitStack() as stack:
        url = args.store or stack.enter_context(server.redis(Path(folder)))
        result = runner(run(args, url))
    report = {
        "command": " ".join(["server_redis_steps.py", *sys.argv[1:]]),
        "robots": args.robots,
        "rounds": args.rounds,
        "group": args.group,
        **result,
        "machine_load_average_1min": round(os.getloadavg()[0], 2),
    }
    write_json(report, args.out)


if __name__ == "__main__":
    main()
