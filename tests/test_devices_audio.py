"""Audio: our YIN on signals with known f0, speech from espeak-ng, tempo, streaming, bad input."""

from __future__ import annotations

import dataclasses
import functools
import math
import shutil
import subprocess
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from empathy_rules.devices import (
    AudioConfig,
    AudioFeatures,
    audio_feature_steps,
    onset_envelope,
    pitch_summary,
    pitch_track,
    read_wav,
)
from empathy_rules.errors import InputError
from empathy_rules.testing import drum_kit

SR = 44_100


def _config() -> AudioConfig:
    from tests.test_devices_touch import _profile

    mic = _profile().microphone
    assert mic is not None
    return mic


def _harmonic(f0: NDArray[np.float64], sr: int = SR) -> NDArray[np.float64]:
    phase = 2 * np.pi * np.cumsum(f0) / sr
    return sum((0.6**k) * np.sin((k + 1) * phase) for k in range(5))  # type: ignore[return-value]


def _signals(seconds: float = 3.0) -> dict[str, NDArray[np.float64]]:
    t = np.arange(round(seconds * SR)) / SR
    return {
        "vibrato": 220.0 * 2 ** (0.5 / 12 * np.sin(2 * np.pi * 5.5 * t)),
        "glide": 100.0 * 2 ** (1.5 * t / seconds),
        "steady-low": np.full(t.size, 90.0),
        "steady-high": np.full(t.size, 420.0),
    }


def _noisy(f0: NDArray[np.float64], snr_db: float, seed: int) -> NDArray[np.float64]:
    x = _harmonic(f0)
    rng = np.random.default_rng(seed)
    x = x + rng.standard_normal(x.size) * math.sqrt(float(np.mean(x**2)) / 10 ** (snr_db / 10))
    return 0.3 * x / float(np.abs(x).max())


@pytest.mark.parametrize("name", sorted(_signals()))
def test_raw_pitch_accuracy_at_10_db(name: str) -> None:
    f0 = _signals()[name]
    track = pitch_track(_noisy(f0, 10.0, 1), SR, _config())
    truth = f0[np.clip(np.round(track.times * SR).astype(int), 0, f0.size - 1)]
    cents = 1200 * np.abs(np.log2(np.where(track.voiced, track.f0, 1.0) / truth))
    assert float(np.mean(track.voiced & (cents < 50))) >= 0.99


@pytest.mark.parametrize("name", sorted(_signals()))
def test_gross_pitch_error_at_0_db(name: str) -> None:
    """GPE on every (truly voiced) frame's pitch before the voicing decision, at 0 dB SNR."""
    f0 = _signals()[name]
    track = pitch_track(_noisy(f0, 0.0, 2), SR, _config())
    truth = f0[np.clip(np.round(track.times * SR).astype(int), 0, f0.size - 1)]
    gross = np.abs(track.candidate / truth - 1.0) > 0.2
    assert float(gross.mean()) <= 0.05


def test_noise_and_silence_are_unvoiced() -> None:
    rng = np.random.default_rng(0)
    for x in (0.2 * rng.standard_normal(SR * 2), np.zeros(SR * 2)):
        track = pitch_track(x, SR, _config())
        assert track.voiced.mean() < 0.02
        assert all(p is None for p in track.pitches()[5:])


def test_pitch_record_keys_and_units() -> None:
    t = np.arange(SR * 2) / SR
    records = list(audio_feature_steps(0.3 * np.sin(2 * np.pi * 220 * t), SR, _config()))
    assert len(records) == 20 and records[-1]["t"] == pytest.approx(2.0)
    last = records[-1]
    assert set(last) >= {
        "t",
        "pitch",
        "pitch_mean",
        "pitch_band",
        "pitch_mode",
        "pitch_variance",
        "bpm",
    }
    assert last["pitch"] == pytest.approx(220, rel=1e-3)
    assert last["pitch_band"] == "medium" and last["bpm"] is None
    assert last["pitch_variance"] == pytest.approx(0.0, abs=1e-3)


def test_pitch_summary_variance_in_hz_squared_and_cents() -> None:
    cfg = _config()
    f = np.array([100.0, 200.0] * 5)
    summary = pitch_summary(f, cfg)
    assert summary["pitch_variance"] == pytest.approx(2500.0)  # Hz²: the paper's 1…40000
    assert summary["pitch_variance_cents"] == pytest.approx(600.0**2)  # an octave apart: ±600 ¢
    assert summary["pitch_mean"] == 150.0 and summary["pitch_band"] == "medium"
    assert pitch_summary(f[:2], cfg)["pitch_mean"] is None  # fewer than min_voiced_frames


