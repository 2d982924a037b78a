"""Streams and clocks: step alignment, counted repairs, recorded_feature_steps and the CLI."""

from __future__ import annotations

import dataclasses
import json
import math
import re
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from empathy_rules.devices import (
    AUDIO_FEATURES,
    VISUAL_FEATURES,
    ArrayAudioSource,
    AudioStats,
    DeviceProfile,
    FrameSource,
    RepairedAudioSource,
    StreamStats,
    TouchRecording,
    TouchReplaySource,
    TouchTracker,
    detect_touches,
    drive,
    feature_steps,
    recorded_feature_steps,
    write_wav,
)
from empathy_rules.errors import InputError
from empathy_rules.testing import simulate_touch_stream
from tests.wav_support import riff

SR = 16_000
RunCli = Callable[..., tuple[int, str, str]]


def _profile() -> DeviceProfile:
    from tests.test_devices_touch import _profile as load

    return load()


def _tone(seconds: float, f: float = 200.0) -> NDArray[np.float64]:
    return 0.3 * np.sin(2 * np.pi * f * np.arange(round(seconds * SR)) / SR)


class Chunks:
    """An audio source double yielding scripted (t, samples) chunks."""

    sample_rate = float(SR)

    def __init__(self, chunks: list[tuple[float, NDArray[np.float64]]]) -> None:
        self._chunks = chunks

    def chunks(self) -> Iterator[tuple[float, NDArray[np.float64]]]:
        yield from self._chunks


class Frames:
    """A video source double yielding scripted (t, frame) pairs."""

    fps = 10.0

    def __init__(self, times: list[float]) -> None:
        self.times = times

    def frames(self) -> Iterator[tuple[float, NDArray[np.uint8]]]:
        for i, t in enumerate(self.times):
            yield t, np.full((48, 64), 10 * i, dtype=np.uint8)


def _finite(record: Mapping[str, Any]) -> bool:
    return not any(isinstance(v, float) and not math.isfinite(v) for v in record.values())


def test_recorded_steps_have_every_key_and_no_nan(tmp_path: Path) -> None:
    write_wav(tmp_path / "a.wav", _tone(2.0), SR)
    frames = np.random.default_rng(0).integers(0, 255, (20, 48, 64, 3), dtype=np.uint8)
    np.save(tmp_path / "v.npy", frames)
    steps = list(recorded_feature_steps(tmp_path / "a.wav", tmp_path / "v.npy", profile=_profile()))
    assert len(steps) == 20
    assert [s["t"] for s in steps[:3]] == pytest.approx([0.1, 0.2, 0.3])
    for step in steps:
        assert set(step) >= {"t", *AUDIO_FEATURES, *VISUAL_FEATURES}
        assert _finite(step)
    assert steps[-1]["pitch"] == pytest.approx(200, rel=0.01)
    assert steps[-1]["screen_motion"] > 0.5  # random frames: most pixels change


def test_audio_only_steps_have_none_visual_features(tmp_path: Path) -> None:
    write_wav(tmp_path / "a.wav", _tone(1.0), SR)
    steps = list(recorded_feature_steps(audio=tmp_path / "a.wav", profile=_profile()))
    assert len(steps) == 10 and all(s["facing"] is None for s in steps)
    with pytest.raises(InputError, match="at least one"):
        list(recorded_feature_steps(profile=_profile()))


def test_audio_gap_overlap_and_late_chunks_are_counted() -> None:
    x = _tone(1.0)
    chunks = [
        (0.0, x[:4000]),
        (0.5, x[8000:12000]),
        (0.7, x[11200:14000]),
        (0.1, x[1600:3200]),
        (0.875, x[14000:]),
    ]
    stats = StreamStats()
    steps = list(feature_steps(_profile(), audio=Chunks(chunks), stats=stats))
    assert stats.audio_gap_samples == 4000  # 0.25..0.5 s filled with zeros
    assert stats.audio_overlap_samples == 800
    assert stats.late_chunks == 1
    assert len(steps) == 10 and stats.steps == 10
    assert steps[3].features["pitch"] is None  # the silent gap is not voiced
    assert steps[-1].features["pitch"] == pytest.approx(200, rel=0.01)


