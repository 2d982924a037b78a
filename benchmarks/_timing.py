"""The one timing helper every benchmark uses, so no benchmark can flatter us by how it times.

Rules: every side does the same work and is warmed up first; rounds interleave the
sides (a load spike hits all of them, not one); each timing is process CPU time, not wall
time (the machine is shared); a side's figure is its best round, and a comparison is the
median of the per-round ratios. Fresh processes are timed by their own CPU time
(``RUSAGE_CHILDREN``), beside a baseline process run in the same loop.
"""

from __future__ import annotations

import json
import platform
import resource
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = [
    "Rounds",
    "child_cpu",
    "cpu",
    "figure",
    "interleave",
    "machine",
    "write_json",
]

Work = Callable[[], int]
"""One timed run: does the work and returns how many items it did."""


def cpu(run: Work) -> tuple[float, int]:
    """Process CPU seconds of one run, and the items it did."""
    start = time.process_time()
    items = run()
    return time.process_time() - start, items


@dataclass
class Rounds:
    """Per-round rates (items per CPU second) of each side of one interleaved comparison."""

    rates: dict[str, list[float]] = field(default_factory=dict)

    def best(self, side: str) -> float:
        """The side's fastest round (the least disturbed one)."""
        return max(self.rates[side])

    def ratio(self, side: str, baseline: str) -> float:
        """Median over rounds of rate(side) / rate(baseline) in the same round."""
        pairs = zip(self.rates[side], self.rates[baseline], strict=True)
        return statistics.median(a / b for a, b in pairs)


def interleave(
    sides: Mapping[str, Work],
    rounds: int = 7,
    *,
    before: Mapping[str, Callable[[], None]] | None = None,
    warmup: int = 1,
) -> Rounds:
    """Run every side ``warmup`` times untimed, then ``rounds`` interleaved timed rounds.

    The order of the sides rotates each round. ``before[side]`` runs untimed before each of
    that side's runs (a fresh session, emptied memos), so a cold case is cold every round.
    """
    before = before or {}
    names = list(sides)
    for _ in range(warmup):
        for name in names:
            if name in before:
                before[name]()
            sides[name]()
    result = Rounds({name: [] for name in names})
    for index in range(rounds):
        shift = index % len(names)
        for name in names[shift:] + names[:shift]:
            if name in before:
                before[name]()
            seconds, items = cpu(sides[name])
            result.rates[name].append(items / max(seconds, 1e-9))
    return result


def child_cpu(argv: Sequence[str], env: Mapping[str, str] | None = None) -> tuple[float, str]:
    """CPU seconds (user + system) a fresh process used, and its standard output."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(
        list(argv), check=True, capture_output=True, text=True, env=None if env is None else {**env}
    ).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    used = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return used, out


def figure(
    value: float,
    baseline: float | None = None,
    *,
    unit: str,
    against: str | None = None,
    ratio: float | None = None,
    goal: str | None = None,
    met: bool | None = None,
) -> dict[str, Any]:
    """One reported figure: its value, its baseline and the ratio (value / baseline unless
    given, e.g. a median of per-round ratios), the goal and whether it is met."""
    if ratio is None and baseline:
        ratio = value / baseline
    return {
        "value": value,
        "unit": unit,
        "baseline": baseline,
        "baseline_is": against,
        "ratio": ratio,
        "goal": goal,
        "met": met,
    }


def machine() -> dict[str, Any]:
    """Where and how the figures were taken."""
    try:
        load = list(__import__("os").getloadavg())
    except OSError:
        load = None
    return {
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "load_average": load,
        "timing": "process CPU time; interleaved rounds; best round per side; "
        "ratios are medians of per-round ratios",
    }


def write_json(data: Mapping[str, Any], out: Path | None) -> None:
    """Print the figures as JSON, and write them to ``out`` too when given."""
    text = json.dumps({"machine": machine(), **data}, indent=2)
    print(text)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text + "\n", encoding="utf-8")