@pytest.mark.parametrize("low", [0.0, 149.9, 150.0, 299.9, 300.0, 2000.0])
def test_bands_from_yaml(low: float) -> None:
    cfg = _config()
    expected = "low" if low < 150 else "medium" if low < 300 else "high"
    assert cfg.band_of(low) == expected


def _clicks(bpm: float, seconds: float = 9.0, seed: int = 0, sr: int = SR) -> NDArray[np.float64]:
    rng = np.random.default_rng(seed)
    x = np.zeros(round(sr * seconds))
    for at in np.arange(0.05, seconds, 60.0 / bpm):
        i = int(at * sr)
        x[i : i + 300] += rng.standard_normal(300) * np.exp(-np.arange(300) / 60)
    return np.asarray(0.4 * x / np.abs(x).max(), dtype=np.float64)


@pytest.mark.parametrize("bpm", [80.0, 120.0, 150.0])
def test_tempo_of_a_click_track(bpm: float) -> None:
    records = list(audio_feature_steps(_clicks(bpm), SR, _config()))
    assert records[-1]["bpm"] == pytest.approx(bpm, abs=1.5)
    assert records[-1]["bpm_confidence"] >= 0.5
    assert records[5]["bpm"] is None  # not enough envelope yet


@settings(max_examples=8, deadline=None)
@given(st.lists(st.integers(300, 30_000), min_size=1, max_size=12))
def test_streaming_in_any_chunks_equals_whole(sizes: list[int]) -> None:
    cfg = _config()
    x = _clicks(120.0, seconds=7.0) + 0.2 * _harmonic(np.full(round(SR * 7.0), 180.0))
    whole = list(audio_feature_steps(x, SR, cfg))
    stream = AudioFeatures(cfg, SR)
    pieces: list[dict[str, object]] = []
    at, i = 0, 0
    while at < x.size:
        pieces += stream.feed(x[at : at + sizes[i % len(sizes)]])
        at, i = at + sizes[i % len(sizes)], i + 1
    pieces += stream.finish()
    assert len(pieces) == len(whole) == 70
    for a, b in zip(whole, pieces, strict=True):
        assert a.keys() == b.keys()
        for key in a:
            if isinstance(a[key], float):
                assert b[key] == pytest.approx(a[key], rel=1e-9, abs=1e-9), key
            else:
                assert a[key] == b[key], key


def _assert_same_records(expected: list[dict[str, object]], got: list[dict[str, object]]) -> None:
    assert len(got) == len(expected)
    for a, b in zip(expected, got, strict=True):
        assert a.keys() == b.keys()
        for key in a:
            if isinstance(a[key], float):
                assert b[key] == pytest.approx(a[key], rel=1e-9, abs=1e-9), (a["t"], key)
            else:
                assert a[key] == b[key], (a["t"], key)


LONG_SR, LONG_SECONDS = 8_000, 40.0


@functools.cache
def _long_signal(seconds: float = LONG_SECONDS) -> NDArray[np.float64]:
    """A 180 Hz voice over a 120 BPM click track, by default 40 s: longer than the history
    kept."""
    n = round(LONG_SR * seconds)
    clicks = _clicks(120.0, seconds=seconds, sr=LONG_SR)
    return clicks + 0.2 * _harmonic(np.full(n, 180.0), sr=LONG_SR)


def _stream(x: NDArray[np.float64], sizes: list[int], sr: int) -> tuple[list[Any], int]:
    """Records of ``x`` fed in chunks of ``sizes`` (cycled), and the most frames ever held.

    The frames held are read after every analysis, inside ``feed`` and before it trims the
    history: the peak, not what is left when ``feed`` returns.
    """
    stream = AudioFeatures(_config(), sr)
    records: list[Any] = []
    held = 0
    analyse = stream._analyse

    def watched() -> None:
        nonlocal held
        analyse()
        # internal state, read to show memory stays bounded on a long stream
        held = max(held, stream._times.size, stream._envelope.shape[-1])

    stream._analyse = watched  # type: ignore[method-assign]
    at, i = 0, 0
    while at < x.size:
        records += stream.feed(x[at : at + sizes[i % len(sizes)]])
        at, i = at + sizes[i % len(sizes)], i + 1
    return records + stream.finish(), held