def test_frames_skipped_missing_and_out_of_order_are_counted() -> None:
    times = [0.0, 0.05, 0.1, 0.09, 0.35, 0.45]
    stats = StreamStats()
    steps = list(feature_steps(_profile(), video=Frames(times), stats=stats))
    assert stats.skipped_frames == 1  # 0.0 replaced by 0.05 within the first step
    assert stats.out_of_order_frames == 1  # 0.09 after 0.1
    assert stats.missing_frames == 1  # step 0.2..0.3 had no frame
    assert len(steps) == 5  # the last frame (0.45) still makes its step
    assert steps[1].features["brightness"] is not None and steps[2].features["brightness"] is None


def test_touch_events_and_positions_per_step() -> None:
    cfg = _profile().touch
    assert cfg is not None
    stream = simulate_touch_stream(4, rate=cfg.sample_rate, duration=10.0)
    replay = TouchReplaySource(TouchRecording(stream.samples, stream.rate, cfg.sensor_ids))
    steps = list(feature_steps(_profile(), touch=replay))
    started = [e for s in steps for e in s.touches]
    # contacts during the first baseline_init samples are part of the starting baseline
    truth = [t for t in stream.truth if t.start > cfg.baseline_init]
    assert len(started) == len(truth)
    for event in started:
        step = next(s for s in steps if event in s.touches)
        assert event.position in step.features["touch_positions"]
        assert step.t - 0.1 - 1e-9 <= event.onset + (cfg.debounce + 3) / cfg.sample_rate


def _clipped(seconds: float) -> tuple[NDArray[np.float64], int]:
    """A 150 Hz tone driven 3× past full scale and clipped, and how many samples clip."""
    x = np.clip(3.0 * np.sin(2 * np.pi * 150 * np.arange(round(seconds * SR)) / SR), -1.0, 1.0)
    mic = _profile().microphone
    assert mic is not None
    return x, int(np.count_nonzero(np.abs(x) >= mic.clip_level))


def test_clipped_audio_is_counted_in_the_stream_stats(tmp_path: Path) -> None:
    x, clipped = _clipped(1.0)
    assert clipped > SR // 4
    stats = StreamStats()
    steps = list(feature_steps(_profile(), audio=ArrayAudioSource(x, SR), stats=stats))
    assert len(steps) == 10
    assert stats.audio_clipped_samples == clipped and stats.audio_samples == SR
    assert stats.repairs == [] and stats.audio_truncated_frames == 0
    write_wav(tmp_path / "c.wav", x, SR)
    recorded = StreamStats()
    list(recorded_feature_steps(tmp_path / "c.wav", profile=_profile(), stats=recorded))
    assert recorded.audio_clipped_samples >= clipped  # 16-bit rounding may clip a few more
    assert recorded.audio_samples == SR
    clean = StreamStats()
    list(feature_steps(_profile(), audio=ArrayAudioSource(_tone(1.0), SR), stats=clean))
    assert clean.audio_clipped_samples == 0 and clean.audio_samples == SR


def test_the_stream_stats_are_the_audio_extractors_and_count_as_it_goes() -> None:
    x, clipped = _clipped(1.0)
    stats = StreamStats()
    steps = feature_steps(_profile(), audio=ArrayAudioSource(x, SR, chunk=0.5), stats=stats)
    next(steps)
    assert stats.audio_samples == SR // 2  # the first half-second chunk, counted already
    list(steps)
    mic = _profile().microphone
    assert mic is not None and stats.audio.clip_level == mic.clip_level
    assert (stats.audio.samples, stats.audio.clipped_samples) == (SR, clipped)
    assert stats.warnings({"audio": Path("c.wav")}) == [
        f"c.wav: {clipped} of {SR} samples ({clipped / SR:.1%}) are clipped "
        f"(|x| ≥ {mic.clip_level:g}); kept as they are, so pitch and tempo may be off"
    ]


def _counters(record: type) -> list[dataclasses.Field[Any]]:
    return [f for f in dataclasses.fields(record) if f.type in ("int", int)]


