"""A seeded simulator of a pressure-sensor array: drift, noise and contact chatter, with truth.

Use it to property-test touch settings: the stream's ``truth`` and ``contact`` say where the
contacts really were, so a detector's frame accuracy, false onsets and latency can be measured.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from empathy_rules.errors import InputError

__all__ = ["SimulatedTouch", "SimulatedTouchStream", "simulate_touch_stream"]


@dataclass(frozen=True)
class SimulatedTouch:
    """One true contact: sensor row, first and one-past-last sample index, and seconds."""

    sensor: int
    start: int
    stop: int
    onset: float
    release: float


@dataclass(frozen=True)
class SimulatedTouchStream:
    """Raw samples (sensors × samples) plus the contacts that produced them."""

    samples: NDArray[np.float64] = field(repr=False)
    rate: float
    truth: tuple[SimulatedTouch, ...]
    contact: NDArray[np.bool_] = field(repr=False)


def simulate_touch_stream(
    seed: int,
    *,
    sensors: int = 6,
    duration: float = 60.0,
    rate: float = 100.0,
    touches_per_minute: float = 12.0,
    min_touch: float = 0.12,
    max_touch: float = 3.0,
    min_gap: float = 0.4,
    level: tuple[float, float] = (0.5, 1.0),
    noise: float = 0.02,
    drift: float = 0.15,
    offset: tuple[float, float] = (0.1, 0.4),
    chatter: float = 0.5,
    ramp: int = 2,
) -> SimulatedTouchStream:
    """A reproducible stream: per sensor, Poisson contacts of log-uniform length.

    ``drift`` is the peak-to-peak slow wander of each sensor's rest level; ``chatter`` the
    chance that a contact edge bounces (one or two samples of lost contact right after onset
    or before release); ``ramp`` the samples a press takes to reach its level.
    """
    if sensors < 1 or duration <= 0 or rate <= 0:
        raise InputError("the simulator needs at least one sensor, a positive duration and rate")
    rng = np.random.default_rng(seed)
    n = round(duration * rate)
    t = np.arange(n) / rate
    samples = np.empty((sensors, n))
    contact = np.zeros((sensors, n), dtype=bool)
    truth: list[SimulatedTouch] = []
    for k in range(sensors):
        pressure = np.zeros(n)
        cursor = float(rng.exponential(60.0 / touches_per_minute))
        while True:
            length = float(np.exp(rng.uniform(np.log(min_touch), np.log(max_touch))))
            start, stop = round(cursor * rate), round((cursor + length) * rate)
            if stop >= n - 1:
                break
            shape = _press(rng, stop - start, level, ramp, chatter)
            pressure[start:stop] = shape
            contact[k, start:stop] = True
            truth.append(SimulatedTouch(k, start, stop, start / rate, stop / rate))
            cursor += length + min_gap + float(rng.exponential(60.0 / touches_per_minute))
        samples[k] = _rest(rng, t, duration, drift, offset) + pressure
        samples[k] += noise * rng.standard_normal(n)
    truth.sort(key=lambda s: (s.onset, s.sensor))
    return SimulatedTouchStream(samples, float(rate), tuple(truth), contact)


def _press(
    rng: np.random.Generator,
    size: int,
    level: tuple[float, float],
    ramp: int,
    chatter: float,
) -> NDArray[np.float64]:
    """One contact's pressure: a level, ramped in and out, jittered, its edges maybe bouncing."""
    height = rng.uniform(*level)
    shape = np.full(size, height)
    rise = min(ramp, size // 3)
    if rise:
        steps = np.arange(1, rise + 1) / (rise + 1)
        shape[:rise] *= steps
        shape[-rise:] *= steps[::-1]
    shape *= 1.0 + 0.05 * rng.standard_normal(shape.size)
    for edge in (0, 1):
        if rng.random() < chatter and shape.size > 8:
            width = int(rng.integers(1, 3))
            at = int(rng.integers(rise + 1, rise + 3))
            if edge == 0:
                shape[at : at + width] = 0.0
            else:
                shape[shape.size - at - width : shape.size - at] = 0.0
    return shape


def _rest(
    rng: np.random.Generator,
    t: NDArray[np.float64],
    duration: float,
    drift: float,
    offset: tuple[float, float],
) -> NDArray[np.float64]:
    """A sensor's rest level: an offset plus a slow sine wander of ``drift`` peak to peak."""
    phase = rng.uniform(0, 2 * np.pi)
    period = rng.uniform(0.5, 2.0) * duration
    wander = 0.5 * drift * np.sin(2 * np.pi * t / period + phase)
    rest: NDArray[np.float64] = rng.uniform(*offset) + wander
    return rest
