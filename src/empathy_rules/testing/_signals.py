"""Synthetic audio with a known tempo, for testing and benchmarking tempo estimation."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["drum_kit"]


def drum_kit(
    bpm: float,
    snare: float = 1.0,
    swing: float | None = None,
    *,
    rate: int = 22_050,
    seconds: float = 9.0,
) -> NDArray[np.float64]:
    """A drum kit at ``bpm``: a kick on beats 1 and 3, a snare ``snare`` times the kick's level
    on 2 and 4, and (unless ``swing`` is None) quiet hi-hats on the beats and on off-beats
    delayed by ``swing`` (0 straight, 1/3 a triplet swing). Deterministic for a given tempo."""
    rng = np.random.default_rng(round(bpm))
    beat = 60.0 / bpm
    x = np.zeros(round(seconds * rate))
    t = np.arange(round(0.2 * rate)) / rate
    kick = np.sin(2 * np.pi * (50 + 100 * np.exp(-t * 30)) * t) * np.exp(-t * 20)
    noise = rng.standard_normal(t.size) * np.exp(-t * 25)
    hit = snare * (noise + 0.5 * np.sin(2 * np.pi * 190 * t) * np.exp(-t * 30))
    hat = 0.25 * rng.standard_normal(t.size // 4) * np.exp(-t[: t.size // 4] * 120)
    for k, at in enumerate(np.arange(0.05, seconds, beat)):
        parts = [(at, kick if k % 2 == 0 else hit)]
        if swing is not None:
            parts += [(at, hat), (at + beat * (0.5 + swing / 2), hat)]
        for start, sound in parts:
            i = int(start * rate)
            m = max(0, min(sound.size, x.size - i))
            x[i : i + m] += sound[:m]
    return np.asarray(0.4 * x / np.abs(x).max(), dtype=np.float64)