@pytest.mark.parametrize("record", [StreamStats, AudioStats])
def test_every_counter_is_said_or_says_why_not(record: type) -> None:
    """Each counter has its warning, or a reason for none: a new one cannot go unsaid."""
    files = {"audio": Path("a.wav"), "video": Path("v.npy"), "touch": Path("t.npz")}
    assert _counters(record)
    for item in _counters(record):
        assert "warning" in item.metadata, f"{record.__name__}.{item.name}: no warning declared"
        stats = StreamStats()
        setattr(stats.audio if record is AudioStats else stats, item.name, 7)
        lines = stats.warnings(files)
        if item.metadata["warning"] is None:
            assert item.metadata["reason"] and lines == [], item.name
            continue
        modality = item.metadata["warning"][0]
        named = f"{files[modality]}: " if modality else ""
        (line,) = lines
        assert line.startswith(f"{named}7 "), (item.name, line)
    assert StreamStats().warnings(files) == []


def test_warnings_say_the_sources_repairs_first_then_the_counts_in_order() -> None:
    stats = StreamStats(late_chunks=2, missing_frames=1, audio_gap_samples=40)
    stats.repairs.append(("touch", "recorded at 50 Hz, ..."))
    stats.audio.clipped_samples, stats.audio.samples, stats.audio.clip_level = 1, 4, 0.9
    assert stats.warnings({"audio": "a.wav", "touch": "t.npz"}) == [
        "t.npz: recorded at 50 Hz, ...",
        "a.wav: 1 of 4 samples (25.0%) are clipped (|x| ≥ 0.9); kept as they are, so pitch "
        "and tempo may be off",
        "a.wav: 40 silent samples filled into gaps between chunks",
        "2 chunks entirely in the past dropped",
        "1 steps without a frame (visual features None)",
    ]
    assert stats.warnings()[0] == "recorded at 50 Hz, ..."


def _truncated_wav(path: Path, seconds: float = 1.0) -> int:
    """Write a 16-bit WAV and cut it mid-sample; returns the frames it lost."""
    write_wav(path, _tone(seconds), SR)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) - 1001])
    return 501


def test_a_truncated_wav_is_a_counted_repair_of_the_stream(tmp_path: Path) -> None:
    lost = _truncated_wav(tmp_path / "t.wav", 2.0)
    stats = StreamStats()
    steps = list(recorded_feature_steps(tmp_path / "t.wav", profile=_profile(), stats=stats))
    assert len(steps) == 19  # 2 s less 501 samples: the last step is incomplete
    assert stats.audio_truncated_frames == lost
    ((kind, message),) = stats.repairs
    assert kind == "audio" and "cut short" in message and f"{SR * 2} frames" in message


def test_what_a_source_repaired_is_copied_only_from_a_repaired_source() -> None:
    class Repaired(Chunks):
        repairs = ("the file is cut short: ...",)
        truncated_frames = 12

    chunks = [(0.0, _tone(0.5))]
    assert isinstance(ArrayAudioSource(_tone(0.5), SR), RepairedAudioSource)
    assert isinstance(Repaired(chunks), RepairedAudioSource)
    assert not isinstance(Chunks(chunks), RepairedAudioSource)
    stats = StreamStats()
    list(feature_steps(_profile(), audio=Repaired(chunks), stats=stats))
    assert stats.audio_truncated_frames == 12
    assert stats.repairs == [("audio", "the file is cut short: ...")]
    plain = StreamStats()
    list(feature_steps(_profile(), audio=Chunks(chunks), stats=plain))
    assert plain.audio_truncated_frames == 0 and plain.repairs == []


def _touch_recording(rate: float) -> TouchRecording:
    """10 s of six untouched sensors at ``rate`` Hz but for one contact on the head at 2–4 s."""
    cfg = _profile().touch
    assert cfg is not None
    n = round(10 * rate)
    samples = np.zeros((len(cfg.sensors), n))
    samples[0, round(2 * rate) : round(4 * rate)] = 1.0
    return TouchRecording(samples, rate, cfg.sensor_ids)


