"""Device-layer accuracy and speed, each beside a reference measured in the same run.

Run: ``.venv/bin/python benchmarks/devices.py [--quick]`` (prints one JSON object). Peers come
from the ``bench`` extra (praat-parselmouth, librosa); a missing one is a note, not an error.
Every timing is process CPU time, best of N rounds, the two sides interleaved round by round,
with the median of the per-round ratios beside the best-of ratio. Targets:

* pitch vs Praat on espeak-ng speech (several voices and languages, 16-48 kHz): gross error
  ≤ 5 %, voicing agreement ≥ 85 %, per-step variance within 0.5-2x on ≥ 90 % of steps,
  P band agreement ≥ 95 %, ``pitch_mean`` within 50 cents on ≥ 95 %, never outside
  [fmin, fmax]; at 0 dB voicing recall ≥ 50 %, noise alone ≤ 2 %; CPU time ≤ Praat's;
* face motion on a photo moved by known offsets: mean error ≤ 1 px, M ≤ 0.2 on ≥ 90 % of
  true-zero steps, M band right on ≥ 80 %, no spike > 20 px where the face moved < 10 px;
* touch: precision and recall ≥ 0.9 under drift (0.03/s) and ±0.3 steps; live ``feed`` with
  100 ms chunks ≥ 1 M samples/s (≥ 5 M/s and ≤ 15x one numpy threshold pass);
* tempo: none on steady tones and speech; clicks, drums (also a snare 10x the kick, and swung
  hi-hats), metronomes at 60-150 BPM within 4 %; the drum-pattern sweep (kits, hi-hats
  straight, swung, sixteenths and open, hat and snare levels, noise) counted by class, on its
  tuning half and its held-out half (with played-sounding takes that are never tuned on),
  librosa's ``beat_track`` on the same windows as the reference, a grid of the plain kit, and
  96 metronomes with accented downbeats over other sounds (``testing.metronome``).

The script uses only the public API of ``empathy_rules.devices`` so that it also runs against
an older checkout (``PYTHONPATH=old/src``) for before → after figures.
"""

from __future__ import annotations

import functools
import importlib.util
import json
import math
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from empathy_rules import load
from empathy_rules.devices import (
    AudioConfig,
    DeviceProfile,
    HaarFaceDetector,
    TouchConfig,
    TouchTracker,
    VideoFeatures,
    audio_feature_steps,
    detect_touches,
    pitch_track,
    read_wav,
)
from empathy_rules.knowledge.resources import bundled
from empathy_rules.testing import SimulatedTouchStream, drum_kit, simulate_touch_stream

QUICK = "--quick" in sys.argv
ROUNDS = 3 if QUICK else 7
RATES = (16_000, 22_050, 44_100, 48_000)
UTTERANCES = [
    ("en", 50, 160, "The quick brown fox jumps over the lazy dog near the river bank."),
    ("en+f3", 70, 150, "Would you like to play a little game with me today?"),
    ("de", 40, 140, "Guten Morgen, ich bin ein kleiner Roboter und ich freue mich."),
    ("fr", 60, 170, "Bonjour, je suis content de te voir aujourd'hui, mon ami."),
    ("ja", 70, 170, "わたしはちいさなロボットです。"),
    ("es", 30, 150, "Hola, me llamo Robi y me gusta mucho hablar contigo."),
    ("it+m3", 55, 130, "Che bella giornata, andiamo a fare una passeggiata insieme."),
    ("ru", 45, 160, "Привет, как твои дела сегодня? Мне очень интересно."),
    ("en-us+f2", 80, 180, "Oh really? That is wonderful news, tell me more about it!"),
    ("nl", 35, 140, "Dit is een test van de stem van de robot met een lage toon."),
    ("pt", 65, 160, "Eu gosto muito de conversar com as pessoas na escola."),
    ("hi", 50, 150, "नमस्ते, आप कैसे हैं? मैं एक रोबोट हूँ।"),
]
P_BANDS = (1.0, 1000.0, 40000.0)
M_BANDS = (0.2, 1.5, 3.5, 10.0)


