"""Touch array: raw pressure samples → touch events by threshold processing (paper 000 §2.2).

Per sensor: a baseline (a level and a slope) learnt from the samples at rest, a touch
threshold and a lower release threshold (hysteresis), and an N-sample debounce on both edges.
:class:`TouchTracker` keeps the few numbers per sensor a chunk boundary needs and walks only
the stretches near an edge sample by sample, so any chunking gives the same events.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from empathy_rules.devices._config import TouchConfig
from empathy_rules.devices._validate import (
    MAX_TOUCH_RATE,
    MIN_TOUCH_RATE,
    as_finite_array,
    check_rate,
)
from empathy_rules.errors import InputError

__all__ = [
    "Gesture",
    "TouchChanges",
    "TouchEvent",
    "TouchTracker",
    "classify_gestures",
    "detect_touches",
    "touches_between",
]


@dataclass(frozen=True)
class TouchEvent:
    """One contact on one sensor.

    ``onset`` and ``release`` are seconds on the stream's clock (``release`` is None while
    the contact lasts); ``duration`` is release − onset, or time so far; ``peak`` is the
    highest pressure above baseline during the contact.
    """

    sensor: str
    position: str
    onset: float
    release: float | None
    duration: float
    peak: float


@dataclass(frozen=True)
class TouchChanges:
    """What one chunk changed: contacts that started and contacts that ended in it."""

    started: tuple[TouchEvent, ...] = ()
    finished: tuple[TouchEvent, ...] = ()


_NO_CHANGES = TouchChanges()
"""What a chunk that starts and ends no contact changed (frozen: safe to share)."""


@dataclass(frozen=True)
class Gesture:
    """A group of contacts classified by the profile's gesture rules (tap, pat, stroke, hold)."""

    gesture: str
    positions: tuple[str, ...]
    onset: float
    end: float
    events: tuple[TouchEvent, ...] = field(repr=False)


_MAX_ABS = 1e12
"""Pressures beyond ±this are refused (as :func:`as_finite_array` refuses them)."""

_FAST_ACCEPT = 0.999 * _MAX_ABS**2
"""A chunk whose sum of squares is below this is finite and within ±``_MAX_ABS``; any
other chunk gets the full check."""

_FLOAT64 = np.dtype(np.float64)
_vdot = np.vdot
_highest = np.maximum.reduce

_Bounds = tuple[list[float], list[float], list[float]]
"""Per sensor: the baseline level, and the touch and release thresholds in sample units."""