@pytest.mark.parametrize("rate", [50.0, 100.0, 200.0])
def test_touch_recorded_at_another_rate_keeps_its_timing(rate: float) -> None:
    """A 50 Hz recording with a 100 Hz profile: the contact at 2–4 s comes out at 2–4 s."""
    profile = _profile()
    assert profile.touch is not None and profile.touch.sample_rate == 100.0
    stats = StreamStats()
    steps = list(
        feature_steps(profile, touch=TouchReplaySource(_touch_recording(rate)), stats=stats)
    )
    assert len(steps) == 100
    (event,) = (e for s in steps for e in s.touches)
    assert event.position == "HEAD" and event.onset == pytest.approx(2.0)
    touched = [s.t for s in steps if "HEAD" in s.features["touch_positions"]]
    # the steps (2.0, 4.0] hold the contact; the step confirming the release may list it too
    assert touched[0] == pytest.approx(2.1) and 4.0 - 1e-9 <= touched[-1] <= 4.1 + 1e-9
    assert len(touched) >= 20
    recording = _touch_recording(rate)
    (released,) = detect_touches(recording.samples, profile.touch, sample_rate=recording.rate)
    assert released.onset == pytest.approx(2.0) and released.release == pytest.approx(4.0)
    if rate == profile.touch.sample_rate:
        assert stats.repairs == []
    else:
        ((kind, message),) = stats.repairs
        assert kind == "touch" and f"recorded at {rate:g} Hz" in message
        assert "debounce 3 → " in message


def test_detect_touches_and_the_tracker_take_the_recordings_rate() -> None:
    """A 50 Hz recording with the 100 Hz profile, straight to detect_touches / TouchTracker."""
    cfg = _profile().touch
    assert cfg is not None and cfg.sample_rate == 100.0
    recording = _touch_recording(50.0)
    (event,) = detect_touches(recording.samples, cfg, sample_rate=recording.rate)
    assert (event.position, event.onset, event.release) == ("HEAD", 2.0, 4.0)
    assert detect_touches(recording.samples, cfg.at_rate(50.0)) == (event,)
    # without the rate, the samples are taken to be at the profile's 100 Hz: half the times
    (assumed,) = detect_touches(recording.samples, cfg)
    assert (assumed.onset, assumed.release) == (1.0, 2.0)
    tracker = TouchTracker(cfg, sample_rate=50.0)
    assert tracker.config == cfg.at_rate(50.0) and tracker.config.debounce == 2
    assert TouchTracker(cfg, sample_rate=100.0).config is cfg
    for bad in (0.0, -50.0, math.nan):
        with pytest.raises(InputError, match=r"^touch sample rate must be a positive number"):
            TouchTracker(cfg, sample_rate=bad)


def test_touch_config_at_another_rate_keeps_durations() -> None:
    cfg = _profile().touch
    assert cfg is not None
    assert cfg.at_rate(cfg.sample_rate) is cfg
    half = cfg.at_rate(50.0)
    assert (half.sample_rate, half.debounce, half.baseline_block, half.baseline_init) == (
        50.0,
        2,  # 30 ms is 1.5 samples at 50 Hz: rounded half up
        50,
        3,
    )
    assert half.baseline_time_constant == cfg.baseline_time_constant
    assert half.touch_threshold == cfg.touch_threshold and half.sensors == cfg.sensors
    slow = cfg.at_rate(5.0)
    assert slow.debounce == 1 and slow.baseline_init == 1  # never below one sample
    fast = cfg.at_rate(1000.0)
    assert (fast.debounce, fast.baseline_block, fast.baseline_init) == (30, 1000, 50)


def test_missing_device_is_an_input_error() -> None:
    profile = DeviceProfile("bare")
    with pytest.raises(InputError, match="no microphone"):
        list(feature_steps(profile, audio=ArrayAudioSource(_tone(0.5), SR)))
    with pytest.raises(InputError, match="no camera"):
        list(feature_steps(profile, video=Frames([0.0])))


def test_drive_hands_features_to_a_consumer() -> None:
    class Robot:
        def __init__(self) -> None:
            self.seen: list[float] = []

        def step(self, features: Mapping[str, Any]) -> float:
            self.seen.append(features["t"])
            return float(features["pitch"] or 0.0)

    robot = Robot()
    out = drive(feature_steps(_profile(), audio=ArrayAudioSource(_tone(1.0), SR)), robot)
    assert (
        len(out) == 10
        and robot.seen[0] == pytest.approx(0.1)
        and out[-1] == pytest.approx(200, rel=0.01)
    )


