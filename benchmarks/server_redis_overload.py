"""Redis under overload: one load phase of ``benchmarks/server.py`` on its own.

``python benchmarks/server_redis_overload.py --robots 300 --workers 2 --seconds 20`` starts its
own ``redis-server`` and ``empathy-rules serve --workers N`` on it, runs the robots of
``benchmarks/server.py`` (a full turn every 2 s, 100 Hz x 6 sensors of samples in 0.25 s
chunks; a robot refused ``overloaded`` asks again after ``retry_after`` with jitter) and prints
that phase's report: turns per second, p50/p99 turn latency (a turn's time includes its
retries' waits), failed robots, errors by code, the server's CPU, the load average, and each
server process's overload gates as its ``/metrics`` gives them (refusals by gate, the last
``retry_after``, the served rate). Run it
with another tree's interpreter from that tree to measure its code (interleave the two).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

import server as bench  # benchmarks/server.py, beside this file
from _timing import write_json


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=300)
    parser.add_argument("--workers", type=int, default=2, help="server processes on one Redis")
    parser.add_argument("--seconds", type=float, default=20.0, help="measured seconds")
    parser.add_argument("--out", type=Path, help="also write the JSON here")
    args = parser.parse_args()
    if not (1 <= args.robots <= 5000 and 1 <= args.workers <= 8 and 1 <= args.seconds <= 600):
        parser.error("robots 1..5000, workers 1..8, seconds 1..600")
    load = argparse.Namespace(
        robots=args.robots, seconds=args.seconds, ramp=10.0, period=2.0, chunk=0.25,
        closed_robots=50, generators=2, samples="json", serve_args="",
    )  # fmt: skip
    with tempfile.TemporaryDirectory() as folder, bench.redis(Path(folder)) as url:
        start = os.getloadavg()[0]
        tokens = bench.add_robots(url, args.robots)
        operator = _operator(url)
        with bench.serve(url, args.workers, load.serve_args) as (port, process):
            result: dict[str, Any] = bench.load(port, tokens, load, "open", process.pid, "json")
            result["gates"] = _gates(port, operator, args.workers)
    result = {"store": "redis", "workers": args.workers, **result}
    result["load_average_1min_start_end"] = [round(start, 2), round(os.getloadavg()[0], 2)]
    result["failures"] = result.get("failures", [])[:2]
    write_json(result, args.out)


GAUGES = tuple(
    f"empathy_rules_{name}" for name in ("overload", "new_work", "event_loop", "store_steps")
)


def _operator(url: str) -> str:
    """An operator token in the store (to read ``/metrics``)."""
    import asyncio

    from empathy_rules.server import new_token, open_store, token_hash

    token = new_token()

    async def add() -> None:
        store = open_store(url)
        await store.open()
        try:
            await store.add_principal("bench-operator", "operator", token_hash(token))
        finally:
            await store.close()

    asyncio.run(add())
    return token


def _gates(port: int, token: str, workers: int) -> list[dict[str, float]]:
    """The overload gates' counters and gauges of each process (``/metrics``, read a few
    times: each request lands on one process)."""
    import urllib.request

    seen: dict[tuple[float, ...], dict[str, float]] = {}
    for _ in range(4 * workers):
        request = urllib.request.Request(
            f"http://127.0.0.1:{port}/metrics", headers={"Authorization": f"Bearer {token}"}
        )
        with urllib.request.urlopen(request, timeout=10) as response:
            text = response.read().decode()
        found = {}
        for line in text.splitlines():
            name, _, value = line.rpartition(" ")
            if name.startswith(GAUGES):
                found[name.removeprefix("empathy_rules_")] = float(value)
        key = (found.get('overload_refusals_total{gate="lag"}', 0.0),
               found.get('overload_refusals_total{gate="steps"}', 0.0))  # fmt: skip
        seen.setdefault(key, found)
    return list(seen.values())


if __name__ == "__main__":
    main()
