"""Prometheus text exposition, hand-written: turns, latency histogram, open sessions, errors.

Counts are this process's; a scrape of each process (or summing in Prometheus) gives the
whole deployment. ``open sessions`` is read from the store, so every process reports the same.
"""

from __future__ import annotations

import bisect
from collections import Counter

__all__ = ["BUCKETS", "Metrics"]

BUCKETS = (0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5)
"""Latency histogram upper bounds (seconds)."""

TURN_OPERATIONS = frozenset({"answer", "wizard"})


class Metrics:
    """Counters this process keeps; :meth:`render` writes them in the text format."""

    def __init__(self) -> None:
        self.operations: Counter[str] = Counter()
        self.errors: Counter[str] = Counter()
        self.turns = 0
        self.steps = 0
        self._buckets: dict[str, list[int]] = {}
        self._sums: dict[str, float] = {}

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
        counts = self._buckets.get(operation)
        if counts is None:
            counts = self._buckets[operation] = [0] * (len(BUCKETS) + 1)
        counts[bisect.bisect_left(BUCKETS, seconds)] += 1
        self._sums[operation] = self._sums.get(operation, 0.0) + seconds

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
            "# HELP empathy_rules_operation_seconds Time in the session service, by operation.",
            "# TYPE empathy_rules_operation_seconds histogram",
        ]
        for operation in sorted(self._buckets):
            total = 0
            for bound, count in zip(
                (*BUCKETS, float("inf")), self._buckets[operation], strict=True
            ):
                total += count
                le = "+Inf" if bound == float("inf") else repr(bound)
                out.append(
                    f'empathy_rules_operation_seconds_bucket{{operation="{operation}",le="{le}"}} '
                    f"{total}"
                )
            out.append(
                f'empathy_rules_operation_seconds_sum{{operation="{operation}"}} '
                f"{self._sums[operation]:.6f}"
            )
            out.append(f'empathy_rules_operation_seconds_count{{operation="{operation}"}} {total}')
        out += [
            "# HELP empathy_rules_errors_total Requests answered with an error, by code.",
            "# TYPE empathy_rules_errors_total counter",
        ]
        out += [
            f'empathy_rules_errors_total{{code="{c}"}} {n}' for c, n in sorted(self.errors.items())
        ]
        if open_sessions is not None:
            out += [
                "# HELP empathy_rules_open_sessions Sessions not closed (from the store).",
                "# TYPE empathy_rules_open_sessions gauge",
                f"empathy_rules_open_sessions {open_sessions}",
            ]
        return "\n".join(out) + "\n"