def _rules_dir(tmp_path: Path) -> Path:
    from tests.test_devices_touch import rules_root

    return rules_root()


def test_cli_features_json(cli: RunCli, tmp_path: Path) -> None:
    write_wav(tmp_path / "a.wav", _tone(1.0), SR)
    code, out, err = cli(
        "features", str(tmp_path / "a.wav"), "--json", "--rules", str(_rules_dir(tmp_path))
    )
    assert code == 0, err
    rows = [json.loads(line) for line in out.splitlines()]
    assert len(rows) == 10
    for key in ("t", "pitch", "pitch_mean", "pitch_band", "pitch_mode", "pitch_variance", "bpm"):
        assert key in rows[-1]
    assert rows[-1]["pitch_band"] == "medium" and rows[-1]["bpm"] is None
    assert "facing" not in rows[-1]


def test_cli_features_text_video_touch_and_plot(cli: RunCli, tmp_path: Path) -> None:
    rules = str(_rules_dir(tmp_path))
    np.save(tmp_path / "v.npy", np.zeros((5, 48, 64), dtype=np.uint8))
    code, out, err = cli("features", str(tmp_path / "v.npy"), "--rules", rules, "--no-faces")
    assert code == 0, err
    assert (
        out.splitlines()[0].startswith("t=0.10") and "brightness=0" in out and "facing" not in out
    )
    stream = simulate_touch_stream(1, duration=5.0)
    ids = ("head", "left-hand", "right-hand", "left-foot", "right-foot", "abdomen")
    TouchRecording(stream.samples, stream.rate, ids).save(tmp_path / "t.npz")
    code, out, err = cli("features", str(tmp_path / "t.npz"), "--json", "--rules", rules)
    assert code == 0, err
    assert any(json.loads(line)["touch_positions"] for line in out.splitlines())
    pytest.importorskip("matplotlib", reason="--plot needs matplotlib")
    write_wav(tmp_path / "a.wav", _tone(1.0), SR)
    code, _, err = cli(
        "features", str(tmp_path / "a.wav"), "--rules", rules, "--plot", str(tmp_path / "p.png")
    )
    assert code == 0, err and (tmp_path / "p.png").stat().st_size > 0


def test_cli_warns_about_a_truncated_wav(cli: RunCli, tmp_path: Path) -> None:
    path = tmp_path / "t.wav"
    _truncated_wav(path)
    code, out, err = cli("features", str(path), "--json", "--rules", str(_rules_dir(tmp_path)))
    assert code == 0, err
    assert len([json.loads(line) for line in out.splitlines()]) == 9
    (line,) = err.splitlines()
    assert line.startswith(f"empathy-rules features: warning: {path}: the file is cut short")
    assert f"promises {SR} frames, it holds {SR - 501}" in line


def test_cli_warns_about_clipped_audio(cli: RunCli, tmp_path: Path) -> None:
    x, clipped = _clipped(1.0)
    path = tmp_path / "c.wav"
    write_wav(path, x, SR)
    rules = str(_rules_dir(tmp_path))
    for extra in ((), ("--json",)):
        code, out, err = cli("features", str(path), *extra, "--rules", rules)
        assert code == 0, err
        assert len(out.splitlines()) == 10
        (line,) = err.splitlines()
        assert line.startswith(f"empathy-rules features: warning: {path}: ")
        found = re.search(rf": (\d+) of {SR} samples \(\S+\) are clipped", line)
        assert found is not None and int(found.group(1)) >= clipped, line
    write_wav(path, _tone(1.0), SR)
    code, _, err = cli("features", str(path), "--rules", rules)
    assert code == 0 and err == ""


def test_cli_warns_about_a_touch_recording_at_another_rate(cli: RunCli, tmp_path: Path) -> None:
    path = tmp_path / "t50.npz"
    _touch_recording(50.0).save(path)
    code, out, err = cli("features", str(path), "--json", "--rules", str(_rules_dir(tmp_path)))
    assert code == 0, err
    rows = [json.loads(line) for line in out.splitlines()]
    touched = [r["t"] for r in rows if r["touch_positions"] == ["HEAD"]]
    assert touched[0] == pytest.approx(2.1) and touched[-1] <= 4.1 + 1e-9
    (line,) = err.splitlines()
    assert line.startswith(f"empathy-rules features: warning: {path}: recorded at 50 Hz")


