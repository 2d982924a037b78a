"""Pitch tracking: YIN candidates (de Cheveigné & Kawahara 2002) joined by a path finder.

1. **Decimation.** The signal is low-passed (a Hann-windowed sinc) and kept every
   ``factor``-th sample, the whole factor bringing the rate nearest ``analysis_rate`` Hz (and
   at least 2.5 × ``fmax``): a voice's
   pitch needs neither the band above 4 kHz nor the cost of analysing it.
2. **Candidates.** Per frame the YIN cumulative-mean-normalised difference ``d'(τ)`` is
   computed with FFTs; its ``candidates`` deepest local minima with ``1/fmax ≤ τ ≤ 1/fmin``
   become pitch candidates (parabolic interpolation), each with a strength
   ``1 − d'(τ) + octave_cost · log2(f / fmin)`` (Praat's octave cost favours the higher of
   equally periodic lags, so undertones lose).
3. **Path.** A Viterbi search over the candidates plus an "unvoiced" state per frame
   (Boersma 1993, as Praat's path finder and pYIN do): a voiced-to-voiced step costs
   ``octave_jump_cost · |log2(f1/f2)|``, a voicing change ``voiced_unvoiced_cost``; the
   unvoiced state is worth ``voicing_threshold``, plus up to 2 more as the frame's level
   falls to ``energy_gate_db``. An isolated aperiodic frame or an octave jump costs more
   than it gains, so neither survives. The search is *fixed-lag*: frame ``k`` is decided
   when frame ``k + lookahead`` is known, so a stream and a whole file agree.
4. **Times.** The difference function of a frame starting at ``s`` measures the signal
   around ``s + (window + τ)/2``, which depends on the lag; each voiced estimate is moved to
   the frame's nominal time by interpolating along its voiced neighbours (no lag-dependent
   time bias on glides). Pitches are clipped to ``[fmin, fmax]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from empathy_rules.errors import InputError

__all__ = ["PitchStream", "PitchTrack", "YinSettings", "yin", "yin_frames"]

_BATCH = 512
"""Frames whose spectra are computed at a time (bounded temporaries)."""

_FIR_HALF = 8
"""Half the decimation filter's length, in decimated samples."""


def _lowpass(factor: int) -> NDArray[np.float64]:
    """Taps of a Hann-windowed sinc for decimation by ``factor`` (cut-off at 0.8 × Nyquist)."""
    if factor == 1:
        return np.ones(1)
    n = 2 * _FIR_HALF * factor + 1
    cutoff = 0.8 * 0.5 / factor  # cycles per input sample
    k = np.arange(n) - (n - 1) / 2
    taps = 2 * cutoff * np.sinc(2 * cutoff * k) * np.hanning(n + 2)[1:-1]
    return np.asarray(taps / taps.sum(), dtype=np.float64)


