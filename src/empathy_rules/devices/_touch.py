"""Touch array: raw pressure samples → touch events by threshold processing (paper 000 §2.2).

Per sensor: a baseline that follows slow drift only while the sensor is untouched, a touch
threshold and a lower release threshold (hysteresis), and an N-sample debounce on both edges.
Everything inside a chunk is vectorised over sensors and time; :class:`TouchTracker` carries
the few numbers a chunk boundary needs, so any chunking gives the same events.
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


def _run_lengths(flags: NDArray[np.bool_], carry: NDArray[np.int64]) -> NDArray[np.int64]:
    """Length of the run of True ending at each sample, continuing ``carry`` from before."""
    n = flags.shape[1]
    pos = np.arange(n, dtype=np.int64)
    last_false = np.maximum.accumulate(np.where(flags, -1, pos), axis=1)
    runs = pos - last_false
    fresh = last_false < 0
    runs = np.where(fresh, pos + 1 + carry[:, None], runs)
    return np.where(flags, runs, 0)


class TouchTracker:
    """Streaming threshold processing for one sensor array; feed chunks of (sensors × samples).

    The samples are at ``config.sample_rate`` unless ``sample_rate`` says otherwise; then
    the profile's sample counts are kept as durations (:meth:`TouchConfig.at_rate`) and
    ``self.config`` is the rescaled configuration.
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
        block_s = config.baseline_block / config.sample_rate
        self._alpha = -math.expm1(-block_s / config.baseline_time_constant)
        self._beta = -math.expm1(-block_s / config.baseline_trend_time_constant)
        self._hold_blocks = max(1, math.ceil(config.max_hold / block_s))
        self._settle_blocks = max(1, math.ceil(config.rest_settle / block_s))
        self._thresholds = np.array([config.touch_threshold, config.release_threshold])
        self._pending = np.empty((k, 0))
        self._baseline: NDArray[np.float64] | None = None
        self._next_index = 0  # absolute index of the next sample to process
        self._state = np.zeros(k, dtype=bool)
        self._run_above = np.zeros(k, dtype=np.int64)
        self._run_below = np.zeros(k, dtype=np.int64)
        self._onset = np.zeros(k, dtype=np.int64)
        self._candidate = np.full(k, -1, dtype=np.int64)  # first sample above since last quiet
        self._peak = np.zeros(k)
        self._slope = np.zeros(k)  # baseline change per block (Holt's trend)
        self._block_parts: list[NDArray[np.float64]] = []  # the current block's samples
        self._pressed = np.zeros(k, dtype=np.int64)  # blocks in a row without a rest sample
        self._pos = np.arange(0)
        self._rows = np.arange(k)[:, None]

    # -- public ----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Stream time of the next sample."""
        return self.t0 + (self._next_index + self._pending.shape[1]) / self.config.sample_rate

    def active(self) -> tuple[TouchEvent, ...]:
        """Contacts in progress now (release None)."""
        end = self._next_index
        return tuple(
            self._event(int(i), int(self._onset[i]), None, end) for i in np.flatnonzero(self._state)
        )

    def feed(self, samples: ArrayLike) -> TouchChanges:
        """Process a (sensors, samples) chunk; returns the contacts it started and ended."""
        chunk = as_finite_array(samples, "touch samples", ndim=2)
        if chunk.shape[0] != self._k:
            raise InputError(
                f"touch samples have {chunk.shape[0]} rows but the profile has {self._k} sensors"
                f" ({', '.join(self.config.sensor_ids)})"
            )
        if self._baseline is None:
            self._pending = np.concatenate([self._pending, chunk], axis=1)
            if self._pending.shape[1] < self.config.baseline_init:
                return TouchChanges()
            self._baseline = np.median(self._pending[:, : self.config.baseline_init], axis=1)
            chunk, self._pending = self._pending, np.empty((self._k, 0))
        started: list[TouchEvent] = []
        finished: list[TouchEvent] = []
        if chunk.shape[1]:
            self._process(chunk, self._baselines(chunk), started, finished)
        if not (started or finished):
            return _NO_CHANGES
        return TouchChanges(tuple(started), tuple(finished))

    def finish(self) -> tuple[TouchEvent, ...]:
        """Contacts still in progress at the end of the stream (release None)."""
        return self.active()

    # -- internals -------------------------------------------------------------------------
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
            peak=float(self._peak[i]),
        )

    def _baselines(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """The baseline in force at every sample of a chunk (constant within a block; a
        (sensors, 1) column when the chunk lies inside one block).

        A block's samples are kept until it completes; then its statistics update the
        level and slope (see :class:`TouchConfig`). A chunk inside one block costs no array
        operation, and any chunking gives the same sums.
        """
        assert self._baseline is not None  # set before the first chunk is processed
        block = self.config.baseline_block
        n = x.shape[1]
        index, at = self._next_index, 0
        levels: list[NDArray[np.float64]] = []
        widths: list[int] = []
        while at < n:
            width = min(block - (index % block), n - at)
            self._block_parts.append(x[:, at : at + width] if width < n else x)
            levels.append(self._baseline)
            widths.append(width)
            index, at = index + width, at + width
            if index % block == 0:
                self._end_block()
        if len(levels) == 1:
            return levels[0][:, None]  # broadcast over the chunk's samples
        return np.repeat(np.stack(levels, axis=1), widths, axis=1)

    def _end_block(self) -> None:
        """Holt's update of level and slope from a completed block's rest samples."""
        assert self._baseline is not None
        cfg = self.config
        part = np.concatenate(self._block_parts, axis=1)
        self._block_parts = []
        level, slope = self._baseline, self._slope
        rest = part < (level + cfg.release_threshold)[:, None]
        count = rest.sum(axis=1)
        low, high = part.min(axis=1), part.max(axis=1)
        predicted = level + slope
        mean = (part * rest).sum(axis=1) / np.maximum(count, 1)
        weight = -np.expm1(count / cfg.baseline_block * math.log1p(-self._alpha))
        new = np.where(count > 0, predicted + weight * (mean - predicted), predicted)
        trend = np.where(count > 0, slope + self._beta * (new - level - slope), slope)
        # pressed a while, yet pressed and released on top of a floor within one block: the
        # floor is the new rest level (a re-seated sensor), and touches ride on it
        riding = (
            (count == 0)
            & (self._pressed >= self._settle_blocks)
            & (high - low >= 2.0 * cfg.touch_threshold)
        )
        self._pressed = np.where(count > 0, 0, self._pressed + 1)
        moved = self._pressed >= self._hold_blocks  # pressed too long: the rest level moved
        if moved.any() or riding.any():
            new = np.where(moved, part.mean(axis=1), new)
            new = np.where(riding, low, new)
            trend = np.where(moved | riding, 0.0, trend)
            self._pressed = np.where(moved | riding, 0, self._pressed)
        self._baseline, self._slope = new, trend

    def _steady(self, height: NDArray[np.float64]) -> bool:
        """Fast path: no contact can start or end in this chunk (sensors in contact stay at
        or above the release threshold, the others below it with no onset run pending);
        then only the runs, peaks and candidates move. False: the full machine must run."""
        cfg = self.config
        state = self._state
        if not state.any():  # every sensor at rest: the leanest case
            if self._run_above.any() or not bool((height < cfg.release_threshold).all()):
                return False
            self._run_below += height.shape[1]
            self._candidate[self._run_below >= cfg.debounce] = -1
            self._next_index += height.shape[1]
            return True
        if bool((self._run_above * ~state).any()):
            return False
        n = height.shape[1]
        low_n = (height < cfg.release_threshold).sum(axis=1)
        if not bool(np.where(state, low_n == 0, low_n == n).all()):
            return False
        above = height > cfg.touch_threshold
        above_n = above.sum(axis=1)
        last_not = n - 1 - np.argmin(above[:, ::-1], axis=1)  # the last sample not above
        run = np.where(above_n == n, self._run_above + n, n - 1 - last_not)
        self._run_above = np.where(state, run, 0)
        self._peak = np.where(state, np.maximum(self._peak, height.max(axis=1)), self._peak)
        first = np.where(above_n > 0, self._next_index + above.argmax(axis=1), -1)
        self._candidate = np.where(state & (self._candidate < 0), first, self._candidate)
        self._run_below = np.where(state, 0, self._run_below + n)
        self._candidate[~state & (self._run_below >= cfg.debounce)] = -1
        self._next_index += n
        return True

    def _process(
        self,
        x: NDArray[np.float64],
        baseline: NDArray[np.float64],
        started: list[TouchEvent],
        finished: list[TouchEvent],
    ) -> None:
        cfg = self.config
        height = x - baseline
        if self._steady(height):
            return
        above = height > cfg.touch_threshold
        run_above = _run_lengths(above, self._run_above)
        run_below = _run_lengths(height < cfg.release_threshold, self._run_below)
        d = cfg.debounce
        n = x.shape[1]
        pos = self._positions(n)
        event = np.where(run_above >= d, 1, np.where(run_below >= d, 0, -1))
        last = np.maximum.accumulate(np.where(event >= 0, pos, -1), axis=1)
        state = np.where(
            last >= 0,
            event[self._rows, np.maximum(last, 0)] == 1,
            self._state[:, None],
        )
        quiet = np.maximum.accumulate(np.where(run_below >= d, pos, -1), axis=1)
        cursor = self._edges(state, height, quiet, above, run_below, started, finished)
        held = state[:, -1]
        if held.any():  # the peak of contacts still in progress, from their last edge on
            tail = np.where(pos >= cursor[:, None], height, -np.inf).max(axis=1)
            self._peak = np.where(held, np.maximum(self._peak, tail), self._peak)
        self._carry_candidates(quiet[:, -1], above, pos)
        self._state = held.copy()
        self._run_above = run_above[:, -1].copy()
        self._run_below = run_below[:, -1].copy()
        self._next_index += n

    def _positions(self, n: int) -> NDArray[np.int64]:
        """``arange(n)`` (kept: live chunks are mostly of one size)."""
        if self._pos.size != n:
            self._pos = np.arange(n)
        return self._pos

    def _edges(
        self,
        state: NDArray[np.bool_],
        height: NDArray[np.float64],
        quiet: NDArray[np.int64],
        above: NDArray[np.bool_],
        run_below: NDArray[np.int64],
        started: list[TouchEvent],
        finished: list[TouchEvent],
    ) -> NDArray[np.int64]:
        """Walk the (few) edges in time order; returns each sensor's last edge position."""
        base = self._next_index
        previous = np.concatenate([self._state[:, None], state[:, :-1]], axis=1)
        cursor = np.zeros(self._k, dtype=np.int64)
        for row, col in np.argwhere(state != previous):
            i, t = int(row), int(col)
            if state[i, t]:  # onset confirmed at t
                self._onset[i] = self._start_of(i, t, quiet, above)
                self._peak[i] = float(height[i, t])
                started.append(self._event(i, int(self._onset[i]), None, base + t + 1))
            else:  # release confirmed at t
                seg = height[i, cursor[i] : t]
                if seg.size:
                    self._peak[i] = max(self._peak[i], float(seg.max()))
                release = base + t - int(run_below[i, t]) + 1
                finished.append(self._event(i, int(self._onset[i]), release, release))
            cursor[i] = t
        return cursor

    def _carry_candidates(
        self, quiet: NDArray[np.int64], above: NDArray[np.bool_], pos: NDArray[np.int64]
    ) -> None:
        """Each sensor's first sample above the touch threshold since it was last quiet."""
        base = self._next_index
        after = above & (pos[None, :] > quiet[:, None])
        since_quiet = np.where(after.any(axis=1), base + after.argmax(axis=1), -1)
        first = np.where(above.any(axis=1), base + above.argmax(axis=1), -1)
        keep = np.where(self._candidate < 0, first, self._candidate)
        self._candidate = np.where(quiet >= 0, since_quiet, keep)

    def _start_of(self, i: int, t: int, quiet: NDArray[np.int64], above: NDArray[np.bool_]) -> int:
        """Onset of a contact confirmed at chunk sample ``t``: its first sample above the
        touch threshold since the sensor was last quiet (``debounce`` samples below release),
        so chatter right after contact does not delay the onset."""
        q = int(quiet[i, t])
        if q >= 0:
            return self._next_index + q + 1 + int(above[i, q + 1 : t + 1].argmax())
        if self._candidate[i] >= 0:
            return int(self._candidate[i])
        return self._next_index + int(above[i, : t + 1].argmax())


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