def test_cli_says_when_a_recording_is_shorter_than_a_step(cli: RunCli, tmp_path: Path) -> None:
    write_wav(tmp_path / "s.wav", _tone(0.05), SR)
    code, out, err = cli("features", str(tmp_path / "s.wav"), "--rules", str(_rules_dir(tmp_path)))
    assert code == 0 and out == ""
    assert "shorter than one step" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize(
    ("name", "content", "message"),
    [
        ("empty.wav", b"", "empty"),
        ("badalign.wav", riff(3, 1, 32, b"\x00" * 1001, SR, align=3), "block_align is 3"),
        ("stereo_odd.wav", riff(1, 2, 16, b"\x00" * 1002, SR, align=2), "block_align is 2"),
        ("x.txt", b"hello", "unknown recording type"),
        ("nan.jsonl", b'{"t": 0, "pitch": NaN}\n', "NaN"),
    ],
)
def test_cli_bad_inputs_are_one_line_errors(
    cli: RunCli, tmp_path: Path, name: str, content: bytes, message: str
) -> None:
    path = tmp_path / name
    path.write_bytes(content)
    code, _, err = cli("features", str(path), "--rules", str(_rules_dir(tmp_path)))
    assert code == 1 and message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_cli_missing_file(cli: RunCli, tmp_path: Path) -> None:
    code, _, err = cli("features", str(tmp_path / "none.wav"))
    assert code == 1 and "no such file" in err


def test_cli_prints_a_recorded_feature_log(cli: RunCli) -> None:
    log = Path(__file__).parent / "data" / "devices" / "features.jsonl"
    code, out, err = cli("features", str(log), "--json")
    assert code == 0, err
    rows = [json.loads(line) for line in out.splitlines()]
    assert [r["t"] for r in rows] == [0.1, 0.2, 0.3] and rows[1]["pitch"] is None


def test_haar_detector_without_opencv_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from empathy_rules.devices import HaarFaceDetector, MissingExtraError

    monkeypatch.setitem(sys.modules, "cv2", None)
    camera = _profile().camera
    assert camera is not None
    with pytest.raises(MissingExtraError, match=r"empathy-rules\[vision\]"):
        HaarFaceDetector(camera)


def test_shortest_recording_ends_the_steps_unless_longest_is_asked(tmp_path: Path) -> None:
    write_wav(tmp_path / "a.wav", _tone(2.0), SR)
    np.save(tmp_path / "v.npy", np.zeros((5, 48, 64), dtype=np.uint8))
    audio = ArrayAudioSource.from_wav(tmp_path / "a.wav")
    short = list(recorded_feature_steps(audio, tmp_path / "v.npy", profile=_profile()))
    assert len(short) == 5 and all(s["brightness"] is not None for s in short)
    steps = list(
        feature_steps(
            _profile(),
            audio=ArrayAudioSource.from_wav(tmp_path / "a.wav"),
            video=FrameSource(tmp_path / "v.npy"),
            until="longest",
        )
    )
    assert len(steps) == 20 and steps[-1].features["brightness"] is None
    assert steps[-1].features["pitch"] is not None
    with pytest.raises(InputError, match="until"):
        list(feature_steps(_profile(), audio=audio, until="middle"))  # type: ignore[arg-type]


def test_recorded_steps_drive_the_bundled_emotion_model(tmp_path: Path) -> None:
    """The records carry what the emotion engine's trees read (devices to emotion)."""
    import empathy_rules as er
    from empathy_rules.emotion import EmotionModel

    kb = er.load_default()
    write_wav(tmp_path / "a.wav", _tone(2.0), SR)
    np.save(tmp_path / "v.npy", np.zeros((20, 48, 64), dtype=np.uint8))
    profile = kb.section("device-profiles")["default"]
    model = EmotionModel(kb.section("emotion-models")["default"])
    steps = recorded_feature_steps(tmp_path / "a.wav", tmp_path / "v.npy", profile=profile)
    expressions = [model.step(step) for step in steps]
    assert len(expressions) == 20