class TouchTracker:
    """Streaming threshold processing for one sensor array; feed chunks of (sensors × samples).

    The samples are at ``config.sample_rate`` unless ``sample_rate`` says otherwise; then
    the profile's sample counts are kept as durations (:meth:`TouchConfig.at_rate`) and
    ``self.config`` is the rescaled configuration.

    Each sensor's state is a handful of Python numbers. A chunk is walked sensor by sensor,
    a stretch (the part of it inside one baseline block) at a time: from each sensor's
    highest and lowest sample a stretch that can start or end no contact (at rest and
    below the release threshold, or in contact and above the touch threshold) costs no
    per-sample work; only a sensor near an edge is walked sample by sample. Block statistics
    are numpy reductions over a preallocated block buffer. The same code serves a 10-sample
    live chunk and a whole recording, so any chunking gives the same events, bit for bit.
    """

    def __init__(
        self, config: TouchConfig, *, t0: float = 0.0, sample_rate: float | None = None
    ) -> None:
        if sample_rate is not None:
            config = config.at_rate(
                check_rate(sample_rate, "touch sample rate", MAX_TOUCH_RATE, low=MIN_TOUCH_RATE)
            )
        if config.debounce < 1:
            raise InputError(f"touch debounce must be at least 1 sample, not {config.debounce}")
        if not config.sample_rate > 0 or not math.isfinite(config.sample_rate):
            raise InputError(f"touch sample rate must be positive, not {config.sample_rate}")
        self.config = config
        self.t0 = float(t0)
        k = len(config.sensors)
        self._k = k
        block = config.baseline_block
        block_s = block / config.sample_rate
        alpha = -math.expm1(-block_s / config.baseline_time_constant)
        self._log_keep = math.log1p(-alpha) / block  # per rest sample of a block
        self._beta = -math.expm1(-block_s / config.baseline_trend_time_constant)
        self._hold_blocks = max(1, math.ceil(config.max_hold / block_s))
        self._settle_blocks = max(1, math.ceil(config.rest_settle / block_s))
        self._pending = np.empty((k, 0))
        self._next_index = 0  # absolute index of the next sample to process
        # per sensor: in contact, runs above touch / below release, onset, first sample
        # above the touch threshold since last quiet (-1: none), peak height
        self._on = [False] * k
        self._above = [0] * k
        self._below = [0] * k
        self._onset = [0] * k
        self._candidate = [-1] * k
        self._peak = [0.0] * k
        # the baseline: level and slope (Holt), blocks in a row without a rest sample
        self._bounds: _Bounds = ([], [], [])
        self._started = False  # the first init samples have set the level
        self._slope = [0.0] * k
        self._pressed = [0] * k
        self._block = np.empty((k, block))  # the current block's raw samples ...
        self._fill = 0  # ... this many of them so far
        self._room = block  # samples still to come in this block
        self._walked = False  # some sensor of this block was walked sample by sample
        self._out: tuple[list[TouchEvent], list[TouchEvent]] = ([], [])  # a chunk's events
        self._stats = np.empty((2 * k, block))  # the rest samples, then the rest mask
        self._masked, self._mask = self._stats[:k], self._stats[k:]
        self._whole_weight = -math.expm1(block * self._log_keep)  # of a block all at rest
        self._limit = np.empty((k, 1))  # level + release threshold: a block's rest samples

    # -- public ----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Stream time of the next sample."""
        return self.t0 + (self._next_index + self._pending.shape[1]) / self.config.sample_rate

    def active(self) -> tuple[TouchEvent, ...]:
        """Contacts in progress now (release None)."""
        end = self._next_index
        return tuple(
            self._event(i, self._onset[i], None, end) for i in range(self._k) if self._on[i]
        )

    def feed(self, samples: ArrayLike) -> TouchChanges:
        """Process a (sensors, samples) chunk; returns the contacts it started and ended."""
        if (
            type(samples) is np.ndarray
            and samples.dtype is _FLOAT64
            and samples.ndim == 2
            and samples.shape[0] == self._k
            and 0 < samples.shape[1] <= self._room
            and self._started
        ):
            return self._live(samples)  # the usual live chunk: inside one block
        chunk = self._checked(samples)
        if not self._started:
            self._pending = np.concatenate([self._pending, chunk], axis=1)
            init = self.config.baseline_init
            if self._pending.shape[1] < init:
                return _NO_CHANGES
            self._set_level(np.median(self._pending[:, :init], axis=1).tolist())
            self._started = True
            chunk, self._pending = self._pending, np.empty((self._k, 0))
        started: list[TouchEvent] = []
        finished: list[TouchEvent] = []
        self._across_blocks(chunk, started, finished)
        return _changes(started, finished)

    def finish(self) -> tuple[TouchEvent, ...]:
        """Contacts still in progress at the end of the stream (release None)."""
        return self.active()

    # -- internals -------------------------------------------------------------------------
    def _checked(self, samples: ArrayLike) -> NDArray[np.float64]:
        """The chunk as float64 (sensors, samples), finite and within ±1e12."""
        chunk = as_finite_array(samples, "touch samples", ndim=2, max_abs=_MAX_ABS)
        if chunk.shape[0] != self._k:
            raise InputError(
                f"touch samples have {chunk.shape[0]} rows but the profile has {self._k} sensors"
                f" ({', '.join(self.config.sensor_ids)})"
            )
        return chunk

    def _live(self, x: NDArray[np.float64]) -> TouchChanges:
        """A float64 chunk inside one block: numpy checks it (its sum of squares) and finds
        each sensor's highest sample, Python does the rest."""
        if not _vdot(x, x) < _FAST_ACCEPT:  # NaN compares false
            self._checked(x)  # names the bad value, or finds none
        n = x.shape[1]
        fill = self._fill
        self._block[:, fill : fill + n] = x
        started, finished = self._out
        self._stretch(x, 0, n, _highest(x, axis=1).tolist(), None, started, finished)
        self._next_index += n
        if n == self._room:
            self._end_block()
            self._fill, self._room = 0, self.config.baseline_block
        else:
            self._fill, self._room = fill + n, self._room - n
        if not (started or finished):
            return _NO_CHANGES
        self._out = ([], [])
        return TouchChanges(tuple(started), tuple(finished))

    def _event(self, i: int, onset: int, release: int | None, end: int) -> TouchEvent:
        rate = self.config.sample_rate
        sensor = self.config.sensors[i]
        stop = end if release is None else release
        return TouchEvent(
            sensor=sensor.id,
            position=sensor.position,
            onset=self.t0 + onset / rate,
            release=None if release is None else self.t0 + release / rate,
            duration=(stop - onset) / rate,
            peak=self._peak[i],
        )

    def _set_level(self, level: list[float]) -> None:
        """A new baseline level per sensor, and the thresholds it puts in sample units."""
        cfg = self.config
        release_at = [b + cfg.release_threshold for b in level]
        self._bounds = (level, [b + cfg.touch_threshold for b in level], release_at)
        self._limit[:, 0] = release_at

    def _across_blocks(
        self, x: NDArray[np.float64], started: list[TouchEvent], finished: list[TouchEvent]
    ) -> None:
        """Any chunk, cut at block ends: each stretch walked with the baseline in force,
        each completed block then updating it (:meth:`_end_block`)."""
        block = self.config.baseline_block
        n = x.shape[1]
        ends = [*range(self._room, n, block), n]  # where each stretch ends
        starts = [0, *ends[:-1]]
        highs = np.maximum.reduceat(x, starts, axis=1).T.tolist()
        lows = np.minimum.reduceat(x, starts, axis=1).T.tolist()
        fill = self._fill
        for at, stop, high, low in zip(starts, ends, highs, lows, strict=True):
            width = stop - at
            self._block[:, fill : fill + width] = x[:, at:stop]
            self._stretch(x, at, stop, high, low, started, finished)
            fill += width
            if fill == block:
                self._end_block()
                fill = 0
        self._fill, self._room = fill, block - fill
        self._next_index += n

    def _end_block(self) -> None:
        """Holt's update of level and slope from a completed block's rest samples.

        Unless some sensor was walked sample by sample in this block, each sensor either
        rested below release all through it or was held above touch: its rest samples are
        all of the block or none, and the mask is not needed.
        """
        k, block = self._k, self.config.baseline_block
        if self._walked:
            np.less(self._block, self._limit, out=self._mask)  # 1.0 at a rest sample
            np.multiply(self._block, self._mask, out=self._masked)
            found = np.add.reduce(self._stats, axis=1).tolist()  # rest sums, then counts
            self._walked = False
        else:
            found = np.add.reduce(self._block, axis=1).tolist()
            found += [0.0 if on else float(block) for on in self._on]
        beta, keep, whole = self._beta, self._log_keep, self._whole_weight
        slopes, pressed = self._slope, self._pressed
        level: list[float] = []
        for i, old, slope, count in zip(range(k), self._bounds[0], slopes, found[k:], strict=True):
            predicted = old + slope
            if count:
                weight = whole if count == block else -math.expm1(count * keep)
                new = predicted + weight * (found[i] / count - predicted)
                slopes[i] = slope + beta * (new - old - slope)
                pressed[i] = 0
            else:
                new = self._pressed_block(i, predicted)
            level.append(new)
        self._set_level(level)

    def _pressed_block(self, i: int, predicted: float) -> float:
        """A block without a rest sample: the level moves along the slope, unless the sensor
        has been pressed so long that its rest level must have moved.

        Pressed ``rest_settle`` seconds, yet pressed and released on top of a floor within
        this block (touches riding on a re-seated sensor): the floor is the new rest level.
        Pressed ``max_hold`` seconds: the block's mean is.
        """
        row = self._block[i]
        floor = None
        if self._pressed[i] >= self._settle_blocks:
            low = float(row.min())
            if float(row.max()) - low >= 2.0 * self.config.touch_threshold:
                floor = low
        self._pressed[i] += 1
        if floor is None and self._pressed[i] < self._hold_blocks:
            return predicted
        self._slope[i] = 0.0
        self._pressed[i] = 0
        return float(row.mean()) if floor is None else floor

    def _stretch(
        self,
        x: NDArray[np.float64],
        at: int,
        stop: int,
        high: list[float],
        low: list[float] | None,
        started: list[TouchEvent],
        finished: list[TouchEvent],
    ) -> None:
        """Every sensor through the stretch ``x[:, at:stop]`` (inside one block), in sensor
        order. ``high`` and ``low`` are each sensor's extremes in it (``low`` None: found
        here, for sensors in contact): a sensor at rest staying below release, or in
        contact staying above touch, needs no walk."""
        on, below, candidate, above, peak = (
            self._on, self._below, self._candidate, self._above, self._peak
        )  # fmt: skip
        debounce, width, first = self.config.debounce, stop - at, self._next_index + at
        level, touch_at, release_at = self._bounds
        for i in range(self._k):
            values = None
            if on[i]:
                if low is None:
                    values = x[i, at:stop].tolist()
                    lowest = min(values)
                else:
                    lowest = low[i]
                if lowest > touch_at[i]:  # held firmly throughout: no edge possible
                    peak[i] = max(peak[i], high[i] - level[i])
                    above[i] += width
                    below[i] = 0
                    if candidate[i] < 0:
                        candidate[i] = first
                    continue
            elif not above[i] and high[i] < release_at[i]:
                run = below[i] = below[i] + width  # at rest and staying there
                if run >= debounce:
                    candidate[i] = -1
                continue
            self._walked = True
            if values is None:
                values = x[i, at:stop].tolist()
            self._sensor(i, values, first, started, finished)

    def _sensor(
        self,
        i: int,
        values: list[float],
        first: int,
        started: list[TouchEvent],
        finished: list[TouchEvent],
    ) -> None:
        """One sensor through one stretch of samples, sample by sample.

        Hysteresis and debounce: a contact is confirmed at the ``debounce``-th sample in a
        row above the touch threshold and backdated to the first sample above it since the
        sensor was last quiet; it ends at the ``debounce``-th in a row below release, dated
        to the first of them. The peak is the highest height from confirmation on.
        """
        level, touch_at, release_at = self._bounds
        base, touch, release = level[i], touch_at[i], release_at[i]
        debounce = self.config.debounce
        on, peak = self._on[i], self._peak[i]
        up, down, candidate = self._above[i], self._below[i], self._candidate[i]
        for j, value in enumerate(values, first):
            if value > touch:
                up, down = up + 1, 0
                if candidate < 0:
                    candidate = j
                if up >= debounce and not on:  # onset confirmed
                    on, peak, self._onset[i] = True, value - base, candidate
                    self._peak[i] = peak
                    started.append(self._event(i, candidate, None, j + 1))
                    continue
            elif value < release:
                up, down = 0, down + 1
                if down >= debounce:
                    candidate = -1
                    if on:  # release confirmed; the contact ended at the quiet run's start
                        on, self._peak[i] = False, peak
                        finished.append(self._event(i, self._onset[i], j - down + 1, j - down + 1))
                        continue
            else:
                up = down = 0
            if on and value - base > peak:
                peak = value - base
        self._on[i], self._peak[i] = on, peak
        self._above[i], self._below[i], self._candidate[i] = up, down, candidate


