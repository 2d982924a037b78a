"""Streams and clocks: step alignment, counted repairs, recorded_feature_steps and the CLI."""

from __future__ import annotations

import json
import math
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
    DeviceProfile,
    FrameSource,
    StreamStats,
    TouchRecording,
    TouchReplaySource,
    drive,
    feature_steps,
    recorded_feature_steps,
    write_wav,
)
from empathy_rules.errors import InputError
from empathy_rules.testing._touch_sim import simulate_touch_stream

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


@pytest.mark.parametrize(
    ("name", "content", "message"),
    [
        ("empty.wav", b"", "empty"),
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
    """The records carry what the emotion engine's trees read (integration with issue 5)."""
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
