"""Live drivers for the emotion model: a generator over any (endless) feature source, and a
push-driven stepper that keeps the model's step rate on the stream's own time.

``devices.drive()`` collects a list, so it never returns on a live source; :func:`drive_live`
yields each expression as soon as its step's features arrive. :class:`StepClock` is for
features that arrive whenever the robot sends them (a socket): it cuts stream time into the
model's steps of ``1/rate`` seconds and says which record each step reads;
:class:`LiveEmotion` runs a model on it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping
from typing import Any

from empathy_rules.emotion._model import EmotionModel, Expression
from empathy_rules.errors import InputError

__all__ = ["LiveEmotion", "StepClock", "drive_live"]


def _features(item: Any) -> Mapping[str, Any]:
    """A step's feature record: a mapping, or anything with ``.features`` (a FeatureStep)."""
    found = item if isinstance(item, Mapping) else getattr(item, "features", None)
    if not isinstance(found, Mapping):
        raise InputError(f"a feature step is a mapping or has .features, not {type(item).__name__}")
    return found


def drive_live(steps: Iterable[Any], model: EmotionModel) -> Iterator[Expression]:
    """Step ``model`` on each record of ``steps`` and yield its expression at once.

    ``steps`` may be endless (a camera); stop by closing the generator or leaving the loop.
    """
    for item in steps:
        yield model.step(_features(item))


def _time(at: Any) -> float:
    if isinstance(at, bool) or not isinstance(at, int | float) or not math.isfinite(at):
        raise InputError(f"a feature record's time must be a finite number, not {at!r}")
    return float(at)


class StepClock:
    """Cuts a pushed record stream into steps of ``1/rate`` seconds of stream time.

    Step ``i`` covers ``[t0 + i/rate, t0 + (i+1)/rate)`` (``t0``: the first record's time).
    :meth:`push` takes a record stamped ``at`` and returns ``(t, record)`` for every step that
    ended at or before ``at``: each reads the newest record pushed before its end. A step
    without a new record repeats the previous one for at most ``hold`` seconds; after that it
    reads ``idle`` when given, else it does not run (counted in ``idle_steps``). At most
    ``max_catchup`` steps come out of one push (the rest of a long pause is skipped and
    counted in ``skipped_steps``). A record stamped before the previous one is refused.
    """

    def __init__(
        self,
        rate: float,
        *,
        t0: float | None = None,
        hold: float = 0.5,
        max_catchup: int = 50,
        idle: Mapping[str, Any] | None = None,
    ) -> None:
        if isinstance(rate, bool) or not isinstance(rate, int | float):
            raise InputError(f"step rate must be a number, not {rate!r}")
        if not (math.isfinite(rate) and rate > 0):
            raise InputError(f"step rate must be positive, not {rate}")
        if not (math.isfinite(hold) and hold >= 0) or max_catchup < 1:
            raise InputError("hold must be >= 0 seconds and max_catchup at least 1 step")
        self.rate = float(rate)
        self.t0 = t0
        self.hold = hold
        self.max_catchup = max_catchup
        self.idle = idle
        self.steps = 0
        self.skipped_steps = 0
        self.idle_steps = 0
        self._latest: Mapping[str, Any] | None = None
        self._latest_at = -math.inf

    def push(self, features: Mapping[str, Any], at: float) -> list[tuple[float, Mapping[str, Any]]]:
        """Take ``features`` stamped ``at``; the steps (end time, record) it completes."""
        when = _time(at)
        if when < self._latest_at:
            raise InputError(
                f"feature time {when} is before the previous record's {self._latest_at}"
            )
        if self.t0 is None:
            self.t0 = when
        done = self.advance(when)
        self._latest, self._latest_at = features, when
        return done

    def advance(self, now: float) -> list[tuple[float, Mapping[str, Any]]]:
        """Every step that ends at or before ``now`` (stream time), with the record it reads."""
        if self.t0 is None:
            return []
        due = math.floor((_time(now) - self.t0) * self.rate + 1e-9) - self.steps
        if due > self.max_catchup:
            self.skipped_steps += due - self.max_catchup
            self.steps += due - self.max_catchup
            due = self.max_catchup
        out: list[tuple[float, Mapping[str, Any]]] = []
        for _ in range(max(0, due)):
            end = self.t0 + (self.steps + 1) / self.rate
            record = self.idle
            if self._latest is not None and end - self._latest_at <= self.hold + 1.0 / self.rate:
                record = self._latest
            self.steps += 1
            if record is None:
                self.idle_steps += 1
            else:
                out.append((end, record))
        return out


class LiveEmotion:
    """An :class:`EmotionModel` stepped at its rate (a :class:`StepClock`) on pushed records."""

    def __init__(self, model: EmotionModel, *, rate: float | None = None, **clock: Any) -> None:
        self.model = model
        self.clock = StepClock(model.spec.rate if rate is None else rate, **clock)

    def push(self, features: Mapping[str, Any], at: float) -> list[Expression]:
        """Take the record ``features`` stamped ``at``; the expressions of the steps it ends."""
        return [self.model.step(record) for _, record in self.clock.push(features, at)]

    def advance(self, now: float) -> list[Expression]:
        """Run every step that ends at or before ``now`` (stream time)."""
        return [self.model.step(record) for _, record in self.clock.advance(now)]
