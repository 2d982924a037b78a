"""Device-layer speed and accuracy, each beside a baseline measured in the same run.

Run: ``.venv/bin/python benchmarks/devices.py`` (prints one JSON object; librosa comes from
the ``bench`` extra and is skipped with a note when missing). Targets (issue 6):

* pitch: our YIN's real-time factor (CPU s per audio s) ≤ ``librosa.yin``'s on the same
  10 s signals, raw pitch accuracy within 0.5 points of it, and a fresh process reaching
  its first pitch ≥ 10× sooner than one using librosa;
* video: ≤ 1 ms per 640×480 frame for the face-free features, ≤ 20 ms with face detection;
* touch: ≥ 1,000,000 samples/s over six channels.
"""

from __future__ import annotations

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

import empathy_rules.devices as devices_module
from empathy_rules import load
from empathy_rules.devices import (
    DeviceProfile,
    HaarFaceDetector,
    TouchConfig,
    VideoFeatures,
    detect_touches,
    pitch_track,
)
from empathy_rules.knowledge.resources import bundled
from empathy_rules.testing._touch_sim import simulate_touch_stream

SR = 44_100
SECONDS = 10.0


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


def _cpu(run: Callable[[], Any], repeats: int = 3) -> tuple[float, Any]:
    """Least CPU time (all threads) of ``repeats`` runs, and the last result."""
    best, out = math.inf, None
    for _ in range(repeats):
        start = time.process_time()
        out = run()
        best = min(best, time.process_time() - start)
    return best, out


def _wall(run: Callable[[], Any], repeats: int = 3) -> tuple[float, Any]:
    best, out = math.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        out = run()
        best = min(best, time.perf_counter() - start)
    return best, out


def _signals() -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """10 s harmonic signals at 10 dB SNR with known f0: (samples, f0 per sample)."""
    rng = np.random.default_rng(0)
    t = np.arange(round(SECONDS * SR)) / SR
    tracks = {
        "vibrato": 220.0 * 2 ** (0.5 / 12 * np.sin(2 * np.pi * 5.5 * t)),
        "glide": 100.0 * 2 ** (2.0 * np.abs(((t / 5.0) % 2.0) - 1.0)),
        "steps": np.repeat([110.0, 165.0, 247.0, 330.0, 196.0], t.size // 5 + 1)[: t.size],
    }
    out = {}
    for name, f0 in tracks.items():
        phase = 2 * np.pi * np.cumsum(f0) / SR
        x = sum((0.6**k) * np.sin((k + 1) * phase) for k in range(5))
        x = x + rng.standard_normal(t.size) * math.sqrt(float(np.mean(x**2)) / 10.0)
        out[name] = (0.3 * x / float(np.abs(x).max()), f0)
    return out


def _rpa(
    estimate: NDArray[np.float64], voiced: NDArray[np.bool_], truth: NDArray[np.float64]
) -> float:
    ok = voiced & (estimate > 0)
    cents = 1200 * np.abs(np.log2(np.where(ok, estimate, 1.0) / truth))
    return float(np.mean(ok & (cents < 50)))


def _first_pitch_seconds(code: str, repeats: int = 3) -> float:
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, timeout=600)
        best = min(best, time.perf_counter() - start)
    return best


OURS_FIRST = """
import numpy as np
from empathy_rules.devices import AudioConfig, pitch_track
x = 0.3 * np.sin(2 * np.pi * 200 * np.arange(4410) / 44100)
assert abs(pitch_track(x, 44100, AudioConfig()).f0[0] - 200) < 2
"""
# The same, with the root package's __init__ skipped: what a lazy (PEP 562) root would cost.
OURS_FIRST_LAZY_ROOT = (
    "import sys, types\n"
    "pkg = types.ModuleType('empathy_rules')\n"
    "pkg.__path__ = [{path!r}]\n"
    "sys.modules['empathy_rules'] = pkg\n" + OURS_FIRST
)
LIBROSA_FIRST = """
import numpy as np, librosa
x = 0.3 * np.sin(2 * np.pi * 200 * np.arange(4410) / 44100)
assert abs(librosa.yin(x, fmin=60, fmax=500, sr=44100, frame_length=2048, hop_length=441,
                       center=False)[0] - 200) < 2
"""


