"""Pitch against references: Praat (praat-parselmouth) on espeak-ng speech, known-f0 signals.

The figures required: on TTS speech at 16-48 kHz, gross pitch error <= 5 %, voicing
agreement >= 85 %, per-step ``pitch_variance`` within 0.5-2x of Praat's on >= 90 % of steps,
P band agreement >= 95 %, ``pitch_mean`` within 50 cents on >= 95 %; pitches never outside
[fmin, fmax]; frame times unbiased (<= 5 ms) on glides; at 0 dB SNR a periodic signal is
voiced on >= 50 % of frames and noise alone on <= 2 %.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from empathy_rules.devices import AudioConfig, audio_feature_steps, pitch_track, read_wav

# voice, espeak pitch (0-99), words per minute, text: several voices and languages
UTTERANCES = [
    ("en", 50, 160, "The quick brown fox jumps over the lazy dog near the river bank."),
    ("en+f3", 70, 150, "Would you like to play a little game with me today?"),
    ("de", 40, 140, "Guten Morgen, ich bin ein kleiner Roboter und ich freue mich."),
    ("ja", 70, 170, "わたしはちいさなロボットです。"),
    ("es", 30, 150, "Hola, me llamo Robi y me gusta mucho hablar contigo."),
    ("ru", 45, 160, "Привет, как твои дела сегодня? Мне очень интересно."),
    ("fr", 60, 170, "Bonjour, je suis content de te voir aujourd'hui, mon ami."),
    ("it+m3", 55, 130, "Che bella giornata, andiamo a fare una passeggiata insieme."),
    ("en-us+f2", 80, 180, "Oh really? That is wonderful news, tell me more about it!"),
    ("nl", 35, 140, "Dit is een test van de stem van de robot met een lage toon."),
    ("pt", 65, 160, "Eu gosto muito de conversar com as pessoas na escola."),
    ("hi", 50, 150, "नमस्ते, आप कैसे हैं? मैं एक रोबोट हूँ।"),
]
RATES = (16_000, 22_050, 44_100, 48_000)
P_BANDS = (1.0, 1000.0, 40000.0)  # paper 001's P thresholds (Hz²): none / low / medium / high


def _config() -> AudioConfig:
    from tests.test_devices_touch import _profile

    mic = _profile().microphone
    assert mic is not None
    return mic


def _resample(x: NDArray[np.float64], rate: int, to: int) -> NDArray[np.float64]:
    """Band-limited resampling by the FFT (exact for a periodic extension)."""
    n = round(x.size * to / rate)
    spectrum = np.fft.rfft(x)
    keep = min(spectrum.size, n // 2 + 1)
    out = np.zeros(n // 2 + 1, dtype=complex)
    out[:keep] = spectrum[:keep]
    return np.asarray(np.fft.irfft(out, n) * (n / x.size), dtype=np.float64)


@functools.cache
def _speech(index: int) -> tuple[NDArray[np.float64], int]:
    """espeak-ng's rendering of utterance ``index`` (22,050 Hz), made once per session."""
    exe = shutil.which("espeak-ng")
    if exe is None:
        pytest.skip("espeak-ng is not installed (CI installs it: .ci/os-packages.sh)")
    voice, pitch, speed, text = UTTERANCES[index]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "u.wav"
        subprocess.run(
            [exe, "-v", voice, "-p", str(pitch), "-s", str(speed), "-w", str(out), text],
            check=True,
            capture_output=True,
            timeout=60,
        )
        wav = read_wav(out)
    return wav.samples, round(wav.sample_rate)


def _praat() -> None:
    pytest.importorskip("parselmouth", reason="Praat comes with the test extra (praat-parselmouth)")


def _band(v: float) -> int:
    return sum(v > edge for edge in P_BANDS)


def _compare(x: NDArray[np.float64], rate: int, totals: dict[str, list[float]]) -> None:
    """Add one recording's frame and step comparisons of ours against Praat to ``totals``."""
    cfg = _config()
    praat_cfg = dataclasses.replace(cfg, tracker="praat")
    ours, ref = pitch_track(x, rate, cfg), pitch_track(x, rate, praat_cfg)
    nearest = np.clip(np.searchsorted(ref.times, ours.times), 1, ref.times.size - 1)
    left = np.abs(ref.times[nearest - 1] - ours.times) < np.abs(ref.times[nearest] - ours.times)
    nearest = np.where(left, nearest - 1, nearest)
    inside = (ours.times >= ref.times[0]) & (ours.times <= ref.times[-1])
    theirs = ref.f0[nearest]
    both = inside & ours.voiced & (theirs > 0)
    totals["gross"] += list(np.abs(ours.f0[both] / theirs[both] - 1.0) > 0.2)
    totals["voicing"] += list((ours.voiced == (theirs > 0))[inside])
    totals["range"] += list((ours.f0[ours.voiced] >= cfg.fmin) & (ours.f0[ours.voiced] <= cfg.fmax))
    mine = list(audio_feature_steps(x, rate, cfg))
    steps = list(audio_feature_steps(x, rate, praat_cfg))
    for a, b in zip(mine, steps, strict=True):
        if a["pitch_variance"] is None and b["pitch_variance"] is None:
            continue
        if a["pitch_variance"] is None or b["pitch_variance"] is None:
            for key in ("variance", "band", "mean"):
                totals[key].append(False)
            continue
        va, vb = a["pitch_variance"], b["pitch_variance"]
        totals["variance"].append((va <= 1 and vb <= 1) or 0.5 <= va / max(vb, 1e-12) <= 2.0)
        totals["band"].append(_band(va) == _band(vb))
        totals["mean"].append(abs(1200 * math.log2(a["pitch_mean"] / b["pitch_mean"])) <= 50)