def _profile() -> DeviceProfile:
    """The bundled device profile, compiled from the core concepts and the devices folder."""
    default = bundled("rules/default")
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "rules"
        root.mkdir()
        shutil.copy(default / "concepts.yaml", root / "concepts.yaml")
        shutil.copytree(default / "devices", root / "devices")
        profile: DeviceProfile = load(root).section("device-profiles")["default"]
    return profile


def _side_by_side(
    ours: Callable[[], Any], theirs: Callable[[], Any], rounds: int = ROUNDS
) -> dict[str, float]:
    """CPU seconds of both, interleaved; best of ``rounds`` each and the median round ratio."""
    ours(), theirs()  # warm-up on both sides
    a: list[float] = []
    b: list[float] = []
    for _ in range(rounds):
        start = time.process_time()
        ours()
        a.append(time.process_time() - start)
        start = time.process_time()
        theirs()
        b.append(time.process_time() - start)
    ratios = sorted(x / y for x, y in zip(a, b, strict=True))
    return {
        "ours_s": min(a),
        "theirs_s": min(b),
        "ours_over_theirs_best": min(a) / min(b),
        "ours_over_theirs_median": ratios[len(ratios) // 2],
    }


# -- pitch -------------------------------------------------------------------------------------
def _resample(x: NDArray[np.float64], rate: int, to: int) -> NDArray[np.float64]:
    n = round(x.size * to / rate)
    spectrum = np.fft.rfft(x)
    keep = min(spectrum.size, n // 2 + 1)
    out = np.zeros(n // 2 + 1, dtype=complex)
    out[:keep] = spectrum[:keep]
    return np.asarray(np.fft.irfft(out, n) * (n / x.size), dtype=np.float64)


@functools.cache
def _speech() -> list[tuple[str, NDArray[np.float64], int]] | str:
    exe = shutil.which("espeak-ng")
    if exe is None:
        return "espeak-ng is not installed"
    out: list[tuple[str, NDArray[np.float64], int]] = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, (voice, pitch, speed, text) in enumerate(UTTERANCES):
            path = Path(tmp) / f"u{i}.wav"
            args = [exe, "-v", voice, "-p", str(pitch), "-s", str(speed), "-w", str(path), text]
            subprocess.run(args, check=True, capture_output=True, timeout=60)
            wav = read_wav(path)
            for to in RATES:
                name = f"{voice}@{to}"
                out.append((name, _resample(wav.samples, round(wav.sample_rate), to), to))
    return out


def _praat_track(pm: Any, x: NDArray[np.float64], rate: int, mic: AudioConfig) -> Any:
    return pm.Sound(x, rate).to_pitch_ac(
        time_step=mic.hop, pitch_floor=mic.fmin, pitch_ceiling=mic.fmax
    )


def _steps(times: NDArray[np.float64], f0: NDArray[np.float64], end: float) -> list[Any]:
    """(mean, variance) of the voiced frames centred in each 1 s window ending every 0.1 s."""
    out: list[Any] = []
    for t in np.arange(0.1, end + 1e-9, 0.1):
        v = f0[(times >= t - 1.0) & (times < t) & (f0 > 0)]
        out.append(None if v.size < 3 else (float(v.mean()), float(v.var())))
    return out


def _band(v: float, edges: tuple[float, ...]) -> int:
    return sum(v > e for e in edges)


def _agreement(
    ours_t: NDArray[np.float64],
    ours_f: NDArray[np.float64],
    ref_t: NDArray[np.float64],
    ref_f: NDArray[np.float64],
    end: float,
    mic: AudioConfig,
) -> dict[str, list[bool]]:
    """Frame and step comparisons of one recording (pooled by the caller)."""
    idx = np.clip(np.searchsorted(ref_t, ours_t), 1, ref_t.size - 1)
    idx = np.where(np.abs(ref_t[idx - 1] - ours_t) < np.abs(ref_t[idx] - ours_t), idx - 1, idx)
    inside = (ours_t >= ref_t[0]) & (ours_t <= ref_t[-1])
    theirs = ref_f[idx]
    voiced = ours_f > 0
    both = inside & voiced & (theirs > 0)
    out: dict[str, list[bool]] = {
        "gross": list(np.abs(ours_f[both] / theirs[both] - 1) > 0.2),
        "voicing": list((voiced == (theirs > 0))[inside]),
        "in_range": list((ours_f[voiced] >= mic.fmin) & (ours_f[voiced] <= mic.fmax)),
        "variance": [],
        "band": [],
        "mean": [],
    }
    for a, b in zip(_steps(ours_t, ours_f, end), _steps(ref_t, ref_f, end), strict=True):
        if a is None and b is None:
            continue
        if a is None or b is None:
            for key in ("variance", "band", "mean"):
                out[key].append(False)
            continue
        out["variance"].append((a[1] <= 1 and b[1] <= 1) or 0.5 <= a[1] / max(b[1], 1e-12) <= 2)
        out["band"].append(_band(a[1], P_BANDS) == _band(b[1], P_BANDS))
        out["mean"].append(abs(1200 * math.log2(a[0] / b[0])) <= 50)
    return out


def _harmonic(f0: NDArray[np.float64], rate: int) -> NDArray[np.float64]:
    phase = 2 * np.pi * np.cumsum(f0) / rate
    return np.asarray(sum((0.6**k) * np.sin((k + 1) * phase) for k in range(5)))


def _noise_figures(mic: AudioConfig, pm: Any) -> dict[str, Any]:
    """Voicing at 0 dB SNR on harmonic tones and on noise alone, ours beside Praat."""
    rate = 44_100
    rng = np.random.default_rng(5)
    rows: dict[str, Any] = {}
    for f0 in (90.0, 220.0, 420.0):
        x = _harmonic(np.full(3 * rate, f0), rate)
        y = x + rng.standard_normal(x.size) * math.sqrt(float(np.mean(x**2)))
        y = 0.3 * y / float(np.abs(y).max())
        row = {"ours_voiced": float(pitch_track(y, rate, mic).voiced.mean())}
        if pm is not None:
            row["praat_voiced"] = float(
                (_praat_track(pm, y, rate, mic).selected_array["frequency"] > 0).mean()
            )
        rows[f"0dB_{f0:g}Hz"] = row
    alone = 0.3 * rng.standard_normal(3 * rate)
    rows["noise_alone"] = {"ours_voiced": float(pitch_track(alone, rate, mic).voiced.mean())}
    if pm is not None:
        rows["noise_alone"]["praat_voiced"] = float(
            (_praat_track(pm, alone, rate, mic).selected_array["frequency"] > 0).mean()
        )
    return rows


def _time_bias(mic: AudioConfig) -> dict[str, float]:
    """Median stamp error (ms) of our frames on ±1 octave/s glides at three rates."""
    out = {}
    for rate in (16_000, 44_100, 48_000):
        t = np.arange(2 * rate) / rate
        errors = []
        for direction in (1.0, -1.0):
            f0 = 200.0 * 2 ** (direction * (t - 1.0))
            track = pitch_track(0.3 * _harmonic(f0, rate), rate, mic)
            ok = track.voiced & (track.times > 0.1) & (track.times < 1.9)
            measured = np.log2(track.f0[ok] / 200.0)
            errors.append(
                float(np.median((direction * (track.times[ok] - 1) - measured) / direction))
            )
        out[str(rate)] = 1000 * max(errors, key=abs)
    return out


def bench_pitch(profile: DeviceProfile) -> dict[str, Any]:
    """Our pitch beside Praat's on espeak-ng speech: agreement figures and CPU time."""
    mic = profile.microphone
    assert mic is not None
    try:
        import parselmouth as pm
    except ImportError:
        pm = None
    result: dict[str, Any] = {"frame_time_bias_ms": _time_bias(mic)}
    result["noise"] = _noise_figures(mic, pm)
    speech = _speech()
    if pm is None or isinstance(speech, str):
        result["praat"] = "needs praat-parselmouth (bench extra) and espeak-ng"
        return result
    pooled: dict[str, list[bool]] = {}
    per_rate: dict[int, list[NDArray[np.float64]]] = {r: [] for r in RATES}
    for _, x, rate in speech:
        track = pitch_track(x, rate, mic)
        ref = _praat_track(pm, x, rate, mic)
        got = _agreement(
            track.times, track.f0, ref.xs(), ref.selected_array["frequency"], x.size / rate, mic
        )
        for key, values in got.items():
            pooled.setdefault(key, []).extend(values)
        per_rate[rate].append(x)
    share = {k: float(np.mean(v)) for k, v in pooled.items()}
    result["vs_praat"] = {**share, "steps": len(pooled["band"]), "recordings": len(speech)}
    result["targets_met"] = {
        "gross_le_5pct": share["gross"] <= 0.05,
        "voicing_ge_85pct": share["voicing"] >= 0.85,
        "variance_ratio_ge_90pct": share["variance"] >= 0.90,
        "band_ge_95pct": share["band"] >= 0.95,
        "mean_ge_95pct": share["mean"] >= 0.95,
        "never_outside_range": share["in_range"] == 1.0,
    }
    speed = {}
    for rate, parts in per_rate.items():
        x = np.concatenate(parts)
        timing = _side_by_side(
            functools.partial(pitch_track, x, rate, mic),
            functools.partial(_praat_track, pm, x, rate, mic),
        )
        timing["audio_s"] = x.size / rate
        timing["ours_rtf"] = timing["ours_s"] / timing["audio_s"]
        speed[str(rate)] = timing
    result["cpu_vs_praat"] = speed
    result["targets_met"]["cpu_le_praat_every_rate"] = all(
        v["ours_over_theirs_best"] <= 1.0 for v in speed.values()
    )
    return result


# -- tempo -------------------------------------------------------------------------------------
def _tempo_signals(rate: int) -> dict[str, tuple[NDArray[np.float64], float | None]]:
    """Steady tones and speech (no tempo), clicks, drums and metronomes (known BPM)."""
    rng = np.random.default_rng(11)
    seconds = 9.0
    n = round(seconds * rate)
    t = np.arange(n) / rate
    out: dict[str, tuple[NDArray[np.float64], float | None]] = {}
    for f in (130.0, 150.0, 220.0):
        out[f"tone_{f:g}Hz"] = (0.3 * _harmonic(np.full(n, f), rate), None)
    vib = 220 * 2 ** (0.5 / 12 * np.sin(2 * np.pi * 5.5 * t))
    out["vibrato_tone"] = (0.3 * _harmonic(vib, rate), None)
    for bpm in (60.0, 75.0, 90.0, 110.0, 128.0, 150.0):
        beat = 60.0 / bpm
        clicks = np.zeros(n)
        drums = np.zeros(n)
        metro = np.zeros(n)
        for k, at in enumerate(np.arange(0.05, seconds, beat)):
            i = int(at * rate)
            m = min(300, n - i)
            clicks[i : i + m] += rng.standard_normal(m) * np.exp(-np.arange(m) / 60)
            d = min(int(0.15 * rate), n - i)
            tt = np.arange(d) / rate
            kick = np.sin(2 * np.pi * (50 + 100 * np.exp(-tt * 30)) * tt) * np.exp(-tt * 20)
            hat = rng.standard_normal(d) * np.exp(-tt * 80) * 0.3
            drums[i : i + d] += kick if k % 2 == 0 else hat + 0.5 * kick
            b = min(int(0.03 * rate), n - i)
            pitch = 1500.0 if k % 4 == 0 else 1000.0
            metro[i : i + b] += np.sin(2 * np.pi * pitch * np.arange(b) / rate) * np.hanning(b)
        for name, x in (("clicks", clicks), ("drums", drums), ("metronome", metro)):
            out[f"{name}_{bpm:g}"] = (0.4 * x / float(np.abs(x).max()), bpm)
        out[f"kit_loud_snare_{bpm:g}"] = (
            drum_kit(bpm, 10.0, None, rate=rate, seconds=seconds),
            bpm,
        )
        out[f"kit_swung_hats_{bpm:g}"] = (drum_kit(bpm, 1.0, 0.33, rate=rate, seconds=seconds), bpm)
    return out


def bench_tempo(profile: DeviceProfile, speech: Any) -> dict[str, Any]:
    mic = profile.microphone
    assert mic is not None
    rate = 44_100
    rows: dict[str, Any] = {}
    signals = _tempo_signals(rate)
    if not isinstance(speech, str):
        chosen = [(name, x) for name, x, r in speech if r == rate][:4]
        for name, x in chosen:
            signals[f"speech_{name}"] = (np.tile(x, 4), None)
    ok_none, ok_bpm = [], []
    for name, (x, bpm) in signals.items():
        records = list(audio_feature_steps(x, rate, mic))
        last = [rec["bpm"] for rec in records[60:]]  # once the 6 s window is full
        found = [b for b in last if b is not None]
        if bpm is None:
            share = len(found) / max(1, len(last))
            rows[name] = {"steps_with_tempo": share}
            ok_none.append(share == 0)
        else:
            err = float(np.median([abs(b / bpm - 1) for b in found])) if found else 1.0
            rows[name] = {"median_error": err, "steps_with_tempo": len(found) / max(1, len(last))}
            ok_bpm.append(err <= 0.04 and len(found) == len(last))
    rows["targets_met"] = {
        "no_tempo_on_tones_and_speech": all(ok_none),
        "bpm_within_4pct": all(ok_bpm),
        "bpm_cases_met": f"{sum(ok_bpm)}/{len(ok_bpm)}",
    }
    return rows


def _sweep_tempi(mic: Any, x: NDArray[np.float64], rate: int) -> list[float | None]:
    """Our tempo of the 6 s windows ending at 6.2 … 8.6 s."""
    from empathy_rules import devices

    strength = getattr(devices, "onset_strength", None)  # an older checkout has only the flux
    env = strength(x, rate, mic) if strength else devices.onset_envelope(x, rate, mic)
    hop = max(1, round(mic.hop * rate)) / rate
    size = round(mic.rhythm_window / hop)
    ends = [round(e / hop) for e in np.arange(6.2, 9.0, 0.4)]
    return [devices.tempo(env[..., e - size : e], 1.0 / hop, mic)[0] for e in ends]


def _librosa_tempi(x: NDArray[np.float64], rate: int) -> list[float | None]:
    """librosa's ``beat.beat_track`` tempo of the same windows (the reference figure)."""
    import librosa

    got: list[float | None] = []
    for end in np.arange(6.2, 9.0, 0.4):
        window = x[round((end - 6.0) * rate) : round(end * rate)]
        bpm = float(np.atleast_1d(librosa.beat.beat_track(y=window, sr=rate)[0])[0])
        got.append(bpm if bpm > 0 else None)
    return got


def _sweep_verdict(got: list[float | None], bpm: float) -> str:
    """'right', or how the tempo of windows ending at 6.2 … 8.6 s is wrong: none / half /
    double / other (every window must be within 4 %)."""
    if all(b is not None and abs(b / bpm - 1) <= 0.04 for b in got):
        return "right"
    found = [b for b in got if b is not None]
    if len(found) < len(got):
        return "none"
    worst = max(found, key=lambda b: abs(math.log(b / bpm)))
    return {0.5: "half", 2.0: "double"}.get(round(worst / bpm * 2) / 2, "other")


def _tally(rows: list[tuple[dict[str, str], str]]) -> dict[str, Any]:
    """Wrong / all per value of every key, and the wrong ones by kind of error."""
    out: dict[str, Any] = {"wrong": 0, "cases": len(rows), "errors": {}}
    for keys, verdict in rows:
        out["wrong"] += verdict != "right"
        if verdict != "right":
            out["errors"][verdict] = out["errors"].get(verdict, 0) + 1
        for key, value in keys.items():
            cell = out.setdefault(f"by_{key}", {}).setdefault(value, [0, 0])
            cell[0] += verdict != "right"
            cell[1] += 1
    for key in [k for k in out if k.startswith("by_")]:
        out[key] = {v: f"{w}/{n}" for v, (w, n) in out[key].items()}
    return out


def bench_tempo_sweep(profile: DeviceProfile) -> dict[str, Any]:
    """The drum-pattern sweep (``testing.drum_patterns``: tuned on "tune", reported on "held",
    whose played-sounding takes are never tuned on) and a grid of the plain kit's straight and
    swung hi-hats, counted by class; librosa's ``beat_track`` on the same windows of the
    sweep's two parts is the reference (when librosa is installed: the ``bench`` extra)."""
    from empathy_rules import testing

    mic = profile.microphone
    assert mic is not None
    rate = 22_050
    out: dict[str, Any] = {}
    patterns: Callable[[str], Any] | None = getattr(testing, "drum_patterns", None)
    librosa = importlib.util.find_spec("librosa") is not None
    for part in ("tune", "held") if patterns is not None else ():
        rows, reference = [], []
        for p in patterns(part):  # type: ignore[misc]
            o = p.options
            keys = {"class": p.kind, "kit": o["kit"], "noise_db": str(o["noise_db"])}
            keys |= {"hats": f"{o['hats']:g}", "snare": f"{o['snare']:g}"}
            keys["set"] = "take" if getattr(p, "take", False) else "kit"
            x = p.signal(rate)
            rows.append((keys, _sweep_verdict(_sweep_tempi(mic, x, rate), p.bpm)))
            if librosa:
                reference.append((keys, _sweep_verdict(_librosa_tempi(x, rate), p.bpm)))
        out[part] = _tally(rows)
        if librosa:
            out[f"{part}_librosa_beat_track"] = _tally(reference)
    out["plain_kit_grid"] = _tally(_plain_grid(mic, rate))
    if hasattr(testing, "metronome"):
        out["metronomes"] = _tally(_metronomes(mic, testing))
    return out


def _metronomes(mic: Any, testing: Any) -> list[tuple[dict[str, str], str]]:
    """96 drawn metronomes (``testing.metronome``): 60-150 BPM, meter 1-4, every click
    sound, accents 1-3x, alone or over each bed, at 16 / 22.05 / 44.1 kHz."""
    rng = np.random.default_rng(777)
    rows = []
    for _ in range(96):
        bpm = float(np.round(rng.uniform(60, 150), 1))
        meter, sound = int(rng.choice([1, 2, 3, 4])), str(rng.choice(testing.CLICKS))
        accent = float(rng.uniform(1, 3))
        bed = [None, None, *testing.BEDS][int(rng.integers(len(testing.BEDS) + 2))]
        seed, rate = int(rng.integers(1 << 30)), int(rng.choice([16_000, 22_050, 44_100]))
        x = testing.metronome(
            bpm, meter=meter, sound=sound, accent=accent, bed=bed, seed=seed, rate=rate
        )
        keys = {"class": sound, "bed": str(bed), "meter": str(meter)}
        rows.append((keys, _sweep_verdict(_sweep_tempi(mic, x, rate), bpm)))
    return rows


def _plain_grid(mic: Any, rate: int) -> list[tuple[dict[str, str], str]]:
    """The plain kit at 60-150 BPM by 10, snare 0.1-10, no / straight / swung hi-hats."""
    grid = []
    for bpm in range(60, 151, 10):
        for snare in (0.1, 0.3, 1.0, 3.0, 10.0):
            for swing, hats in [(None, 1.0)] + [
                (w, h) for w in (0.0, 0.1, 0.2, 1 / 3) for h in (1, 4)
            ]:
                kind = "no hats" if swing is None else "straight" if swing == 0 else "swung"
                keys = {"class": f"{kind} hats x{hats:g}" if swing is not None else kind}
                keys["bpm"] = "60-70" if bpm <= 70 else "80-120" if bpm <= 120 else "130-150"
                x = drum_kit(
                    float(bpm), snare, swing, rate=rate, **({"hats": hats} if hats != 1 else {})
                )
                grid.append((keys, _sweep_verdict(_sweep_tempi(mic, x, rate), float(bpm))))
    return grid


# -- video -------------------------------------------------------------------------------------
_FACE = (224.5, 113.5)


def _face_frames(offsets: NDArray[np.float64], scales: NDArray[np.float64], noise: float) -> Any:
    import cv2
    from skimage import data

    photo = data.astronaut()  # type: ignore[no-untyped-call]
    rng = np.random.default_rng(0)
    frames = []
    for (dx, dy), s in zip(offsets, scales, strict=True):
        m = np.array([[s, 0, 320 + dx - s * _FACE[0]], [0, s, 200 + dy - s * _FACE[1]]])
        frame = cv2.warpAffine(photo, m, (640, 480), flags=cv2.INTER_LINEAR)
        if noise:
            grain = rng.standard_normal(frame.shape, dtype=np.float32) * np.float32(noise)
            frame = np.clip(frame + grain, 0, 255)
        frames.append(np.asarray(frame, dtype=np.uint8))
    return frames


def _face_scenarios(n: int = 40) -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]]:
    z, one, i = np.zeros(n), np.ones(n), np.arange(n, dtype=np.float64)
    return {
        "still": (np.stack([z, z], 1), one),
        "constant_4px": (np.stack([4.0 * i - 80, z], 1), one),
        "drift_0.5px": (np.stack([0.5 * i, 0.25 * i], 1), one),
        "jitter_3px": (np.random.default_rng(3).uniform(-3, 3, (n, 2)), one),
        "zoom_25pct": (np.stack([z, z], 1), np.linspace(1.0, 1.25, n)),
    }


def bench_video(profile: DeviceProfile) -> dict[str, Any]:
    """Face-motion accuracy on a photo moved by known offsets, and ms per frame."""
    camera = profile.camera
    assert camera is not None
    try:
        import cv2  # noqa: F401
        from skimage import data  # noqa: F401
    except ImportError:
        return {"face": "needs the vision and test extras (opencv, scikit-image)"}
    detector = HaarFaceDetector(camera)
    pooled: dict[str, list[float]] = {"error": [], "still_m_ok": [], "band_ok": []}
    spikes, frames_fed, seconds = 0, 0, 0.0
    rows: dict[str, Any] = {}
    for noise in (0.0, 8.0):
        for name, (offsets, scales) in _face_scenarios().items():
            frames = _face_frames(offsets, scales, noise)
            features = VideoFeatures(camera, detector=detector)
            start = time.perf_counter()
            records = [features.feed(f) for f in frames]
            seconds += time.perf_counter() - start
            frames_fed += len(frames)
            speed = np.hypot(*np.diff(offsets, axis=0).T)
            errs, bands = [], []
            for k, rec in enumerate(records[1:], 1):
                if rec["face_motion"] is not None:
                    errs.append(abs(rec["face_motion"] - speed[k - 1]))
                    spikes += rec["face_motion"] > 20 and speed[k - 1] < 10
                if k >= camera.motion_window:
                    truth = float(np.var(speed[k - camera.motion_window : k]))
                    m = rec["face_motion_variance"]
                    bands.append(m is not None and _band(m, M_BANDS) == _band(truth, M_BANDS))
                    if truth < 1e-12:
                        pooled["still_m_ok"].append(m is not None and m <= 0.2)
            pooled["error"] += errs
            pooled["band_ok"] += bands
            rows[f"{name}_noise{noise:g}"] = {
                "mean_error_px": float(np.mean(errs)) if errs else None,
                "band_right": float(np.mean(bands)),
            }
    share = {k: float(np.mean(v)) for k, v in pooled.items()}
    return {
        "mean_error_px": share["error"],
        "still_steps_with_m_le_0.2": share["still_m_ok"],
        "m_band_right": share["band_ok"],
        "spikes_over_20px": int(spikes),
        "with_face_ms_per_frame": 1000 * seconds / frames_fed,
        "scenarios": rows,
        "targets_met": {
            "error_le_1px": share["error"] <= 1.0,
            "still_m_ge_90pct": share["still_m_ok"] >= 0.9,
            "band_ge_80pct": share["band_ok"] >= 0.8,
            "no_spikes": spikes == 0,
        },
    }


# -- touch -------------------------------------------------------------------------------------
def _precision_recall(stream: SimulatedTouchStream, events: Any, cfg: TouchConfig) -> Any:
    rows = {s: i for i, s in enumerate(cfg.sensor_ids)}
    used: set[int] = set()
    for e in events:
        k = rows[e.sensor]
        match = [
            i
            for i, t in enumerate(stream.truth)
            if t.sensor == k and i not in used and t.start - 1 <= e.onset * stream.rate < t.stop
        ]
        if match:
            used.add(match[0])
    return len(used) / max(1, len(events)), len(used) / max(1, len(stream.truth))


def bench_touch(profile: DeviceProfile) -> dict[str, Any]:
    """Precision/recall under drift and steps; live feed speed beside a numpy threshold pass."""
    touch = profile.touch
    assert touch is not None
    out: dict[str, Any] = {}
    for name in ("clean", "drift_0.03", "step_+0.3", "step_-0.3"):
        scores = []
        for seed in range(3):
            stream = simulate_touch_stream(seed, rate=touch.sample_rate, duration=300.0)
            x = stream.samples.copy()
            n = x.shape[1]
            if name == "drift_0.03":
                x += 0.03 * np.arange(n) / touch.sample_rate
            elif name.startswith("step"):
                x[:, n // 3 :] += 0.3 if "+" in name else -0.3
            scores.append(_precision_recall(stream, detect_touches(x, touch), touch))
        out[name] = {"precision": min(p for p, _ in scores), "recall": min(r for _, r in scores)}
    hold = np.zeros((len(touch.sensors), 6000))
    hold[2, 1000:5000] = 0.6
    held = detect_touches(hold, touch)
    out["hold_40s_events"] = len(held)
    stream = simulate_touch_stream(0, rate=touch.sample_rate, duration=600.0)
    size = round(0.1 * touch.sample_rate)
    chunks = [
        np.ascontiguousarray(stream.samples[:, i : i + size])
        for i in range(0, stream.samples.shape[1], size)
    ]

    def live() -> None:
        tracker = TouchTracker(touch)
        for c in chunks:
            tracker.feed(c)

    def threshold() -> None:
        for c in chunks:
            _ = c > touch.touch_threshold

    timing = _side_by_side(live, threshold, rounds=max(3, ROUNDS // 2))
    whole = _side_by_side(lambda: detect_touches(stream.samples, touch), threshold, rounds=3)
    out["live_feed_samples_per_s"] = stream.samples.size / timing["ours_s"]
    out["live_over_threshold_pass"] = timing["ours_over_theirs_best"]
    out["whole_file_samples_per_s"] = stream.samples.size / whole["ours_s"]
    out["targets_met"] = {
        "pr_ge_0.9_everywhere": all(
            min(v["precision"], v["recall"]) >= 0.9
            for k, v in out.items()
            if isinstance(v, dict) and "precision" in v
        ),
        "hold_is_one_touch": len(held) == 1,
        "live_ge_1M": out["live_feed_samples_per_s"] >= 1e6,
        "live_ge_5M": out["live_feed_samples_per_s"] >= 5e6,
        "live_le_15x_threshold": timing["ours_over_theirs_best"] <= 15,
    }
    return out


def main() -> None:
    """Run every benchmark and print one JSON object."""
    profile = _profile()
    report: dict[str, Any] = {
        "machine": {"python": platform.python_version(), "cpu_count": __import__("os").cpu_count()},
    }
    report["pitch"] = bench_pitch(profile)
    report["tempo"] = bench_tempo(profile, _speech())
    report["tempo_sweep"] = bench_tempo_sweep(profile)
    report["video"] = bench_video(profile)
    report["touch"] = bench_touch(profile)
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