def bench_pitch(profile: DeviceProfile) -> dict[str, Any]:
    """RTF and RPA of our YIN beside librosa.yin and librosa.pyin."""
    mic = profile.microphone
    assert mic is not None
    signals = _signals()
    audio_seconds = SECONDS * len(signals)
    hop = round(mic.hop * SR)

    def ours() -> list[float]:
        scores = []
        for x, f0 in signals.values():
            track = pitch_track(x, SR, mic)
            truth = f0[np.clip(np.round(track.times * SR).astype(int), 0, f0.size - 1)]
            scores.append(_rpa(track.f0, track.voiced, truth))
        return scores

    cpu, scores = _cpu(ours)
    result: dict[str, Any] = {
        "ours": {
            "rtf": cpu / audio_seconds,
            "rpa": float(np.mean(scores)),
            "per_signal": dict(zip(signals, scores, strict=True)),
        },
        "first_pitch_s": {
            "ours": _first_pitch_seconds(OURS_FIRST),
            "ours_lazy_root_package": _first_pitch_seconds(
                OURS_FIRST_LAZY_ROOT.format(path=str(Path(devices_module.__file__).parents[1]))
            ),
        },
    }
    try:
        import librosa
    except ImportError:
        result["librosa"] = "not installed: pip install 'empathy-rules[bench]'"
        return result
    frame_length = 2048

    def run_librosa(kind: str) -> list[float]:
        scores = []
        for x, f0 in signals.values():
            if kind == "yin":
                est = librosa.yin(
                    x,
                    fmin=mic.fmin,
                    fmax=mic.fmax,
                    sr=SR,
                    frame_length=frame_length,
                    hop_length=hop,
                    center=False,
                )
                voiced = np.ones(est.size, dtype=bool)
            else:
                est, voiced, _ = librosa.pyin(
                    x,
                    fmin=mic.fmin,
                    fmax=mic.fmax,
                    sr=SR,
                    frame_length=frame_length,
                    hop_length=hop,
                    center=False,
                )
                est = np.nan_to_num(est)
            centres = np.arange(est.size) * hop + frame_length // 2
            truth = f0[np.clip(centres, 0, f0.size - 1)]
            scores.append(_rpa(est, voiced, truth))
        return scores

    run_librosa("yin")  # warm numba caches: we time steady state, not compilation
    yin_cpu, yin_scores = _cpu(lambda: run_librosa("yin"))
    pyin_cpu, pyin_scores = _cpu(lambda: run_librosa("pyin"), repeats=1)
    result["librosa_yin"] = {"rtf": yin_cpu / audio_seconds, "rpa": float(np.mean(yin_scores))}
    result["librosa_pyin"] = {"rtf": pyin_cpu / audio_seconds, "rpa": float(np.mean(pyin_scores))}
    result["first_pitch_s"]["librosa"] = _first_pitch_seconds(LIBROSA_FIRST)
    result["ratios"] = {
        "rtf_librosa_yin_over_ours": yin_cpu / cpu,
        "rtf_librosa_pyin_over_ours": pyin_cpu / cpu,
        "rpa_points_ours_minus_librosa_yin": 100
        * (result["ours"]["rpa"] - result["librosa_yin"]["rpa"]),
        "first_pitch_librosa_over_ours": result["first_pitch_s"]["librosa"]
        / result["first_pitch_s"]["ours"],
        "first_pitch_librosa_over_ours_lazy_root": result["first_pitch_s"]["librosa"]
        / result["first_pitch_s"]["ours_lazy_root_package"],
    }
    result["targets_met"] = {
        "rtf_le_librosa_yin": cpu <= yin_cpu,
        "rpa_within_half_point": result["ratios"]["rpa_points_ours_minus_librosa_yin"] >= -0.5,
        "first_pitch_10x": result["ratios"]["first_pitch_librosa_over_ours"] >= 10,
    }
    return result


def _naive_frame_features(
    frame: NDArray[np.uint8], previous: NDArray[np.float64] | None
) -> NDArray[np.float64]:
    """Baseline: full-resolution float64 luma, difference and mean."""
    g: NDArray[np.float64] = frame.astype(np.float64) @ np.array([0.299, 0.587, 0.114])
    if previous is not None:
        _ = float(np.mean(np.abs(g - previous) > 25))
    _ = float(g.mean())
    return g