def _changes(started: list[TouchEvent], finished: list[TouchEvent]) -> TouchChanges:
    if not (started or finished):
        return _NO_CHANGES
    return TouchChanges(tuple(started), tuple(finished))


def detect_touches(
    samples: ArrayLike, config: TouchConfig, *, t0: float = 0.0, sample_rate: float | None = None
) -> tuple[TouchEvent, ...]:
    """All contacts in a whole recording of shape (sensors, samples), ordered by onset.

    ``sample_rate`` is the recording's rate when it is not the profile's (see
    :class:`TouchTracker`); without it the samples are taken to be at ``config.sample_rate``.
    """
    tracker = TouchTracker(config, t0=t0, sample_rate=sample_rate)
    changes = tracker.feed(samples)
    events = list(changes.finished) + list(tracker.finish())
    return tuple(sorted(events, key=lambda e: (e.onset, e.sensor)))


def touches_between(
    events: Iterable[TouchEvent], start: float, end: float
) -> tuple[TouchEvent, ...]:
    """The contacts whose onset falls in ``[start, end)`` — a conversation's answer window."""
    return tuple(e for e in events if start <= e.onset < end)


def classify_gestures(events: Sequence[TouchEvent], config: TouchConfig) -> tuple[Gesture, ...]:
    """Group contacts into gestures and name each by the first matching rule of the profile.

    Contacts join one group when each starts within ``gesture_gap`` seconds of the previous
    one's end on the same or a neighbouring sensor. A group no rule matches is named ``TOUCH``.
    """
    neighbours = {s.id: set(s.neighbours) | {s.id} for s in config.sensors}
    groups: list[list[TouchEvent]] = []
    for event in sorted(events, key=lambda e: e.onset):
        for group in reversed(groups):
            last = group[-1]
            last_end = last.onset + last.duration
            if event.onset - last_end <= config.gesture_gap and event.sensor in neighbours.get(
                last.sensor, {last.sensor}
            ):
                group.append(event)
                break
        else:
            groups.append([event])
    result: list[Gesture] = []
    for group in groups:
        sensors = len({e.sensor for e in group})
        duration = max(e.duration for e in group)
        name = next(
            (r.gesture for r in config.gestures if r.matches(sensors, len(group), duration)),
            "TOUCH",
        )
        positions = tuple(dict.fromkeys(e.position for e in group))
        end = max(e.onset + e.duration for e in group)
        result.append(Gesture(name, positions, group[0].onset, end, tuple(group)))
    return tuple(result)
