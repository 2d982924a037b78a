"""Audio features of paper 001 §3.2 per step: pitch, mean/mode/variance of the last second, BPM.

:class:`AudioFeatures` is streaming: feed chunks of any size and it yields a record per
completed step; one chunk or many give the same records. :func:`audio_feature_steps` runs it
over a whole signal.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from empathy_rules.devices._config import AudioConfig
from empathy_rules.devices._praat import PraatStream
from empathy_rules.devices._repairs import counted, not_said
from empathy_rules.devices._validate import (
    MAX_AUDIO_RATE,
    MAX_STEP_RATE,
    MIN_STEP_RATE,
    check_rate,
)
from empathy_rules.devices._yin import PitchStream, PitchTrack, YinSettings
from empathy_rules.errors import InputError

__all__ = [
    "AudioFeatures",
    "AudioStats",
    "as_audio",
    "audio_feature_steps",
    "onset_envelope",
    "onset_strength",
    "pitch_summary",
    "pitch_track",
    "tempo",
]

MAX_AMPLITUDE = 1000.0
"""Float samples beyond this are refused: they are not audio at full scale ±1."""

_INT_SCALE = {1: 128.0, 2: 32768.0, 4: 2147483648.0, 8: 9223372036854775808.0}

_CHECK_BLOCK = 1 << 16
"""Samples checked at a time (bounded temporaries on a long signal)."""

_BATCH = 512
"""Rhythm frames whose spectra are computed at a time (bounded memory, as in YIN)."""

_ONSET_SHARE = 0.1
"""An off-beat holds an onset when its flux reaches this share of the window's highest."""


def as_audio(samples: ArrayLike, what: str = "audio samples") -> NDArray[np.float64]:
    """Mono samples as float64 in [-1, 1]; integer PCM is scaled by its full-scale value.

    Raises InputError for a wrong rank or dtype, for NaN or infinite samples and for
    float samples beyond ±``MAX_AMPLITUDE`` (not audio at full scale 1).
    """
    return _to_float(_checked(samples, what))


def _checked(samples: ArrayLike, what: str) -> NDArray[Any]:
    """``samples`` as a 1-D array of their own dtype, checked as :func:`as_audio` says.

    Float samples are checked block by block: the temporaries stay small however long the
    signal is.
    """
    try:
        raw = np.asarray(samples)
    except (ValueError, TypeError) as exc:
        raise InputError(f"{what} must be a 1-D array of numbers ({exc})") from None
    if raw.ndim != 1:
        raise InputError(f"{what} must be mono, a 1-D array; got shape {raw.shape}")
    if (raw.dtype.kind == "u" and raw.dtype.itemsize == 1) or raw.dtype.kind == "i":
        return raw
    if raw.dtype.kind != "f":
        raise InputError(f"{what} must be float or integer PCM, not dtype {raw.dtype}")
    for at in range(0, raw.size, _CHECK_BLOCK):
        finite = np.isfinite(raw[at : at + _CHECK_BLOCK])
        if not finite.all():
            bad = at + int(np.argmin(finite))
            raise InputError(
                f"{what} contain a non-finite value ({float(raw[bad])}) at sample {bad}"
            )
    peak, where = 0.0, 0
    for at in range(0, raw.size, _CHECK_BLOCK):
        magnitude = np.abs(raw[at : at + _CHECK_BLOCK])
        if float(magnitude.max()) > peak:  # the first sample of the largest, as argmax
            peak, where = float(magnitude.max()), at + int(magnitude.argmax())
    if peak > MAX_AMPLITUDE:
        value = float(raw[where])
        raise InputError(
            f"{what} must be float audio at full scale ±1; sample {where} is {value:g}"
        )
    return raw


def _to_float(raw: NDArray[Any]) -> NDArray[np.float64]:
    """Checked samples (see :func:`_checked`) as float64 at full scale 1."""
    if raw.dtype.kind == "u":
        return (raw.astype(np.float64) - 128.0) / 128.0
    if raw.dtype.kind == "i":
        return raw.astype(np.float64) / _INT_SCALE[raw.dtype.itemsize]
    return raw.astype(np.float64, copy=False)


def _settings(config: AudioConfig, sample_rate: float) -> YinSettings:
    if sample_rate < config.min_sample_rate:
        raise InputError(
            f"audio at {sample_rate:g} Hz is below the profile's minimum of "
            f"{config.min_sample_rate:g} Hz"
        )
    return YinSettings.create(
        sample_rate,
        fmin=config.fmin,
        fmax=config.fmax,
        window=config.window,
        hop=config.hop,
        analysis_rate=config.analysis_rate,
        candidates=config.candidates,
        octave_cost=config.octave_cost,
        octave_jump_cost=config.octave_jump_cost,
        voiced_unvoiced_cost=config.voiced_unvoiced_cost,
        voicing_threshold=config.voicing_threshold,
        energy_gate_db=config.energy_gate_db,
        lookahead=config.lookahead,
        pitch_memory=config.pitch_memory,
    )