def bench_video(profile: DeviceProfile) -> dict[str, Any]:
    """ms per 640×480 frame: face-free features, a naive numpy baseline, face detection."""
    camera = profile.camera
    assert camera is not None
    rng = np.random.default_rng(1)
    base = rng.integers(0, 256, (480, 640, 3), dtype=np.uint8)
    frames = [np.roll(base, 4 * i, axis=1) for i in range(50)]

    def face_free() -> int:
        features = VideoFeatures(camera)
        for frame in frames:
            features.feed(frame)
        return len(frames)

    def naive() -> int:
        previous = None
        for frame in frames:
            previous = _naive_frame_features(frame, previous)
        return len(frames)

    ours_s, n = _wall(face_free)
    naive_s, _ = _wall(naive)
    result: dict[str, Any] = {
        "face_free_ms_per_frame": 1000 * ours_s / n,
        "naive_float64_ms_per_frame": 1000 * naive_s / n,
        "naive_over_ours": naive_s / ours_s,
    }
    try:
        import cv2
        from skimage import data
    except ImportError:
        result["face"] = "needs the vision and test extras (opencv, scikit-image)"
        return result
    photo = np.asarray(cv2.resize(data.astronaut(), (640, 480)), dtype=np.uint8)  # type: ignore[no-untyped-call]
    moving = [np.roll(photo, 3 * i, axis=1) for i in range(20)]
    detector = HaarFaceDetector(camera)

    def with_faces() -> int:
        features = VideoFeatures(camera, detector=detector)
        found = 0
        for frame in moving:
            found += bool(features.feed(frame)["facing"])
        return found

    face_s, found = _wall(with_faces)
    result["with_face_ms_per_frame"] = 1000 * face_s / len(moving)
    result["faces_found"] = f"{found}/{len(moving)}"
    result["face_settings"] = {"scale": camera.face_scale, "min_size": camera.face_min_size}
    result["targets_met"] = {
        "face_free_le_1ms": result["face_free_ms_per_frame"] <= 1.0,
        "with_face_le_20ms": result["with_face_ms_per_frame"] <= 20.0,
    }
    return result


def _python_touch(samples: NDArray[np.float64], cfg: TouchConfig) -> int:
    """Baseline: the same threshold processing as a per-sample Python loop."""
    on, off, d, block = cfg.touch_threshold, cfg.release_threshold, cfg.debounce, cfg.baseline_block
    decay = -1.0 / (cfg.baseline_time_constant * cfg.sample_rate)  # log(1 - alpha)
    events = 0
    for row in samples.tolist():
        base = float(np.median(row[: cfg.baseline_init]))
        total, count = 0.0, 0
        state, run_a, run_b, candidate, peak = False, 0, 0, -1, 0.0
        for t, x in enumerate(row):
            h = x - base
            if h < off:
                total, count = total + x, count + 1
                run_b += 1
            else:
                run_b = 0
            if h > on:
                run_a += 1
                if candidate < 0:
                    candidate = t
            else:
                run_a = 0
            if not state and run_a >= d:
                state, peak = True, h
            elif state:
                peak = max(peak, h)
                if run_b >= d:
                    state, events = False, events + 1
            if not state and run_b >= d:
                candidate = -1
            if (t + 1) % block == 0:
                if count:
                    base += -math.expm1(count * decay) * (total / count - base)
                total, count = 0.0, 0
    return events


def bench_touch(profile: DeviceProfile) -> dict[str, Any]:
    """Samples per second over six channels, beside a Python per-sample loop."""
    touch = profile.touch
    assert touch is not None
    stream = simulate_touch_stream(0, rate=touch.sample_rate, duration=600.0)
    short = stream.samples[:, :30_000]
    ours_s, _ = _wall(lambda: detect_touches(stream.samples, touch))
    py_s, _ = _wall(lambda: _python_touch(short, touch), repeats=1)
    ours_rate = stream.samples.size / ours_s
    py_rate = short.size / py_s
    return {
        "channels": stream.samples.shape[0],
        "samples_per_s": ours_rate,
        "python_loop_samples_per_s": py_rate,
        "ours_over_python_loop": ours_rate / py_rate,
        "targets_met": {"ge_1M_samples_per_s": ours_rate >= 1_000_000},
    }


def main() -> None:
    """Run every benchmark and print one JSON object."""
    profile = _profile()
    report = {
        "machine": {"python": platform.python_version(), "cpu_count": __import__("os").cpu_count()},
        "pitch": bench_pitch(profile),
        "video": bench_video(profile),
        "touch": bench_touch(profile),
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
