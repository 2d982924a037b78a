"""YIN pitch estimation (de Cheveigné & Kawahara 2002), vectorised over frames with FFTs.

Steps of the paper: (2) the difference function, here from an FFT cross-correlation and
running energy sums; (3) cumulative-mean normalisation; (4) an absolute threshold — the
first lag below it, else the first within ``fallback_margin`` of the global minimum, refined
to the lowest point within 15 % above that lag;
(5) parabolic interpolation. A frame is voiced when its aperiodicity (the normalised
difference at the chosen lag) is below ``voicing_threshold`` and its level is above
``energy_gate_db`` dBFS.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from empathy_rules.errors import InputError

__all__ = ["PitchTrack", "YinSettings", "yin", "yin_frames"]

_BATCH = 512


@dataclass(frozen=True)
class YinSettings:
    """Sizes in samples derived from a sample rate and the profile's seconds and Hz."""

    sample_rate: float
    window: int
    hop: int
    tau_min: int
    tau_max: int
    threshold: float
    fallback_margin: float
    voicing_threshold: float
    energy_gate_db: float

    @property
    def frame(self) -> int:
        """Samples one analysis frame spans: the window plus the largest lag."""
        return self.window + self.tau_max + 1

    @property
    def nfft(self) -> int:
        """FFT size: the next power of two holding a frame (no circular wrap)."""
        return 1 << (self.frame - 1).bit_length()

    @classmethod
    def create(
        cls,
        sample_rate: float,
        *,
        fmin: float,
        fmax: float,
        window: float,
        hop: float,
        threshold: float = 0.15,
        fallback_margin: float = 0.1,
        voicing_threshold: float = 0.4,
        energy_gate_db: float = -50.0,
    ) -> YinSettings:
        """Settings for ``sample_rate`` Hz; InputError when the rate cannot resolve ``fmax``."""
        if not (math.isfinite(sample_rate) and sample_rate > 0):
            raise InputError(f"sample rate must be a positive number of Hz, not {sample_rate}")
        if not 0 < fmin < fmax:
            raise InputError(f"pitch range needs 0 < fmin < fmax, got {fmin}..{fmax}")
        if sample_rate < 2.5 * fmax:
            raise InputError(
                f"a sample rate of {sample_rate:g} Hz is too low to track pitch up to {fmax:g} Hz"
                f" (need at least {2.5 * fmax:g} Hz)"
            )
        tau_min = max(2, math.floor(sample_rate / fmax))
        tau_max = math.ceil(sample_rate / fmin)
        win = max(round(window * sample_rate), tau_max)
        return cls(
            float(sample_rate),
            win,
            max(1, round(hop * sample_rate)),
            tau_min,
            tau_max,
            threshold,
            fallback_margin,
            voicing_threshold,
            energy_gate_db,
        )


@dataclass(frozen=True)
class PitchTrack:
    """Per-frame pitch: times (s, centre of the frame), f0 (Hz, 0 where unvoiced), voicing.

    ``candidate`` is the pitch estimate of every frame before the voicing decision.
    """

    times: NDArray[np.float64] = field(repr=False)
    f0: NDArray[np.float64] = field(repr=False)
    voiced: NDArray[np.bool_] = field(repr=False)
    aperiodicity: NDArray[np.float64] = field(repr=False)
    level_db: NDArray[np.float64] = field(repr=False)
    candidate: NDArray[np.float64] = field(repr=False)

    def pitches(self) -> list[float | None]:
        """f0 per frame with None for unvoiced frames (what a feature record carries)."""
        return [float(f) if v else None for f, v in zip(self.f0, self.voiced, strict=True)]