def pitch_track(samples: ArrayLike, sample_rate: float, config: AudioConfig) -> PitchTrack:
    """Pitch per frame of a whole signal with the profile's tracker and settings."""
    rate = check_rate(sample_rate, "audio sample rate", MAX_AUDIO_RATE)
    stream = _pitch_stream(config, rate, 0.0)
    return PitchTrack.join([stream.feed(as_audio(samples)), stream.finish()])


def _pitch_stream(config: AudioConfig, sample_rate: float, t0: float) -> PitchStream | PraatStream:
    """The profile's pitch tracker for audio at ``sample_rate``."""
    settings = _settings(config, sample_rate)
    if config.tracker == "praat":
        return PraatStream(config, sample_rate, t0=t0)
    return PitchStream(settings, t0=t0)


def _flux(frames: NDArray[np.float64], window: NDArray[np.float64]) -> NDArray[np.float64]:
    """Magnitude spectra of frames (one row each)."""
    return np.abs(np.fft.rfft(frames * window, axis=1))


def _rises(
    samples: NDArray[np.float64],
    window: NDArray[np.float64],
    hop: int,
    previous: NDArray[np.float64] | None,
    bands: tuple[int, int, float] = (0, 1, 0.0),
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """Onset strength of every complete frame of ``samples`` (frame k at sample k·hop).

    ``bands`` is (accent bins, body bins, body leak). Row 0 is the spectral-flux rise (the
    half-wave rectified rise of log-magnitude spectra); row 1 the rise of the amplitude of
    the lowest accent bins (the kick's and the snare's body, where hi-hats have little
    energy), row 2 that of the whole spectrum, row 3 that of the body bins' amplitude beyond
    ``leak`` times what a flat spectrum at the level of the bins above would put there (a
    drum's body; noise-like and high hi-hats leave none).
    ``previous`` is the last frame's log spectrum and amplitudes (None: the first frame
    rises by 0); it is returned for the next call. Frames are copied and transformed
    ``_BATCH`` at a time, so memory does not grow with the signal.
    """
    size = window.size
    count = 0 if samples.size < size else (samples.size - size) // hop + 1
    view = np.lib.stride_tricks.sliding_window_view(samples, size)[::hop][:count]
    rises: list[NDArray[np.float64]] = []
    for at in range(0, count, _BATCH):
        spectrum = _flux(np.ascontiguousarray(view[at : at + _BATCH]), window)
        width, (accent_bins, body_bins, leak) = spectrum.shape[1], bands
        state = np.empty((spectrum.shape[0], width + 3))
        np.log1p(100.0 * spectrum, out=state[:, :width])
        power = spectrum * spectrum
        low = power[:, :accent_bins].sum(axis=1)
        body = low + power[:, accent_bins:body_bins].sum(axis=1)  # the accent band is in it
        whole = body + power[:, body_bins:].sum(axis=1)
        state[:, width], state[:, width + 1] = np.sqrt(low), np.sqrt(whole)
        flat = (whole - body) * (body_bins / max(1, width - body_bins))
        state[:, width + 2] = np.sqrt(np.maximum(body - leak * flat, 0.0))
        before = state[:1] if previous is None else previous[None, :]
        up = np.maximum(np.diff(state, axis=0, prepend=before), 0.0)
        rises.append(np.vstack([up[:, :width].sum(axis=1)[None, :], up[:, width:].T]))
        previous = state[-1].copy()  # a copy: the batch's spectra are not kept alive
    return (np.concatenate(rises, axis=1) if rises else np.zeros((4, 0))), previous


def _bands(config: AudioConfig, size: int, sample_rate: float) -> tuple[int, int, float]:
    """Spectral bins (of a ``size``-sample frame) at or below ``rhythm_accent_hz`` and below
    ``rhythm_body_hz`` (at least one more, one fewer than all), and ``rhythm_body_leak``."""
    top = size // 2 + 1
    accent = max(1, min(top, math.floor(config.rhythm_accent_hz * size / sample_rate) + 1))
    body = max(1, min(top - 1, math.floor(config.rhythm_body_hz * size / sample_rate) + 1))
    return accent, body, config.rhythm_body_leak


def onset_strength(
    samples: ArrayLike, sample_rate: float, config: AudioConfig
) -> NDArray[np.float64]:
    """Onset strength per hop in four rows: the spectral flux (:func:`onset_envelope`),
    the accent band's rise (of the amplitude below ``rhythm_accent_hz``), the whole
    spectrum's amplitude rise and the body's (below ``rhythm_body_hz``, beyond a flat
    spectrum's share); :func:`tempo` reads them all."""
    rate = check_rate(sample_rate, "audio sample rate", MAX_AUDIO_RATE)
    x = as_audio(samples)
    hop = max(1, round(config.hop * rate))
    size = max(16, round(config.rhythm_frame * rate))
    return _rises(x, np.hanning(size), hop, None, _bands(config, size, rate))[0]


def onset_envelope(
    samples: ArrayLike, sample_rate: float, config: AudioConfig
) -> NDArray[np.float64]:
    """Spectral flux per hop: the half-wave rectified rise of log-magnitude spectra."""
    return np.asarray(onset_strength(samples, sample_rate, config)[0], dtype=np.float64)


def _periodicity(e: NDArray[np.float64], reach: int) -> NDArray[np.float64]:
    """Normalised autocorrelation of ``e`` (mean removed) at lags 0 … ``reach + 1``."""
    e = e - e.mean()
    power = float(np.dot(e, e))
    n = e.size
    nfft = 1 << (2 * n - 1).bit_length()
    spec = np.fft.rfft(e, nfft)
    ac = np.fft.irfft(spec * np.conj(spec), nfft)[: reach + 2]
    return np.asarray(ac / max(power, 1e-300) * n / (n - np.arange(ac.size)))


def _smoothed(e: NDArray[np.float64], frames: float) -> NDArray[np.float64]:
    """``e`` blurred by a Gaussian of ``frames`` standard deviation (none below 0.25): hits
    played a few milliseconds early or late still line up at the beat's lag."""
    if frames < 0.25:
        return e
    half = math.ceil(3 * frames)
    kernel = np.exp(-0.5 * (np.arange(-half, half + 1) / frames) ** 2)
    return np.asarray(np.convolve(e, kernel / kernel.sum(), mode="same"))


def _strongest(
    ac: NDArray[np.float64], prior: NDArray[np.float64], lag_min: int, reach: int
) -> int:
    """The lag of the highest harmonic support (the mean at the lag and at twice it: a
    swung off-beat's or a triplet's lag does not repeat at twice itself) times the prior."""
    support = ac.copy()
    half = (ac.size + 1) // 2
    support[:half] = 0.5 * (ac[:half] + ac[: 2 * half : 2])
    return lag_min + int(np.argmax((support * prior)[lag_min : reach + 1]))


def _peaks(e: NDArray[np.float64], at: NDArray[Any], reach: int = 2) -> NDArray[np.float64]:
    """The highest value of ``e`` within ``reach`` frames of each (fractional) position."""
    idx = np.rint(at).astype(np.int64)[:, None] + np.arange(-reach, reach + 1)[None, :]
    return np.asarray(e[np.clip(idx, 0, e.size - 1)].max(axis=1))


def _off_accented(
    envelope: NDArray[np.float64],
    accent: NDArray[np.float64],
    lag: float,
    config: AudioConfig,
) -> bool:
    """Whether the half-way point of the period ``lag`` holds an accent, not a tatum.

    ``envelope`` holds :func:`onset_strength`'s rows, ``accent`` the compressed accent band.
    The period's phase is where the accent band's onsets fold strongest. The off-beat (half
    a period on) is an accent when the accent band has an onset there (``rhythm_accent_ratio``
    of the on-beat's, or ``rhythm_kick_ratio`` of it with at least ``rhythm_kick_share`` of
    the off-beat's whole-spectrum rise in the band: a kick under a loud snare), or when its
    spectral flux stands out ``rhythm_tatum_ratio`` times above the weaker of the alternate
    on-beats' (a snare over hi-hats; hi-hats alone at equal strength on and off the beat are
    the tatum).
    """
    flux, raw, whole = envelope[0], envelope[1], envelope[2]
    count = int((accent.size - 3) // lag)
    if count < 2:
        return False
    k = np.arange(count)
    starts = np.arange(max(1, math.floor(lag)))
    fold = [float(_peaks(accent, a + k * lag, 1).sum()) for a in starts]
    a0 = float(starts[int(np.argmax(fold))])
    on_a, off_a = _peaks(raw, a0 + k * lag), _peaks(raw, a0 + (k + 0.5) * lag)
    off_accent = float(np.median(off_a))
    if off_accent >= config.rhythm_accent_ratio * np.median(on_a):
        return True
    # a kick under a snare ten times louder: a weaker accent, but its rise lies in the band
    off_whole = float(np.median(_peaks(whole, a0 + (k + 0.5) * lag)))
    if off_accent >= config.rhythm_kick_ratio * np.median(
        on_a
    ) and off_accent >= config.rhythm_kick_share * max(off_whole, 1e-300):
        return True
    if envelope.shape[0] > 3 and _body_off(envelope[3], a0 + k * lag, lag, config):
        return True
    if _contrast_off(raw, a0 + k * lag, lag, config):
        return True
    on_f, off_f = _peaks(flux, a0 + k * lag), _peaks(flux, a0 + (k + 0.5) * lag)
    weaker = min(float(np.median(on_f[::2])), float(np.median(on_f[1::2])))
    off = float(np.median(off_f))
    return off >= config.rhythm_tatum_ratio * weaker and off >= _ONSET_SHARE * float(flux.max())


def _body_off(body: NDArray[np.float64], on: NDArray[Any], lag: float, config: AudioConfig) -> bool:
    """Whether the off-beat holds a drum's body (a snare, however quiet) where the quarter
    positions hold none: its body rise ``rhythm_body_ratio`` times theirs and at least
    ``rhythm_body_min`` of the on-beat's (hi-hats' noise-like or high spectra leave none)."""
    off = float(np.median(_peaks(body, on + 0.5 * lag)))
    quarters = np.concatenate([_peaks(body, on + q * lag) for q in (0.25, 0.75)])
    floor = float(np.median(quarters)) + 1e-3 * float(body.max())
    beat = config.rhythm_body_min * float(np.median(_peaks(body, on)))
    return off > 0 and off >= config.rhythm_body_ratio * floor and off >= beat


def _contrast_off(
    raw: NDArray[np.float64], on: NDArray[Any], lag: float, config: AudioConfig
) -> bool:
    """Whether the off-beat holds a quiet accent that the quarter positions lack: its accent
    band rise at least ``rhythm_off_min`` of the on-beat's and ``rhythm_off_contrast`` times
    the quieter quarter position's (a snare a third of the kick, where the beat's
    subdivisions, hi-hats or a pushed kick on one side, leave the band all but silent)."""
    off = float(np.median(_peaks(raw, on + 0.5 * lag)))
    quarter = min(float(np.median(_peaks(raw, on + q * lag))) for q in (0.25, 0.75))
    floor = quarter + 1e-3 * float(raw.max())
    beat = config.rhythm_off_min * float(np.median(_peaks(raw, on)))
    return off > 0 and off >= config.rhythm_off_contrast * floor and off >= beat


def _accent_beat(
    envelope: NDArray[np.float64],
    prior: NDArray[np.float64],
    lags: tuple[int, int, int],
    config: AudioConfig,
    frame_rate: float,
) -> tuple[int, NDArray[np.float64]] | None:
    """The beat lag the accent band's own pulse gives, with its periodicity, or None when
    that band has no pulse (no low-band onsets: clicks, metronomes, hi-hats alone)."""
    lag_min, lag_max, reach = lags
    accent = envelope[1]
    peak = float(np.percentile(accent, 99.0))
    if peak <= config.rhythm_accent_share * float(np.percentile(envelope[2], 99.0)):
        return None  # the band's rises are leakage of higher sounds (a metronome's clicks)
    # rises above the band's usual level (noise, hi-hats' leakage), compressed
    above = accent - config.rhythm_accent_noise * float(np.percentile(accent, 75.0))
    compressed = np.log1p(np.maximum(above, 0.0) / (config.rhythm_accent_floor * peak))
    ac = _periodicity(_smoothed(compressed, config.rhythm_smooth * frame_rate), reach)
    best = _strongest(ac, prior, lag_min, reach)
    levels = [k * best for k in (1, 2, 4) if k * best <= reach]
    if max(ac[levels]) < config.rhythm_min_confidence:
        return None
    while best // 2 >= max(lag_min, 2) and (
        best > lag_max or _off_accented(envelope, compressed, best + _vertex(ac, best), config)
    ):
        around = np.arange(max(lag_min, best // 2 - 1), best // 2 + 2)
        best = int(around[int(np.argmax(ac[around]))])
    return best, ac


def tempo(
    envelope: NDArray[np.float64], frame_rate: float, config: AudioConfig
) -> tuple[float | None, float]:
    """(BPM or None, confidence in [0, 1]) from an onset envelope by autocorrelation.

    ``envelope`` is the spectral flux alone, or the rows of :func:`onset_strength`. A
    pulse needs onsets: the flux's 99th percentile must be ``rhythm_peak_ratio`` times its
    median or more (a steady or gliding tone's flux only ripples, however periodically, and
    has no tempo: confidence 0). Periodicity is the normalised autocorrelation of the
    log-compressed flux; a lag scores its harmonic support times a log-normal prior around
    ``bpm_prior``; when half the winner is itself periodic (at least ``rhythm_double_ratio``
    of the winner's), the faster level is the beat (alternating accents, as kick and snare,
    are not half the tempo). When the accent band has a pulse of its own, the same search
    on it chooses the beat level instead: hi-hats, however loud, mark the tatum, the kick
    and snare the beat. The confidence is the flux's highest periodicity at the beat, twice
    or four times it (or the accent band's, when that band has onsets of its own); BPM is
    None below ``rhythm_min_confidence`` (``rhythm_band_min_confidence`` when the band's
    blurred periodicity carries it: speech has no tempo); when the accents' beat falls short
    the pulse's own is tried, and then the whole spectrum's amplitude rise (:func:`_pulses`).
    The tempo is taken by octaves into ``rhythm_beat_min`` … ``rhythm_beat_max``.
    """
    flux = envelope if envelope.ndim == 1 else envelope[0]
    lag_min = max(1, math.floor(60.0 * frame_rate / config.bpm_max))
    lag_max = math.ceil(60.0 * frame_rate / config.bpm_min)
    if flux.size < 2 * lag_max + 2:
        return None, 0.0
    reach = max(lag_max, min(2 * lag_max, (flux.size - 2) // 2))  # a slower level may win
    found: tuple[float | None, float] = (None, 0.0)
    for series, whole in _pulses(envelope, config):
        bpm, confidence = _beat(
            envelope, series, whole, frame_rate, (lag_min, lag_max, reach), config
        )
        if bpm is not None:
            return bpm, confidence
        found = (None, max(found[1], confidence))
    return found


def _beat(
    envelope: NDArray[np.float64],
    series: NDArray[np.float64],
    whole: bool,
    frame_rate: float,
    lags: tuple[int, int, int],
    config: AudioConfig,
) -> tuple[float | None, float]:
    """(BPM or None, confidence) of one onset ``series`` (:func:`tempo`'s steps 2-5)."""
    lag_min, lag_max, reach = lags
    ac = _periodicity(series, reach)
    bpm_of = 60.0 * frame_rate / np.maximum(np.arange(ac.size), 1)
    prior = np.exp(-0.5 * (np.log2(bpm_of / config.bpm_prior) / config.bpm_prior_octaves) ** 2)
    strongest = _strongest(ac, prior, lag_min, reach)
    best = _faster_level(ac, strongest, lag_min, lag_max, config.rhythm_double_ratio)
    choices = [(best, ac)]
    if envelope.ndim == 2:
        accented = _accent_beat(envelope, prior, lags, config, frame_rate)
        if accented is not None and _corroborated(envelope, ac, accented, reach, config):
            choices.insert(0, accented)  # the accents' beat, else the pulse's own
    confidence = 0.0
    for best, fine in choices:  # a fallback from the accents is held to the stricter bar
        strict = whole or (len(choices) > 1 and fine is ac)
        bpm, confidence = _judged(envelope, ac, fine, best, strict, reach, config)
        if bpm is not None:
            return _folded(60.0 * frame_rate / bpm, config), confidence
    return None, confidence


def _judged(
    envelope: NDArray[np.float64],
    ac: NDArray[np.float64],
    fine: NDArray[np.float64],
    best: int,
    whole: bool,
    reach: int,
    config: AudioConfig,
) -> tuple[float | None, float]:
    """(the beat's lag in frames, or None below the confidence bar; the confidence)."""
    # how periodic the pulse is: at the beat or at a slower level of it (a bar of
    # alternating kick and snare repeats more exactly than one beat does)
    levels = [k * best for k in (1, 2, 4) if k * best <= reach]
    confidence = float(np.clip(max(ac[levels]), 0.0, 1.0))
    if max(ac[best], fine[best]) < config.rhythm_own_periodicity:
        confidence = 0.0  # only a slower level repeats (a looped clip): no beat
    least = config.rhythm_band_min_confidence if whole else config.rhythm_min_confidence
    if fine is not ac and _band_onsets(envelope, config):  # noise dilutes the flux, not the band
        confidence = max(confidence, float(np.clip(max(fine[levels]), 0.0, 1.0)))
        least = config.rhythm_band_min_confidence  # its blur lifts a syllable's periodicity
    lag = best + _vertex(fine, best)
    return (lag if confidence >= least else None), confidence


def _pulses(
    envelope: NDArray[np.float64], config: AudioConfig
) -> list[tuple[NDArray[np.float64], bool]]:
    """The onset series whose periodicity may be the tempo, each with whether it is the
    whole spectrum's amplitude rise; none when nothing has onsets.

    The flux, compressed as ``log(1 + flux / median)`` (a loud snare does not drown the
    kick), when its peaks stand ``rhythm_peak_ratio`` above its median, or far above the
    floor's spread in noise, or when the accent band has onsets of its own. Otherwise the
    whole spectrum's amplitude rise, when its 99th percentile is ``rhythm_whole_peak_ratio``
    times its 75th (a metronome's clicks in steady noise: the noise's log spectra rise and
    fall in every bin and hide the clicks in the flux, not in the amplitude), tried after
    the flux when that gives no tempo.
    """
    flux = envelope if envelope.ndim == 1 else envelope[0]
    low, floor, peak = np.percentile(flux, [10.0, 50.0, 99.0])
    rise = peak - floor  # in noise: onsets far above the floor's spread, and large
    noisy = rise >= config.rhythm_spread_ratio * (floor - low) and rise >= config.rhythm_min_rise
    e = flux - flux.mean()
    if float(np.dot(e, e)) <= 1e-12 * max(1.0, float(np.abs(flux).max()) ** 2):
        return []
    out: list[tuple[NDArray[np.float64], bool]] = []
    if peak >= config.rhythm_peak_ratio * floor or noisy or _band_onsets(envelope, config):
        out.append((np.log1p(flux / max(float(floor), 1e-9 * float(flux.max()))), False))
    if envelope.ndim == 2:
        whole = envelope[2]
        p75, p99 = np.percentile(whole, [75.0, 99.0])
        if p99 > 0 and p99 >= config.rhythm_whole_peak_ratio * p75:
            above = np.maximum(whole - config.rhythm_accent_noise * p75, 0.0)
            out.append((np.log1p(above / (config.rhythm_accent_floor * p99)), True))
    return out


def _folded(bpm: float, config: AudioConfig) -> float:
    """``bpm`` taken by octaves into ``rhythm_beat_min`` … ``rhythm_beat_max``."""
    while bpm < config.rhythm_beat_min and 2 * bpm <= config.rhythm_beat_max:
        bpm *= 2
    while bpm > config.rhythm_beat_max and 0.5 * bpm >= config.rhythm_beat_min:
        bpm *= 0.5
    return bpm


def _corroborated(
    envelope: NDArray[np.float64],
    ac: NDArray[np.float64],
    accented: tuple[int, NDArray[np.float64]],
    reach: int,
    config: AudioConfig,
) -> bool:
    """Whether the accent band's beat is a pulse of the whole sound: the band has onsets of
    its own, or the flux is periodic at that beat (a chord's or a hum's beating in the band
    has its own period, which the flux does not share)."""
    best = accented[0]
    levels = [k * best for k in (1, 2, 4) if k * best <= reach]
    return _band_onsets(envelope, config) or max(ac[levels]) >= config.rhythm_min_confidence


def _band_onsets(envelope: NDArray[np.float64], config: AudioConfig) -> bool:
    """Whether the accent band has onsets of its own: its 99th-percentile rise at least
    ``rhythm_band_peak_ratio`` times its 75th percentile (white noise over drums hides the
    flux's onsets, not the kick's and snare's amplitude rises; a tone's band barely moves)
    and not mere leakage of higher sounds (``rhythm_accent_share``)."""
    if envelope.ndim != 2:
        return False
    accent = envelope[1]
    p75, p99 = np.percentile(accent, [75.0, 99.0])
    share = config.rhythm_accent_share * float(np.percentile(envelope[2], 99.0))
    return bool(p99 > share and p99 >= config.rhythm_band_peak_ratio * p75)


def _vertex(ac: NDArray[np.float64], best: int) -> float:
    """The parabolic peak's offset from ``best`` (within ±0.5 lag)."""
    y0, y1, y2 = ac[best - 1], ac[best], ac[best + 1]
    curve = y0 - 2 * y1 + y2
    shift = 0.5 * (y0 - y2) / curve if abs(curve) > 1e-12 else 0.0
    return float(np.clip(shift, -0.5, 0.5))


def _faster_level(
    ac: NDArray[np.float64], best: int, lag_min: int, lag_max: int, ratio: float
) -> int:
    """The shortest lag ``best / 2**k`` still holding ``ratio`` of ``ac[best]`` (and within
    ``lag_max``: a level slower than ``bpm_min`` is always halved)."""
    while best // 2 >= max(lag_min, 2):
        around = np.arange(max(lag_min, best // 2 - 1), best // 2 + 2)
        half = int(around[int(np.argmax(ac[around]))])
        if best <= lag_max and ac[half] < ratio * ac[best]:
            break
        best = half
    return best


def pitch_summary(voiced_f0: NDArray[np.float64], config: AudioConfig) -> dict[str, Any]:
    """Mean, band, mode and variance (Hz² and cents²) of the voiced pitches of a window."""
    if voiced_f0.size < max(1, config.min_voiced_frames):
        return {
            "pitch_mean": None,
            "pitch_band": None,
            "pitch_mode": None,
            "pitch_variance": None,
            "pitch_variance_cents": None,
        }
    mean = float(voiced_f0.mean())
    cents = 1200.0 * np.log2(voiced_f0 / 440.0)
    bins = np.floor(cents / config.mode_bin_cents + 0.5).astype(np.int64)
    values, counts = np.unique(bins, return_counts=True)
    modal = values[int(np.argmax(counts))]
    return {
        "pitch_mean": mean,
        "pitch_band": config.band_of(mean),
        "pitch_mode": float(np.median(voiced_f0[bins == modal])),
        "pitch_variance": float(voiced_f0.var()),
        "pitch_variance_cents": float(cents.var()),
    }


def _clipped(stats: AudioStats, count: int) -> str:
    """The warning for ``count`` clipped samples."""
    level = "" if stats.clip_level is None else f" (|x| ≥ {stats.clip_level:g})"
    return (
        f"{count} of {stats.samples} samples ({count / max(1, stats.samples):.1%}) are "
        f"clipped{level}; kept as they are, so pitch and tempo may be off"
    )


@dataclass
class AudioStats:
    """Counts of what the stream repaired or flagged (never silently).

    ``clipped_samples`` counts the samples at or beyond ``clip_level`` (the profile's, set
    by :class:`AudioFeatures`) out of the ``samples`` analysed.
    """

    samples: int = not_said("the base of clipped_samples")
    clipped_samples: int = counted("audio", _clipped)
    silent_steps: int = not_said("a silent step is no repair")
    clip_level: float | None = None


@dataclass(frozen=True)
class _Reads:
    """What one step's record reads: frame times from ``pitch_from`` (its pitch) and from
    ``summary_from`` (its summaries) up to its end, and onset-envelope frames
    ``[envelope_from, envelope_to)`` (absolute indices; those not computed are not read)."""

    pitch_from: float
    summary_from: float
    envelope_from: int
    envelope_to: int


class AudioFeatures:
    """Streaming per-step audio features; ``feed`` chunks, then ``finish``.

    Step ``i`` ends at ``t = t0 + (i + 1) / rate``; its record holds the pitch of the frames
    centred in ``[t − 1/rate, t)`` (median of voiced frames when at least half are voiced)
    and the summaries of the frames centred in ``[t − feature_window, t)``.

    Memory stays bounded on a long stream, whatever the chunk size: a chunk is checked block
    by block, then analysed ``SLICE_SECONDS`` at a time; pitch and rhythm frames are
    transformed in batches; and frames are dropped once no later step reads them.

    ``stats`` receives the counts (a fresh :class:`AudioStats` by default), so a caller can
    supply the record it reports, as :func:`~empathy_rules.devices.feature_steps` does.
    """

    SLICE_SECONDS = 5.0
    """A chunk is analysed in slices of at most this many seconds (bounded memory)."""

    def __init__(
        self,
        config: AudioConfig,
        sample_rate: float,
        *,
        rate: float = 10.0,
        t0: float = 0.0,
        stats: AudioStats | None = None,
    ) -> None:
        self.config = config
        self.sample_rate = check_rate(sample_rate, "audio sample rate", MAX_AUDIO_RATE)
        self.rate = check_rate(rate, "step rate", MAX_STEP_RATE, low=MIN_STEP_RATE)
        self.t0 = float(t0)
        self._pitch = _pitch_stream(config, self.sample_rate, self.t0)
        self._hop = max(1, round(config.hop * self.sample_rate))  # onset-envelope hop
        self._rsize = max(16, round(config.rhythm_frame * self.sample_rate))
        self._rwindow = np.hanning(self._rsize)
        self._bands = _bands(config, self._rsize, self.sample_rate)
        self._buffer = np.zeros(0)  # samples for the onset envelope
        self._buffer_start = 0  # absolute sample index of _buffer[0]
        self._rframes = 0  # rhythm frames computed so far
        self._last_logmag: NDArray[np.float64] | None = None
        self._times = np.zeros(0)
        self._f0 = np.zeros(0)
        self._voiced = np.zeros(0, dtype=bool)
        self._envelope = np.zeros((4, 0))  # onset strength, as onset_strength's rows
        self._steps = 0
        self._ended = False
        self.stats = AudioStats() if stats is None else stats
        self.stats.clip_level = config.clip_level

    @property
    def hop_seconds(self) -> float:
        """Seconds between onset-envelope frames (about the profile's pitch hop)."""
        return self._hop / self.sample_rate

    def feed(self, samples: ArrayLike) -> list[dict[str, Any]]:
        """Add samples; returns the records of every step that became complete."""
        raw = _checked(samples, "audio samples")  # all of it, before any state changes
        records: list[dict[str, Any]] = []
        piece = max(1, round(self.SLICE_SECONDS * self.sample_rate))
        for at in range(0, raw.size, piece):  # a long chunk is taken in slices: bounded memory
            x = _to_float(raw[at : at + piece])
            self.stats.samples += x.size
            self.stats.clipped_samples += int(np.count_nonzero(np.abs(x) >= self.config.clip_level))
            self._buffer = np.concatenate([self._buffer, x])
            self._add_pitch(self._pitch.feed(x))
            self._analyse()
            records += self._emit(final=False)
            self._trim_history()
        return records

    def finish(self) -> list[dict[str, Any]]:
        """Records of the remaining steps that end within the audio fed."""
        self._add_pitch(self._pitch.finish())
        self._ended = True
        return self._emit(final=True)

    # -- internals -------------------------------------------------------------------------
    def _add_pitch(self, track: PitchTrack) -> None:
        """Append decided pitch frames."""
        if track.times.size:
            self._times = np.concatenate([self._times, track.times])
            self._f0 = np.concatenate([self._f0, track.f0])
            self._voiced = np.concatenate([self._voiced, track.voiced])

    def _analyse(self) -> None:
        """Onset-envelope frames of the buffered samples; drop samples no frame needs."""
        hop = self._hop
        end = self._buffer_start + self._buffer.size
        rcount = 0 if end < self._rsize else (end - self._rsize) // hop + 1
        if rcount > self._rframes:
            start = self._rframes * hop - self._buffer_start
            part = self._buffer[start : (rcount - 1) * hop + self._rsize - self._buffer_start]
            rise, self._last_logmag = _rises(
                part, self._rwindow, hop, self._last_logmag, self._bands
            )
            self._envelope = np.concatenate([self._envelope, rise], axis=1)
            self._rframes = rcount
        keep_from = self._rframes * hop
        drop = keep_from - self._buffer_start
        if drop > 0:
            self._buffer = self._buffer[drop:]
            self._buffer_start = keep_from

    def _trim_history(self) -> None:
        """Drop the pitch and envelope frames no step still to come reads.

        Runs after ``_emit``: what is kept is exactly what the next step's record reads (and
        later steps read nothing older), so trimming never changes a record, and a long
        stream holds about ``max(feature_window, rhythm_window)`` seconds of frames.
        """
        reads = self._reads(self.t0 + (self._steps + 1) / self.rate)  # the next step's
        oldest = min(reads.pitch_from, reads.summary_from)
        cut = int(np.searchsorted(self._times, oldest, side="left"))
        if cut > 0:
            self._times, self._f0 = self._times[cut:], self._f0[cut:]
            self._voiced = self._voiced[cut:]
        env_first = self._rframes - self._envelope.shape[1]
        if reads.envelope_from > env_first:
            self._envelope = self._envelope[:, reads.envelope_from - env_first :]

    def _reads(self, t: float) -> _Reads:
        """What the record of the step ending at ``t`` reads (:meth:`_record` and
        :meth:`_trim_history` both take it from here, so they cannot disagree)."""
        envelope_to = min(self._envelope_end(t), self._rframes)
        return _Reads(
            pitch_from=t - 1.0 / self.rate,
            summary_from=t - self.config.feature_window,
            envelope_from=envelope_to - round(self.config.rhythm_window / self.hop_seconds),
            envelope_to=envelope_to,
        )

    def _envelope_end(self, t: float) -> int:
        """Number of onset-envelope frames centred before ``t``."""
        centre = (t - self.t0) * self.sample_rate - 0.5 * self._rsize
        return max(0, math.ceil(centre / self._hop - 1e-9))

    def _emit(self, *, final: bool) -> list[dict[str, Any]]:
        records: list[dict[str, Any]] = []
        audio_end = self.t0 + (self._buffer_start + self._buffer.size) / self.sample_rate
        while True:
            t = self.t0 + (self._steps + 1) / self.rate
            if final:
                if t > audio_end + 1e-9:
                    break
            elif self._pitch.next_time < t or self._rframes < self._envelope_end(t):
                break
            records.append(self._record(t))
            self._steps += 1
        return records

    def _record(self, t: float) -> dict[str, Any]:
        cfg = self.config
        reads = self._reads(t)
        step = (self._times >= reads.pitch_from) & (self._times < t)
        pitch: float | None = None
        if step.any() and self._voiced[step].mean() >= 0.5:
            pitch = float(np.median(self._f0[step & self._voiced]))
        window = (self._times >= reads.summary_from) & (self._times < t) & self._voiced
        record: dict[str, Any] = {"t": round(t, 9), "pitch": pitch}
        record.update(pitch_summary(self._f0[window], cfg))
        wanted = reads.envelope_to - reads.envelope_from
        env_first = self._rframes - self._envelope.shape[1]  # absolute index of column 0
        lo, hi = max(env_first, reads.envelope_from) - env_first, reads.envelope_to - env_first
        bpm, confidence = (None, 0.0)
        if hi - lo >= wanted // 2:
            bpm, confidence = tempo(self._envelope[:, lo:hi], 1.0 / self.hop_seconds, cfg)
        record["bpm"] = bpm
        record["bpm_confidence"] = confidence
        if pitch is None and record["pitch_mean"] is None:
            self.stats.silent_steps += 1
        return record


def audio_feature_steps(
    samples: ArrayLike, sample_rate: float, config: AudioConfig, *, rate: float = 10.0
) -> Iterator[dict[str, Any]]:
    """Per-step audio records of a whole signal (the same as streaming it in any chunks)."""
    extractor = AudioFeatures(config, sample_rate, rate=rate)
    yield from extractor.feed(samples)
    yield from extractor.finish()
