"""Drum takes closer to a played recording than ``drum_kit``: band-limited hi-hats, kick and
snare shapes with a body and a wire or clap noise, grooves, velocities, humanised timing,
tempo drift and a room's reverb tail."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["BEDS", "CLICKS", "GROOVES", "TAKE_KITS", "drum_take", "metronome"]

TAKE_KITS = ("studio", "room", "machine")
"""Sounds of :func:`drum_take`: a close-miked kit, a brighter kit in a room, a drum machine
(long kick, hand clap, metallic hats)."""

CLICKS = ("beep", "wood", "click", "noise")
"""Sounds of :func:`metronome`: a Hann-shaped beep, a woodblock's decaying sine, a 1 ms
click, a noise burst (the downbeat's beep and woodblock are higher)."""

BEDS = ("tone", "chord", "hum", "noise")
"""Other sounds :func:`metronome` can play under the clicks: a steady sine, a four-note
chord, a harmonic hum with a slow vibrato, white noise."""

GROOVES: dict[str, dict[str, tuple[tuple[int, float], ...]]] = {
    # sixteenth steps of one bar with a velocity: kick, snare, hi-hat
    "rock": {
        "kick": ((0, 1.0), (8, 0.9)),
        "snare": ((4, 1.0), (12, 1.0)),
        "hat": tuple((s, 1.0 if s % 4 == 0 else 0.7) for s in range(0, 16, 2)),
    },
    "push": {
        "kick": ((0, 1.0), (8, 0.9), (10, 0.7)),
        "snare": ((4, 1.0), (12, 1.0)),
        "hat": tuple((s, 1.0 if s % 4 == 0 else 0.7) for s in range(0, 16, 2)),
    },
    "ghosts": {
        "kick": ((0, 1.0), (7, 0.6), (8, 0.9)),
        "snare": ((4, 1.0), (6, 0.12), (12, 1.0), (15, 0.15)),
        "hat": tuple((s, 1.0 if s % 4 == 0 else 0.6) for s in range(16)),
    },
    "four_floor": {
        "kick": ((0, 1.0), (4, 1.0), (8, 1.0), (12, 1.0)),
        "snare": ((4, 0.9), (12, 0.9)),
        "hat": tuple((s, 0.9) for s in (2, 6, 10, 14)),
    },
    "sparse": {  # kick and snare only, a quarter-note ride
        "kick": ((0, 1.0), (8, 0.9)),
        "snare": ((4, 1.0), (12, 1.0)),
        "hat": tuple((s, 0.8) for s in range(0, 16, 4)),
    },
}
"""Bar patterns of :func:`drum_take` (sixteenth step, velocity) for each drum."""


def _band(rng: np.random.Generator, n: int, low: float, high: float, rate: int) -> NDArray[Any]:
    """White noise band-passed to ``low`` … ``high`` Hz (smooth edges), unit RMS."""
    spec = np.fft.rfft(rng.standard_normal(n))
    f = np.fft.rfftfreq(n, 1.0 / rate)
    gain = 1.0 / (1.0 + (low / np.maximum(f, 1.0)) ** 4) / (1.0 + (f / high) ** 4)
    x = np.fft.irfft(spec * gain, n)
    return np.asarray(x / max(float(np.sqrt(np.mean(x * x))), 1e-12))


def _take_sounds(kit: str, rng: np.random.Generator, rate: int) -> dict[str, NDArray[np.float64]]:
    """Kick, snare (or clap) and closed and open hi-hat of ``kit``, with random detail."""
    t = np.arange(round(0.8 * rate)) / rate
    n = t.size
    top = min(0.45 * rate, 14_000.0)
    f0, sweep = rng.uniform(45, 65), rng.uniform(50, 120)
    kick_decay = 4.0 if kit == "machine" else rng.uniform(10, 18)
    phase = 2 * np.pi * np.cumsum(f0 + sweep * np.exp(-t * rng.uniform(25, 45))) / rate
    kick = np.sin(phase) * np.exp(-t * kick_decay)
    kick += 0.15 * _band(rng, n, 1500, 5000, rate) * np.exp(-t * 300)  # the beater
    if kit == "machine":
        bursts = sum(np.roll(np.exp(-t * 150), round(d * rate)) for d in (0.0, 0.009, 0.019))
        snare = _band(rng, n, 700, 2800, rate) * (np.asarray(bursts) + 0.3 * np.exp(-t * 12))
    else:
        body_f = rng.uniform(170, 240)
        body = np.sin(2 * np.pi * body_f * t) + 0.5 * np.sin(2 * np.pi * 1.6 * body_f * t)
        low = 1500 if kit == "studio" else 2500
        wires = _band(rng, n, low, top, rate) * np.exp(-t * rng.uniform(14, 24))
        snare = 0.6 * body * np.exp(-t * rng.uniform(25, 40)) + 0.5 * wires
    if kit == "machine":
        ring = sum(np.sign(np.sin(2 * np.pi * f * t)) for f in (263, 400, 421, 531, 588, 845))
        spec = np.fft.rfft(np.asarray(ring, dtype=np.float64))
        f = np.fft.rfftfreq(n, 1.0 / rate)
        metal = np.fft.irfft(spec / (1.0 + (6000 / np.maximum(f, 1.0)) ** 4), n)
        noise = metal / max(float(np.sqrt(np.mean(metal * metal))), 1e-12)
    else:
        noise = _band(rng, n, rng.uniform(5000, 7000), top, rate)
    closed = 0.3 * noise * np.exp(-t * rng.uniform(50, 90))
    opened = 0.25 * noise * np.exp(-t * rng.uniform(5, 9))
    return {"kick": kick, "snare": snare, "hat": closed, "open": opened}


def _onsets(
    bpm: float, groove: str, swing: float, drift: float, seconds: float, rng: np.random.Generator
) -> list[tuple[float, str, float]]:
    """(time, drum, velocity) of every hit: the tempo drifts linearly by ``drift`` (a share,
    from −drift to +drift over the take), off-beat eighths (sixteenths when the hats play
    sixteenths) are delayed by ``swing`` of their step."""
    bars = int(seconds * bpm * (1 + abs(drift)) / 240.0) + 2
    grid = np.arange(4 * bars * 16 + 1) / 16.0  # beats, a sixty-fourth apart
    local = bpm * (1.0 + drift * (2.0 * grid / grid[-1] - 1.0))
    at = 0.05 + np.concatenate([[0.0], np.cumsum(60.0 / local[:-1] / 16.0)])
    notes = GROOVES[groove]
    step = 1 if len(notes["hat"]) == 16 else 2
    hits: list[tuple[float, str, float]] = []
    for bar in range(bars):
        for drum, where in notes.items():
            for s, velocity in where:
                beat = 4 * bar + s / 4.0 + (swing * step / 4.0 if (s // step) % 2 else 0.0)
                t = float(np.interp(beat, grid, at))
                hits.append((t, drum, velocity * rng.uniform(0.85, 1.1)))
    return sorted(hits)


def drum_take(
    bpm: float,
    *,
    groove: str = "rock",
    kit: str = "studio",
    snare: float = 1.0,
    hats: float = 1.0,
    swing: float = 0.0,
    open_hats: bool = False,
    drift: float = 0.0,
    humanise: float = 0.01,
    reverb: float = 0.0,
    noise_db: float | None = None,
    seed: int = 0,
    rate: int = 22_050,
    seconds: float = 9.0,
) -> NDArray[np.float64]:
    """A played-sounding drum take at ``bpm``: ``groove`` (a key of ``GROOVES``) on ``kit``
    (one of ``TAKE_KITS``), the snare ``snare`` and the hi-hats ``hats`` times their level,
    off-beats swung by ``swing``, open hi-hats on the off-beat eighths (choked by the next),
    every hit moved by up to ``humanise`` seconds, the tempo drifting by ``drift``, a reverb
    tail of ``reverb`` wet level, white noise at ``noise_db``. Deterministic for a seed."""
    rng = np.random.default_rng(seed)
    sounds = _take_sounds(kit, rng, rate)
    gain = {"kick": 1.0, "snare": snare, "hat": hats}
    x = np.zeros(round(seconds * rate))
    hits = _onsets(bpm, groove, swing, drift, seconds, rng)
    hat_times = [t for t, d, _ in hits if d == "hat"]
    for t, drum, velocity in hits:
        i = int((t + rng.uniform(-humanise, humanise)) * rate)
        if i < 0 or i >= x.size:
            continue
        sound = sounds[drum]
        if drum == "hat" and open_hats and round((t - 0.05) * bpm / 30.0) % 2:
            later = [h for h in hat_times if h > t + 1e-3]
            length = round(((later[0] - t) if later else 1.0) * rate)
            sound = sounds["open"][:length].copy()
            sound[-min(length, rate // 200) :] *= np.linspace(1.0, 0.0, min(length, rate // 200))
        m = min(sound.size, x.size - i)
        x[i : i + m] += gain[drum] * velocity * sound[:m]
    if reverb > 0:
        tail = np.arange(round(rng.uniform(0.3, 0.9) * rate)) / rate
        ir = rng.standard_normal(tail.size) * np.exp(-tail * 6.9 / tail[-1])
        ir[: rate // 100] = 0.0  # the first reflection after about 10 ms
        size = 1 << (x.size + ir.size).bit_length()
        wet = np.fft.irfft(np.fft.rfft(x, size) * np.fft.rfft(ir, size), size)[: x.size]
        x = x + reverb * wet * float(np.std(x)) / max(float(np.std(wet)), 1e-12)
    if noise_db is not None:
        x += np.sqrt(float(np.mean(x**2)) / 10.0 ** (noise_db / 10.0)) * rng.standard_normal(x.size)
    return np.asarray(0.4 * x / max(float(np.abs(x).max()), 1e-12), dtype=np.float64)


def _click(sound: str, down: bool, size: int, rng: np.random.Generator, rate: int) -> NDArray[Any]:
    """One metronome click of ``sound`` (a higher one on the downbeat)."""
    t = np.arange(size) / rate
    if sound == "beep":
        return np.sin(2 * np.pi * (1500.0 if down else 1000.0) * t) * np.hanning(2 * size)[size:]
    if sound == "wood":
        return np.sin(2 * np.pi * (1800.0 if down else 1100.0) * t) * np.exp(-t * 120)
    if sound == "click":
        return np.where(t < 0.001, 1.0, 0.0)
    return rng.standard_normal(size) * np.exp(-t * 300)


def _bed(bed: str, n: int, rng: np.random.Generator, rate: int) -> NDArray[Any]:
    """``bed`` (one of ``BEDS``) at unit peak-ish level."""
    t = np.arange(n) / rate
    if bed == "tone":
        return np.sin(2 * np.pi * rng.uniform(100, 400) * t)
    if bed == "chord":
        parts = [np.sin(2 * np.pi * f * t) for f in (220.0, 277.2, 329.6, 440.0)]
        return np.asarray(0.5 * np.sum(parts, axis=0), dtype=np.float64)
    if bed == "hum":
        phase = 2 * np.pi * np.cumsum(100.0 + 10.0 * np.sin(2 * np.pi * 0.3 * t)) / rate
        parts = [(0.6**k) * np.sin((k + 1) * phase) for k in range(5)]
        return np.asarray(0.6 * np.sum(parts, axis=0), dtype=np.float64)
    return 0.1 * rng.standard_normal(n)


def metronome(
    bpm: float,
    *,
    meter: int = 4,
    sound: str = "beep",
    accent: float = 2.0,
    bed: str | None = None,
    bed_level: float = 0.2,
    seed: int = 0,
    rate: int = 22_050,
    seconds: float = 9.0,
) -> NDArray[np.float64]:
    """A metronome at ``bpm``: 40 ms clicks of ``sound`` (one of ``CLICKS``), every
    ``meter``-th one (none when 1) a downbeat ``accent`` times louder and higher, starting
    somewhere in the first 0.3 s, optionally over ``bed`` (one of ``BEDS``) at ``bed_level``
    against the clicks' peak of 0.4. Deterministic for a seed."""
    rng = np.random.default_rng(seed)
    n = round(seconds * rate)
    x = np.zeros(n)
    size = round(0.04 * rate)
    for k, at in enumerate(np.arange(0.05 + rng.uniform(0.0, 0.3), seconds, 60.0 / bpm)):
        i = int(at * rate)
        down = meter > 1 and k % meter == 0
        m = min(size, n - i)
        x[i : i + m] += (accent if down else 1.0) * _click(sound, down, size, rng, rate)[:m]
    x = 0.4 * x / max(float(np.abs(x).max()), 1e-12)
    if bed is not None:
        x = x + bed_level * _bed(bed, n, rng, rate)
    return np.asarray(x, dtype=np.float64)