@functools.cache
def _long_reference() -> tuple[list[Any], int]:
    return _stream(_long_signal(), [LONG_SR // 10], LONG_SR)


def test_a_long_stream_in_tenth_second_chunks_is_right_and_bounded() -> None:
    cfg = _config()
    records, held = _long_reference()
    assert len(records) == 400
    assert all(r["pitch"] == pytest.approx(180.0, rel=1e-3) for r in records)
    assert all(r["pitch_mean"] == pytest.approx(180.0, rel=1e-3) for r in records[10:])
    assert records[-1]["bpm"] == pytest.approx(120.0, abs=1.5)
    hop = cfg.hop
    assert held <= (max(cfg.feature_window, cfg.rhythm_window) + 1.0) / hop


@pytest.mark.parametrize(
    "sizes",
    [
        "whole",  # audio_feature_steps: one call with the whole signal
        [round(LONG_SR * LONG_SECONDS)],  # one 40 s chunk
        [round(LONG_SR * 13.0) + 1],  # 13 s chunks, each past the history kept
        [37, 5_000, 123_457, 1, 250_001],
    ],
    ids=["audio_feature_steps", "one-chunk", "13s-chunks", "ragged"],
)
def test_a_long_stream_in_any_chunks_equals_tenth_second_chunks(sizes: str | list[int]) -> None:
    """A signal longer than the history kept gives the same records whatever the chunking."""
    x = _long_signal()
    if sizes == "whole":
        got = list(audio_feature_steps(x, LONG_SR, _config()))
    else:
        assert isinstance(sizes, list)
        got, held = _stream(x, sizes, LONG_SR)
        cfg = _config()
        # the history kept, one slice of at most 5 s and a second: however large a chunk
        bound = max(cfg.feature_window, cfg.rhythm_window) + 5.0 + 1.0
        assert held <= bound / cfg.hop
    _assert_same_records(_long_reference()[0], got)


def _peak_bytes(run: Callable[[], object]) -> int:
    """Bytes allocated (numpy's included) at the peak of ``run()``, beyond those before it."""
    tracing = tracemalloc.is_tracing()
    if not tracing:
        tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        run()
        return tracemalloc.get_traced_memory()[1] - before
    finally:
        if not tracing:
            tracemalloc.stop()


def _feed_peak(seconds: float) -> int:
    """Peak bytes of one ``feed`` of ``seconds`` of audio at once (after a first second)."""
    x = _long_signal(60.0)[: round(seconds * LONG_SR)]
    stream = AudioFeatures(_config(), LONG_SR)
    stream.feed(x[:LONG_SR])
    rest = x[LONG_SR:]
    return _peak_bytes(lambda: stream.feed(rest))


def test_memory_of_one_feed_does_not_grow_with_the_chunk() -> None:
    """60 s fed at once take about the memory 15 s take: far less than 45 s more of samples.

    Measured during ``feed`` (tracemalloc's peak), so it fails when a chunk is analysed
    whole — its samples held at once, its frames' spectra computed in one piece.
    """
    grown = _feed_peak(60.0) - _feed_peak(15.0)
    samples_bytes = 45.0 * LONG_SR * 8  # float64 samples of the 45 s more
    assert grown < samples_bytes / 4


def test_the_onset_envelope_of_a_long_signal_takes_bounded_memory() -> None:
    """The spectra of a minute's rhythm frames are never held at once: far from it."""
    cfg = _config()
    x = _long_signal(60.0)
    size, hop = max(16, round(cfg.rhythm_frame * LONG_SR)), round(cfg.hop * LONG_SR)
    whole_copy = ((x.size - size) // hop + 1) * size * 8  # bytes of every frame copied at once
    envelope: list[NDArray[np.float64]] = []
    peak = _peak_bytes(lambda: envelope.append(onset_envelope(x, LONG_SR, cfg)))
    assert peak < whole_copy / 2
    assert envelope[0].size == (x.size - size) // hop + 1


@pytest.mark.parametrize(
    ("samples", "message"),
    [
        (np.array([0.0, np.nan, 0.0]), "non-finite"),
        (np.array([0.0, np.inf]), "non-finite"),
        (np.zeros((100, 2)), "mono"),
        (np.array(["a", "b"]), "float or integer"),
        (np.zeros(10, dtype=complex), "float or integer"),
    ],
)
def test_bad_samples(samples: NDArray[np.float64], message: str) -> None:
    with pytest.raises(InputError, match=message):
        list(audio_feature_steps(samples, SR, _config()))


@pytest.mark.parametrize(("rate", "message"), [(0, "positive"), (-5, "positive"), (4000, "below")])
def test_bad_sample_rates(rate: float, message: str) -> None:
    with pytest.raises(InputError, match=message):
        AudioFeatures(_config(), rate)


def test_clipped_audio_is_counted_and_features_stay_finite() -> None:
    t = np.arange(SR) / SR
    x = np.clip(3.0 * np.sin(2 * np.pi * 150 * t), -1.0, 1.0)
    stream = AudioFeatures(_config(), SR)
    records = stream.feed(x) + stream.finish()
    assert stream.stats.clipped_samples > SR // 4
    assert records[-1]["pitch"] == pytest.approx(150, rel=0.01)
    for record in records:
        assert all(not (isinstance(v, float) and not math.isfinite(v)) for v in record.values())


def test_int16_input_is_scaled() -> None:
    t = np.arange(SR) / SR
    pcm = (10_000 * np.sin(2 * np.pi * 200 * t)).astype(np.int16)
    assert list(audio_feature_steps(pcm, SR, _config()))[-1]["pitch"] == pytest.approx(
        200, rel=0.01
    )


def test_other_sample_rates_are_analysed_at_their_rate() -> None:
    cfg = _config()
    for sr in (16_000, 22_050, 48_000):
        t = np.arange(sr) / sr
        last = list(audio_feature_steps(0.3 * np.sin(2 * np.pi * 240 * t), sr, cfg))[-1]
        assert last["pitch"] == pytest.approx(240, rel=0.01)


def _espeak(tmp_path: Path, *args: str) -> Path:
    exe = shutil.which("espeak-ng")
    if exe is None:
        pytest.skip("espeak-ng is not installed (.ci/os-packages.sh installs it where apt works)")
    out = tmp_path / f"speech{len(args)}.wav"
    text = "Hello. I have a headache. Please stroke my head. Thank you, how nice of you."
    subprocess.run([exe, *args, "-w", str(out), text], check=True, capture_output=True, timeout=60)
    return out


def test_espeak_speech_has_pitch_in_the_voice_range(tmp_path: Path) -> None:
    cfg = _config()
    wav = read_wav(_espeak(tmp_path))
    records = list(audio_feature_steps(wav.samples, wav.sample_rate, cfg))
    pitches = np.array([r["pitch"] for r in records if r["pitch"] is not None])
    assert len(pitches) >= 0.4 * len(records)
    # espeak-ng's default English voice speaks at about 80..130 Hz
    assert 70 <= float(np.median(pitches)) <= 140
    assert float(np.percentile(pitches, 95)) < 200
    assert sum(r["bpm"] is None for r in records) >= 0.9 * len(records)  # speech has no tempo
    variances = [r["pitch_variance"] for r in records if r["pitch_variance"] is not None]
    assert variances and all(v >= 0 for v in variances)
    # a higher-pitched voice (espeak's -p 90) moves the median up
    high = read_wav(_espeak(tmp_path, "-p", "90"))
    high_pitch = [
        r["pitch"] for r in audio_feature_steps(high.samples, high.sample_rate, cfg) if r["pitch"]
    ]
    assert float(np.median(high_pitch)) > 1.15 * float(np.median(pitches))


def test_config_defaults_match_the_bundled_yaml() -> None:
    """The dataclass defaults are only fallbacks: the bundled YAML states the same numbers."""
    assert dataclasses.replace(_config()) == AudioConfig()


@settings(max_examples=25, deadline=None)
@given(st.floats(66.0, 450.0), st.floats(0.05, 0.9), st.sampled_from([16_000, 22_050, 44_100]))
def test_any_steady_tone_in_range_is_found_within_10_cents(
    f0: float, level: float, sr: int
) -> None:
    t = np.arange(sr // 2) / sr
    track = pitch_track(level * np.sin(2 * np.pi * f0 * t), sr, _config())
    assert track.voiced.all()
    assert np.all(np.abs(1200 * np.log2(track.f0 / f0)) < 10)


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.floats(-2.0, 2.0, allow_nan=False), min_size=0, max_size=200),
    st.integers(0, 3),
    st.sampled_from([8_000, 44_100]),
)
def test_any_finite_audio_gives_finite_features(values: list[float], repeat: int, sr: int) -> None:
    """Whatever finite samples arrive, no record carries NaN or infinity."""
    x = np.tile(np.array(values, dtype=np.float64), 40 * (repeat + 1)) if values else np.zeros(0)
    for record in audio_feature_steps(x, sr, _config()):
        for key, value in record.items():
            assert not (isinstance(value, float) and not math.isfinite(value)), key


def test_audio_far_beyond_full_scale_is_refused() -> None:
    with pytest.raises(InputError, match="full scale"):
        list(audio_feature_steps(np.full(1000, 1e200), SR, _config()))


def test_a_bad_sample_deep_in_a_long_chunk_is_named_and_changes_nothing() -> None:
    """The whole chunk is checked, block by block, before any of it is analysed."""
    stream = AudioFeatures(_config(), LONG_SR)
    x = _long_signal(60.0).copy()
    x[100_000] = 2000.0  # too loud, but the NaN after it is said first
    x[300_000] = np.nan
    with pytest.raises(
        InputError, match=r"^audio samples contain a non-finite value \(nan\) at sample 300000$"
    ):
        stream.feed(x)
    x[300_000], x[200_000] = 0.0, -2500.0
    with pytest.raises(InputError, match=r"; sample 200000 is -2500$"):
        stream.feed(x)
    assert stream.stats.samples == 0
    assert len(stream.feed(x[:LONG_SR]) + stream.finish()) == 10


def _beats(kind: str, bpm: float, seconds: float = 9.0, sr: int = SR) -> NDArray[np.float64]:
    """Drums (kick on even beats, a snare-like burst on odd ones) or a metronome (blips)."""
    rng = np.random.default_rng(4)
    n = round(sr * seconds)
    x = np.zeros(n)
    for k, at in enumerate(np.arange(0.05, seconds, 60.0 / bpm)):
        i = int(at * sr)
        d = min(int(0.15 * sr), n - i)
        t = np.arange(d) / sr
        if kind == "drums":
            kick = np.sin(2 * np.pi * (50 + 100 * np.exp(-t * 30)) * t) * np.exp(-t * 20)
            snare = rng.standard_normal(d) * np.exp(-t * 40) * 0.5
            x[i : i + d] += kick if k % 2 == 0 else snare + 0.3 * kick
        else:
            b = min(int(0.03 * sr), n - i)
            pitch = 1500.0 if k % 4 == 0 else 1000.0
            x[i : i + b] += np.sin(2 * np.pi * pitch * np.arange(b) / sr) * np.hanning(b)
    return np.asarray(0.4 * x / np.abs(x).max(), dtype=np.float64)


@pytest.mark.parametrize(
    ("kind", "bpm"), [("metronome", 60.0), ("metronome", 110.0), ("metronome", 150.0)]
)
def test_tempo_of_metronomes_within_4_percent(kind: str, bpm: float) -> None:
    records = list(audio_feature_steps(_beats(kind, bpm), SR, _config()))
    found = [r["bpm"] for r in records[60:]]  # once the rhythm window is full
    assert all(b is not None and abs(b / bpm - 1) <= 0.04 for b in found), found


@pytest.mark.parametrize(
    ("bpm", "snare", "swing"),
    [(bpm, snare, None) for bpm in (60.0, 75.0, 90.0, 120.0, 150.0) for snare in (0.3, 1, 3, 10)]
    + [(bpm, snare, 0.33) for bpm in (75.0, 110.0, 140.0) for snare in (0.3, 3)],
)
def test_tempo_of_drum_patterns_within_4_percent(
    bpm: float, snare: float, swing: float | None
) -> None:
    """Kick and snare at any balance (a loud snare used to read half the tempo), with or
    without swung hi-hats: the beat, on every step once the rhythm window is full."""
    records = list(audio_feature_steps(drum_kit(bpm, snare, swing), 22_050, _config()))
    found = [r["bpm"] for r in records[60:]]
    assert all(b is not None and abs(b / bpm - 1) <= 0.04 for b in found), found


@pytest.mark.parametrize("f0", [130.0, 150.0, 220.0])
def test_steady_and_vibrato_tones_have_no_tempo(f0: float) -> None:
    """Steady harmonic tones read 120 BPM at confidence ≈ 1 (their flux ripples)."""
    t = np.arange(9 * SR) / SR
    for track in (np.full(t.size, f0), f0 * 2 ** (0.5 / 12 * np.sin(2 * np.pi * 5.5 * t))):
        records = list(audio_feature_steps(0.3 * _harmonic(track), SR, _config()))
        assert all(r["bpm"] is None for r in records)