def _check(totals: dict[str, list[float]]) -> None:
    share = {k: float(np.mean(v)) for k, v in totals.items()}
    assert share["gross"] <= 0.05, share
    assert share["voicing"] >= 0.85, share
    assert share["variance"] >= 0.90, share
    assert share["band"] >= 0.95, share
    assert share["mean"] >= 0.95, share
    assert share["range"] == 1.0, share


def _totals() -> dict[str, list[Any]]:
    return {k: [] for k in ("gross", "voicing", "range", "variance", "band", "mean")}


def test_pitch_agrees_with_praat_on_espeak_speech() -> None:
    """Six voices and languages, each at one of the four rates (the rest are marked slow)."""
    _praat()
    totals = _totals()
    for index in range(6):
        x, rate = _speech(index)
        to = RATES[index % len(RATES)]
        _compare(_resample(x, rate, to), to, totals)
    _check(totals)


@pytest.mark.slow
def test_pitch_agrees_with_praat_on_more_voices_and_rates() -> None:
    """The other six voices, each at two rates."""
    _praat()
    totals = _totals()
    for index in range(6, len(UTTERANCES)):
        x, rate = _speech(index)
        for to in (RATES[index % 4], RATES[(index + 2) % 4]):
            _compare(_resample(x, rate, to), to, totals)
    _check(totals)


def _harmonic(f0: NDArray[np.float64], rate: int) -> NDArray[np.float64]:
    phase = 2 * np.pi * np.cumsum(f0) / rate
    return np.asarray(sum((0.6**k) * np.sin((k + 1) * phase) for k in range(5)))


@pytest.mark.parametrize("rate", [16_000, 44_100, 48_000])
def test_frame_times_are_unbiased_on_glides(rate: int) -> None:
    """A two-octave glide in each direction: the time each pitch is stamped at is right."""
    t = np.arange(2 * rate) / rate
    for direction in (1.0, -1.0):
        octaves = direction * (t - 1.0)  # ±1 octave about 200 Hz over two seconds
        f0 = 200.0 * 2**octaves
        track = pitch_track(0.3 * _harmonic(f0, rate), rate, _config())
        ok = track.voiced & (track.times > 0.1) & (track.times < 1.9)
        measured = np.log2(track.f0[ok] / 200.0)
        lag = (direction * (track.times[ok] - 1.0) - measured) / direction  # s (1 octave/s)
        assert abs(float(np.median(lag))) <= 0.005


def test_pitches_never_leave_the_range() -> None:
    """Tones below fmin and above fmax, and octave-rich signals, stay inside [fmin, fmax]."""
    cfg = _config()
    rate = 44_100
    t = np.arange(rate) / rate
    for f in (40.0, 55.0, 520.0, 700.0, 1000.0):
        for x in (np.sin(2 * np.pi * f * t), _harmonic(np.full(t.size, f), rate)):
            track = pitch_track(0.3 * x, rate, cfg)
            voiced = track.f0[track.voiced]
            assert np.all((voiced >= cfg.fmin) & (voiced <= cfg.fmax))


@pytest.mark.parametrize("f0", [90.0, 220.0, 420.0])
def test_voicing_at_0_db_and_none_on_noise_alone(f0: float) -> None:
    rate = 44_100
    rng = np.random.default_rng(int(f0))
    x = _harmonic(np.full(3 * rate, f0), rate)
    noisy = x + rng.standard_normal(x.size) * math.sqrt(float(np.mean(x**2)))  # 0 dB SNR
    track = pitch_track(0.3 * noisy / float(np.abs(noisy).max()), rate, _config())
    assert float(track.voiced.mean()) >= 0.5
    right = track.voiced & (np.abs(1200 * np.log2(np.where(track.voiced, track.f0, 1) / f0)) < 50)
    assert float(right.mean()) >= 0.5
    for level in (0.3, 0.01):
        alone = pitch_track(level * rng.standard_normal(3 * rate), rate, _config())
        assert float(alone.voiced.mean()) <= 0.02


def test_praat_tracker_gives_the_same_keys_and_agrees_on_a_tone() -> None:
    _praat()
    cfg = _config()
    rate = 22_050
    x = 0.3 * _harmonic(np.full(2 * rate, 180.0), rate)
    ours = list(audio_feature_steps(x, rate, cfg))
    theirs = list(audio_feature_steps(x, rate, dataclasses.replace(cfg, tracker="praat")))
    assert len(ours) == len(theirs) == 20
    for a, b in zip(ours, theirs, strict=True):
        assert a.keys() == b.keys()
    assert theirs[-1]["pitch"] == pytest.approx(180.0, rel=0.005)
    assert ours[-1]["pitch_mean"] == pytest.approx(theirs[-1]["pitch_mean"], rel=0.005)