def _smooth(n: int) -> int:
    """The smallest number ≥ ``n`` with no prime factor above 5 (fast FFT sizes)."""
    best = 1 << (n - 1).bit_length()
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            size = p35 * (1 << max(0, (n - 1) // p35).bit_length()) if p35 < n else p35
            best = min(best, size)
            p35 *= 3
        p5 *= 5
    return best


@dataclass(frozen=True)
class YinSettings:
    """Sizes in samples of the decimated signal, and the path finder's costs.

    ``sample_rate`` is the input's rate, ``factor`` the decimation; ``window``, ``hop``,
    ``tau_min`` and ``tau_max`` count samples at ``rate`` = ``sample_rate / factor``.
    """

    sample_rate: float
    factor: int
    window: int
    hop: int
    tau_min: int
    tau_max: int
    fmin: float
    fmax: float
    candidates: int = 5
    octave_cost: float = 0.02
    octave_jump_cost: float = 0.35
    voiced_unvoiced_cost: float = 0.14
    voicing_threshold: float = 0.45
    energy_gate_db: float = -50.0
    lookahead: int = 15
    memory_fade: float = 0.9
    taps: NDArray[np.float64] = field(default_factory=lambda: np.ones(1), repr=False, compare=False)

    @property
    def rate(self) -> float:
        """Rate of the decimated signal the frames are cut from."""
        return self.sample_rate / self.factor

    @property
    def frame(self) -> int:
        """Samples one analysis frame spans: the window plus the largest lag."""
        return self.window + self.tau_max + 1

    @property
    def nfft(self) -> int:
        """FFT size: the smallest 2·3·5-smooth size holding a frame (no circular wrap)."""
        return _smooth(self.frame)

    @property
    def delay(self) -> float:
        """Input samples between a decimated sample's index × factor and its time."""
        return (self.taps.size - 1) / 2

    def frame_time(self, index: NDArray[np.float64]) -> NDArray[np.float64]:
        """Nominal time (s) of frame ``index``: its start plus half a window and a mid lag."""
        mid = 0.5 * (self.window + 0.5 * (self.tau_min + self.tau_max))
        return ((index * self.hop + mid) * self.factor + self.delay) / self.sample_rate

    @classmethod
    def create(
        cls,
        sample_rate: float,
        *,
        fmin: float,
        fmax: float,
        window: float,
        hop: float,
        analysis_rate: float = 8000.0,
        candidates: int = 5,
        octave_cost: float = 0.02,
        octave_jump_cost: float = 0.35,
        voiced_unvoiced_cost: float = 0.14,
        voicing_threshold: float = 0.45,
        energy_gate_db: float = -50.0,
        lookahead: float = 0.15,
        pitch_memory: float = 0.1,
    ) -> YinSettings:
        """Settings for ``sample_rate`` Hz; InputError when the rate cannot resolve ``fmax``.

        Costs are per 10 ms hop (as Praat's) and scaled to the hop used.
        """
        if not (math.isfinite(sample_rate) and sample_rate > 0):
            raise InputError(f"sample rate must be a positive number of Hz, not {sample_rate}")
        if not 0 < fmin < fmax:
            raise InputError(f"pitch range needs 0 < fmin < fmax, got {fmin}..{fmax}")
        if sample_rate < 2.5 * fmax:
            raise InputError(
                f"a sample rate of {sample_rate:g} Hz is too low to track pitch up to {fmax:g} Hz"
                f" (need at least {2.5 * fmax:g} Hz)"
            )
        factor = max(1, round(sample_rate / analysis_rate))
        while factor > 1 and sample_rate / factor < 2.5 * fmax:
            factor -= 1
        rate = sample_rate / factor
        tau_min = max(2, math.floor(rate / fmax))
        tau_max = math.ceil(rate / fmin)
        hop_n = max(1, round(hop * rate))
        scale = 0.01 / (hop_n / rate)
        return cls(
            float(sample_rate),
            factor,
            max(round(window * rate), tau_max),
            hop_n,
            tau_min,
            tau_max,
            float(fmin),
            float(fmax),
            max(1, int(candidates)),
            octave_cost,
            octave_jump_cost * scale,
            voiced_unvoiced_cost * scale,
            voicing_threshold,
            energy_gate_db,
            max(1, round(lookahead * rate / hop_n)),
            math.exp(-hop_n / rate / pitch_memory),
            _lowpass(factor),
        )


@dataclass(frozen=True)
class PitchTrack:
    """Per-frame pitch: times (s), f0 (Hz, 0 where unvoiced), voicing.

    ``candidate`` is each frame's pitch before the voicing decision (the path's pitch where
    voiced, the strongest candidate elsewhere); ``aperiodicity`` is ``d'`` there.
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

    @classmethod
    def empty(cls) -> PitchTrack:
        """A track of no frames."""
        z = np.zeros(0)
        return cls(z, z, np.zeros(0, dtype=bool), z, z, z)

    @classmethod
    def join(cls, parts: list[PitchTrack]) -> PitchTrack:
        """The frames of ``parts`` one after the other."""
        if not parts:
            return cls.empty()
        names = ("times", "f0", "voiced", "aperiodicity", "level_db", "candidate")
        return cls(*(np.concatenate([getattr(p, n) for p in parts]) for n in names))


def _cmnd(frames: NDArray[np.float64], s: YinSettings) -> tuple[NDArray[np.float64], ...]:
    """(d' for lags 0..tau_max, level in dBFS) of a (frames × ``s.frame``) array."""
    m = frames.shape[0]
    w, tmax, nfft = s.window, s.tau_max, s.nfft
    spec_head = np.fft.rfft(frames[:, :w], nfft, axis=1)
    spec = np.fft.rfft(frames, nfft, axis=1)
    cross = np.fft.irfft(spec * np.conj(spec_head), nfft, axis=1)[:, : tmax + 1]
    sq = np.concatenate([np.zeros((m, 1)), np.cumsum(frames * frames, axis=1)], axis=1)
    energy0 = sq[:, w : w + 1]
    diff = energy0 + (sq[:, w : w + tmax + 1] - sq[:, : tmax + 1]) - 2.0 * cross
    np.maximum(diff, 0.0, out=diff)
    diff[:, 0] = 0.0
    running = np.cumsum(diff[:, 1:], axis=1)
    cmnd = np.ones_like(diff)
    lag = np.arange(1, tmax + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = diff[:, 1:] * lag / running
    cmnd[:, 1:] = np.where(running > 1e-12 * np.maximum(energy0, 1e-300), ratio, 1.0)
    level = 10.0 * np.log10(np.maximum(energy0[:, 0] / w, 1e-20))
    return cmnd, level


def yin_frames(frames: NDArray[np.float64], s: YinSettings) -> tuple[NDArray[np.float64], ...]:
    """(f0, strength, d') of each frame's candidates (frames × ``s.candidates``), and level.

    Missing candidates have f0 NaN and strength −inf.
    """
    cmnd, level = _cmnd(frames, s)
    lo, hi = s.tau_min, s.tau_max  # lags lo..hi-1 (hi is needed as a right neighbour)
    inner = cmnd[:, lo:hi]
    minimum = (inner < cmnd[:, lo - 1 : hi - 1]) & (inner <= cmnd[:, lo + 1 : hi + 1])
    # rank the minima by strength, octave cost included: of equally deep dips at τ, 2τ, 3τ …
    # (a clean periodic signal) the shortest lag must be among the candidates
    bonus = s.octave_cost * np.log2(s.rate / np.arange(lo, hi) / s.fmin)
    masked = np.where(minimum, inner - bonus, np.inf)
    k = min(s.candidates, masked.shape[1])
    if k < masked.shape[1]:
        pick = np.argpartition(masked, k - 1, axis=1)[:, :k]
    else:
        pick = np.broadcast_to(np.arange(masked.shape[1]), masked.shape).copy()
    rows = np.arange(cmnd.shape[0])[:, None]
    valid = np.isfinite(masked[rows, pick])
    tau = pick + lo
    y0, y1, y2 = cmnd[rows, tau - 1], cmnd[rows, tau], cmnd[rows, tau + 1]
    curve = y0 - 2.0 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = np.where(np.abs(curve) > 1e-12, 0.5 * (y0 - y2) / curve, 0.0)
    shift = np.clip(shift, -1.0, 1.0)
    dip = np.clip(y1 - 0.25 * (y0 - y2) * shift, 0.0, None)
    f0 = np.clip(s.rate / (tau + shift), s.fmin, s.fmax)
    strength = 1.0 - dip + s.octave_cost * np.log2(f0 / s.fmin)
    return (
        np.where(valid, f0, np.nan),
        np.where(valid, strength, -np.inf),
        np.where(valid, dip, 1.0),
        level,
    )


def _transition_costs(
    logf: NDArray[np.float64], last: NDArray[np.float64], s: YinSettings
) -> NDArray[np.float64]:
    """Cost (frames × from × to) of every step between states (the last is unvoiced)."""
    m, k = logf.shape
    before = np.concatenate([last[None, :], logf[:-1]], axis=0)
    cost = np.empty((m, k + 1, k + 1))
    with np.errstate(invalid="ignore"):
        jump = s.octave_jump_cost * np.abs(before[:, :, None] - logf[:, None, :])
    cost[:, :k, :k] = np.nan_to_num(jump, nan=0.0)
    cost[:, :k, k] = s.voiced_unvoiced_cost
    cost[:, k, :k] = s.voiced_unvoiced_cost
    cost[:, k, k] = 0.0
    return cost


class PitchStream:
    """Streaming pitch track: ``feed`` samples, get the frames decided so far; ``finish``.

    Any chunking of the same samples gives the same frames (the decimation filter, the
    frames and the fixed-lag path depend on the samples only).
    """

    def __init__(self, s: YinSettings, *, t0: float = 0.0) -> None:
        self.s = s
        self.t0 = float(t0)
        self._raw = np.zeros(0)  # input samples not yet decimated (starts at a multiple of D)
        self._low = np.zeros(0)  # decimated samples from frame _frames · hop on
        self._frames = 0  # frames analysed
        k = s.candidates
        self._delta = np.zeros(k + 1)
        self._delta[:k] = -np.inf  # no voiced state before the first frame
        self._last = np.full(k, np.nan)  # log2 f0 of the last frame's candidates
        self._mem = math.nan  # log2 pitch the unvoiced state left voice at, frames since
        self._gap = 0
        self._back: list[NDArray[np.int64]] = []  # back-pointers of undecided frames
        self._cand: list[NDArray[np.float64]] = []  # (f0 ×K, strength ×K, d' ×K, level) rows
        self._decided = 0  # frames decided
        self._held: tuple[float, float, float, float] | None = None  # last decided, not output
        self._prev_f0 = 0.0  # raw pitch and lag-dependent time of the last frame output
        self._prev_t = 0.0

    @property
    def next_time(self) -> float:
        """Nominal time of the next frame still to come out (later frames are later)."""
        return self.t0 + float(self.s.frame_time(np.array(float(self._decided - 1))))

    def feed(self, samples: NDArray[np.float64]) -> PitchTrack:
        """Add input samples (float, full scale 1); the frames now decided."""
        self._decimate(samples)
        self._analyse()
        return self._decide(final=False)

    def finish(self) -> PitchTrack:
        """The frames still undecided, decided from what is known."""
        return self._decide(final=True)

    # -- internals -------------------------------------------------------------------------
    def _decimate(self, samples: NDArray[np.float64]) -> None:
        s = self.s
        if s.factor == 1:
            self._low = np.concatenate([self._low, samples])
            return
        raw = np.concatenate([self._raw, samples])
        taps, d = s.taps, s.factor
        count = 0 if raw.size < taps.size else (raw.size - taps.size) // d + 1
        if not count:
            self._raw = raw
            return
        out = np.zeros(count)
        span = (count - 1) * d + 1
        for j in range(taps.size):  # fixed order: the same sums whatever the chunking
            out += taps[j] * raw[j : j + span : d]
        self._raw = raw[count * d :]
        self._low = np.concatenate([self._low, out])

    def _analyse(self) -> None:
        s = self.s
        n = self._low.size
        count = 0 if n < s.frame else (n - s.frame) // s.hop + 1
        if not count:
            return
        view = np.lib.stride_tricks.sliding_window_view(self._low, s.frame)[:: s.hop][:count]
        for at in range(0, count, _BATCH):
            self._forward(*yin_frames(np.ascontiguousarray(view[at : at + _BATCH]), s))
        self._low = self._low[count * s.hop :]
        self._frames += count

    def _forward(
        self,
        f0: NDArray[np.float64],
        strength: NDArray[np.float64],
        dip: NDArray[np.float64],
        level: NDArray[np.float64],
    ) -> None:
        """Viterbi steps over a batch of frames; keeps back-pointers and candidates."""
        s = self.s
        k = s.candidates
        if f0.shape[1] < k:  # fewer lags than candidates: pad with missing ones
            pad = k - f0.shape[1]
            f0 = np.pad(f0, ((0, 0), (0, pad)), constant_values=np.nan)
            strength = np.pad(strength, ((0, 0), (0, pad)), constant_values=-np.inf)
            dip = np.pad(dip, ((0, 0), (0, pad)), constant_values=1.0)
        logf = np.log2(f0)
        before = np.concatenate([self._last[None, :], logf[:-1]], axis=0)
        cost = _transition_costs(logf, self._last, s)
        gain = np.maximum(0.0, 2.0 - 10.0 ** ((level - s.energy_gate_db) / 20.0))
        value = np.concatenate([strength, (s.voicing_threshold + gain)[:, None]], axis=1)
        delta, mem, gap = self._delta, self._mem, self._gap
        fade = s.memory_fade
        jump = s.octave_jump_cost
        columns = np.arange(k + 1)
        reentry = np.nan_to_num(np.abs(logf), nan=0.0)
        for i in range(f0.shape[0]):
            score = delta[:, None] - cost[i]
            if not math.isnan(mem):  # re-entering voice jumps from the pitch voice left at
                score[k, :k] -= (jump * fade**gap) * np.abs(reentry[i] - mem)
            back = score.argmax(axis=0)
            delta = score[back, columns] + value[i]
            came = int(back[k])
            if came < k:
                mem, gap = float(before[i, came]), 1
            else:
                gap += 1
            self._back.append(back)
        self._delta = delta - delta.max()
        self._mem, self._gap = mem, gap
        self._last = logf[-1]
        self._cand.extend(np.concatenate([f0, value[:, :k], dip, level[:, None]], axis=1))

    def _decide(self, *, final: bool) -> PitchTrack:
        """Frames whose path is settled (all of them when ``final``), with times corrected."""
        total = self._frames
        upto = total if final else max(self._decided, total - self.s.lookahead)
        if upto <= self._decided:
            return self._output([], final)
        state = int(np.argmax(self._delta))
        backs = np.array(self._back).tolist()
        path = [0] * len(backs)
        for j in range(len(backs) - 1, -1, -1):
            path[j] = state
            state = backs[j][state]
        count = upto - self._decided
        k = self.s.candidates
        cand = np.array(self._cand[:count])
        choice = np.array(path[:count], dtype=np.int64)
        best = np.argmax(cand[:, k : 2 * k], axis=1)
        voiced = choice < k
        pick = np.where(voiced, choice, best)
        rows_i = np.arange(count)
        table = np.stack(
            [
                np.where(voiced, cand[rows_i, np.minimum(choice, k - 1)], 0.0),
                cand[rows_i, pick],
                cand[rows_i, 2 * k + pick],
                cand[:, 3 * k],
            ],
            axis=1,
        )
        rows = [tuple(r) for r in table.tolist()]
        del self._back[:count], self._cand[:count]
        self._decided = upto
        return self._output(rows, final)

    def _output(self, rows: list[tuple[float, float, float, float]], final: bool) -> PitchTrack:
        """Rows of decided frames as a track; each frame waits for the next (time correction)."""
        if self._held is not None:
            rows = [self._held, *rows]
        first = self._decided - len(rows)
        if not final:
            self._held = rows.pop() if rows else None
        else:
            self._held = None
        if not rows:
            return PitchTrack.empty()
        table = np.array(rows)
        index = np.arange(first, first + len(rows), dtype=np.float64)
        f0 = table[:, 0]
        following = self._held[0] if self._held is not None else 0.0
        f0 = self._retime(f0, index, following, first)
        return PitchTrack(
            self.t0 + self.s.frame_time(index),
            f0,
            f0 > 0,
            table[:, 2],
            table[:, 3],
            np.where(f0 > 0, f0, np.clip(table[:, 1], self.s.fmin, self.s.fmax)),
        )

    def _retime(
        self,
        f0: NDArray[np.float64],
        index: NDArray[np.float64],
        following: float,
        first: int,
    ) -> NDArray[np.float64]:
        """Voiced pitches moved from their lag-dependent times to the frames' nominal times."""
        s = self.s
        nominal = s.frame_time(index)
        voiced = f0 > 0
        tau = np.where(voiced, s.rate / np.where(voiced, f0, 1.0), 0.0)
        actual = ((index * s.hop + 0.5 * (s.window + tau)) * s.factor + s.delay) / s.sample_rate
        nxt = np.append(f0[1:], following)
        nxt_t = np.append(actual[1:], actual[-1] + s.hop * s.factor / s.sample_rate)
        if following > 0:
            nxt_t[-1] = (index[-1] + 1) * s.hop + 0.5 * (s.window + s.rate / following)
            nxt_t[-1] = (nxt_t[-1] * s.factor + s.delay) / s.sample_rate
        prev = np.insert(f0[:-1], 0, self._prev_f0 if first > 0 else 0.0)
        prev_t = np.insert(actual[:-1], 0, self._prev_t)
        ahead = nominal >= actual
        other, other_t = np.where(ahead, nxt, prev), np.where(ahead, nxt_t, prev_t)
        usable = voiced & (other > 0) & (np.abs(other_t - actual) > 1e-12)
        with np.errstate(divide="ignore", invalid="ignore"):
            w = np.clip((nominal - actual) / (other_t - actual), 0.0, 1.0)
        moved = np.where(usable, f0 + w * (other - f0), f0)
        self._prev_f0, self._prev_t = float(f0[-1]), float(actual[-1])
        return np.where(voiced, np.clip(moved, s.fmin, s.fmax), 0.0)


def yin(samples: NDArray[np.float64], s: YinSettings, *, t0: float = 0.0) -> PitchTrack:
    """The pitch track of a whole signal (the same frames as streaming it in any chunks)."""
    stream = PitchStream(s, t0=t0)
    return PitchTrack.join([stream.feed(np.asarray(samples, dtype=np.float64)), stream.finish()])