def yin_frames(frames: NDArray[np.float64], s: YinSettings) -> tuple[NDArray[np.float64], ...]:
    """(candidate f0, voiced, aperiodicity, level_db) of a (frames × ``s.frame``) array."""
    m = frames.shape[0]
    w, tmax, nfft = s.window, s.tau_max, s.nfft
    head = frames[:, :w]
    spec_head = np.fft.rfft(head, nfft, axis=1)
    spec = np.fft.rfft(frames, nfft, axis=1)
    cross = np.fft.irfft(spec * np.conj(spec_head), nfft, axis=1)[:, : tmax + 1]
    sq = np.concatenate([np.zeros((m, 1)), np.cumsum(frames * frames, axis=1)], axis=1)
    lag = np.arange(tmax + 1)
    energy_lag = sq[:, lag + w] - sq[:, lag]
    energy0 = sq[:, w : w + 1]
    diff = np.maximum(energy0 + energy_lag - 2.0 * cross, 0.0)
    diff[:, 0] = 0.0
    running = np.cumsum(diff[:, 1:], axis=1)
    cmnd = np.ones_like(diff)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = diff[:, 1:] * lag[1:] / running
    cmnd[:, 1:] = np.where(running > 1e-12 * np.maximum(energy0, 1e-300), ratio, 1.0)
    lo, hi = s.tau_min, tmax  # candidate lags lo..hi-1 (hi needed as right neighbour)
    centre = cmnd[:, lo:hi]
    floor = centre.min(axis=1, keepdims=True)
    has_dip = (centre < s.threshold).any(axis=1, keepdims=True)
    level_cut = np.where(has_dip, s.threshold, floor + s.fallback_margin)
    inside = centre <= level_cut
    index = np.arange(centre.shape[1])
    first = inside.argmax(axis=1)[:, None]
    # the bottom of that dip: the lowest point within 15 % of the lag where it went below
    dip = (index >= first) & (index + lo <= (first + lo) * 1.15)
    pick = np.where(dip, centre, np.inf).argmin(axis=1)
    tau = pick + lo
    rows = np.arange(m)
    y0, y1, y2 = cmnd[rows, tau - 1], cmnd[rows, tau], cmnd[rows, tau + 1]
    curve = y0 - 2.0 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = np.where(np.abs(curve) > 1e-12, 0.5 * (y0 - y2) / curve, 0.0)
    shift = np.clip(shift, -1.0, 1.0)
    aperiodicity = np.clip(y1, 0.0, None)
    f0 = s.sample_rate / (tau + shift)
    rms = np.sqrt(energy0[:, 0] / w)
    level = 20.0 * np.log10(np.maximum(rms, 1e-10))
    voiced = (aperiodicity < s.voicing_threshold) & (level > s.energy_gate_db)
    return f0, voiced, aperiodicity, level


def yin(samples: NDArray[np.float64], s: YinSettings, *, first_frame: int = 0) -> PitchTrack:
    """Pitch of every complete frame of ``samples`` (frame k starts at sample k·hop).

    ``first_frame`` numbers the first frame when ``samples`` starts at sample
    ``first_frame·hop`` of a longer stream (times are then on the stream's clock).
    """
    n = samples.shape[0]
    count = 0 if n < s.frame else (n - s.frame) // s.hop + 1
    parts: list[tuple[NDArray[np.float64], ...]] = []
    if count:
        view = np.lib.stride_tricks.sliding_window_view(samples, s.frame)[:: s.hop][:count]
        for at in range(0, count, _BATCH):
            parts.append(yin_frames(np.ascontiguousarray(view[at : at + _BATCH]), s))
    if parts:
        cand, voiced, aper, level = (np.concatenate([p[i] for p in parts]) for i in range(4))
    else:
        cand, aper, level = np.zeros(0), np.zeros(0), np.zeros(0)
        voiced = np.zeros(0, dtype=bool)
    index = np.arange(first_frame, first_frame + count)
    times = ((index * s.hop + 0.5 * s.frame) / s.sample_rate).astype(np.float64)
    voiced = voiced.astype(bool)
    return PitchTrack(times, np.where(voiced, cand, 0.0), voiced, aper, level, cand)
