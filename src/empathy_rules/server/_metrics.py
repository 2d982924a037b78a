"""Prometheus text exposition, hand-written: turns, latency histograms, open sessions, errors.

Counts are this process's; a scrape of each process (or summing in Prometheus) gives the
whole deployment. ``open sessions`` is read from the store, so every process reports the same.
"""

from __future__ import annotations

import bisect
import os
from collections import Counter
from collections.abc import Callable, Mapping

__all__ = ["BUCKETS", "Histogram", "Metrics"]

BUCKETS = (0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5)
"""Latency histogram upper bounds (seconds)."""

TURN_OPERATIONS = frozenset({"answer", "wizard"})


class Histogram:
    """One histogram family: bucket counts and sums per label value."""

    def __init__(self, name: str, label: str, help_text: str) -> None:
        self.name, self.label, self.help = name, label, help_text
        self._buckets: dict[str, list[int]] = {}
        self._sums: dict[str, float] = {}

    def observe(self, value: str, seconds: float) -> None:
        """Count one observation."""
        counts = self._buckets.get(value)
        if counts is None:
            counts = self._buckets[value] = [0] * (len(BUCKETS) + 1)
        counts[bisect.bisect_left(BUCKETS, seconds)] += 1
        self._sums[value] = self._sums.get(value, 0.0) + seconds

    def render(self) -> list[str]:
        """The family's lines (cumulative buckets, sum, count)."""
        out = [f"# HELP {self.name} {self.help}", f"# TYPE {self.name} histogram"]
        for value in sorted(self._buckets):
            where = f'{self.label}="{value}"'
            total = 0
            for bound, count in zip((*BUCKETS, float("inf")), self._buckets[value], strict=True):
                total += count
                le = "+Inf" if bound == float("inf") else repr(bound)
                out.append(f'{self.name}_bucket{{{where},le="{le}"}} {total}')
            out.append(f"{self.name}_sum{{{where}}} {self._sums[value]:.6f}")
            out.append(f"{self.name}_count{{{where}}} {total}")
        return out


class Metrics:
    """Counters this process keeps; :meth:`render` writes them in the text format."""

    def __init__(self) -> None:
        self.operations: Counter[str] = Counter()
        self.errors: Counter[str] = Counter()
        self.turns = 0
        self.steps = 0
        self.service = Histogram(
            "empathy_rules_operation_seconds",
            "operation",
            "Time in the session service (lock, engine, commit), by operation.",
        )
        self.http = Histogram(
            "empathy_rules_http_request_seconds",
            "endpoint",
            "Time from a request's arrival to its reply's end, by endpoint.",
        )
        self.store_stats: Callable[[], Mapping[str, float]] | None = None
        """The SQLite store's counters (``SqliteStore.stats``), labelled with this process."""

    def observe(self, operation: str, seconds: float, error: str | None) -> None:
        """Count one operation of the session service (and its error code, if any)."""
        self.operations[operation] += 1
        if error is not None:
            self.errors[error] += 1
            return
        if operation in TURN_OPERATIONS:
            self.turns += 1
        elif operation == "emotion":
            self.steps += 1
        self.service.observe(operation, seconds)

    def request(self, endpoint: str, seconds: float) -> None:
        """Count one HTTP request's time."""
        self.http.observe(endpoint, seconds)

    def error(self, code: str) -> None:
        """Count an error the HTTP layer answered (auth, bad JSON, unknown route ...)."""
        self.errors[code] += 1

    def render(self, open_sessions: int | None) -> str:
        """The exposition text."""
        out = [
            "# HELP empathy_rules_turns_total Completed conversation turns (answer and wizard).",
            "# TYPE empathy_rules_turns_total counter",
            f"empathy_rules_turns_total {self.turns}",
            "# HELP empathy_rules_emotion_steps_total Emotion model steps.",
            "# TYPE empathy_rules_emotion_steps_total counter",
            f"empathy_rules_emotion_steps_total {self.steps}",
            *self.service.render(),
            *self.http.render(),
            "# HELP empathy_rules_errors_total Requests answered with an error, by code.",
            "# TYPE empathy_rules_errors_total counter",
        ]
        out += [
            f'empathy_rules_errors_total{{code="{c}"}} {n}' for c, n in sorted(self.errors.items())
        ]
        if self.store_stats is not None:
            out += _store_lines(self.store_stats())
        if open_sessions is not None:
            out += [
                "# HELP empathy_rules_open_sessions Sessions not closed (from the store).",
                "# TYPE empathy_rules_open_sessions gauge",
                f"empathy_rules_open_sessions {open_sessions}",
            ]
        return "\n".join(out) + "\n"


STORE_HELP = {
    "commit_batches_total": "Transactions the SQLite group commit ran.",
    "commit_writes_total": "Steps' writes those transactions held.",
    "write_lock_busy_total": "Times a batch found another process holding the write lock.",
    "write_lock_wait_seconds_total": "Seconds batches waited for another process's write lock.",
    "checkpoints_total": "Passive WAL checkpoints run.",
    "wal_restarts_total": "Restarting WAL checkpoints run (each holds the write lock).",
}


def _store_lines(stats: Mapping[str, float]) -> list[str]:
    """The store's counters, each with this process's id (one scrape reaches one process)."""
    out = []
    for name, value in stats.items():
        metric = f"empathy_rules_sqlite_{name}"
        out += [f"# HELP {metric} {STORE_HELP.get(name, name)}", f"# TYPE {metric} counter"]
        out.append(f'{metric}{{process="{os.getpid()}"}} {value:g}')
    return out
