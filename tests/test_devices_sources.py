"""Sources: WAV decoding and its failures, frame sequences, feature logs, touch replay."""

from __future__ import annotations

import wave
from pathlib import Path

import numpy as np
import pytest

from empathy_rules.devices import (
    ArrayAudioSource,
    FeatureLogSource,
    FrameSource,
    TouchRecording,
    TouchReplaySource,
    read_wav,
    write_wav,
)
from empathy_rules.errors import InputError
from tests.wav_support import riff

SR = 16_000


def _tone(seconds: float = 0.5, f: float = 200.0) -> np.ndarray:
    return 0.5 * np.sin(2 * np.pi * f * np.arange(round(seconds * SR)) / SR)


def test_16_bit_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "a.wav"
    write_wav(path, _tone(), SR)
    wav = read_wav(path)
    assert (wav.sample_rate, wav.channels, wav.encoding) == (SR, 1, "pcm16")
    assert np.allclose(wav.samples, _tone(), atol=1e-4)


@pytest.mark.parametrize("bits", [32, 64])
def test_float_wav(tmp_path: Path, bits: int) -> None:
    path = tmp_path / "f.wav"
    path.write_bytes(riff(3, 1, bits, _tone().astype(f"<f{bits // 8}").tobytes()))
    wav = read_wav(path)
    assert wav.encoding == f"float{bits}" and np.allclose(wav.samples, _tone(), atol=1e-6)


def test_24_bit_and_stereo_mixdown(tmp_path: Path) -> None:
    ints = np.round(_tone() * (2**23 - 1)).astype(np.int32)
    frames = np.stack([ints, ints], axis=1).reshape(-1)
    raw = b"".join(int(v).to_bytes(3, "little", signed=True) for v in frames)
    path = tmp_path / "s.wav"
    path.write_bytes(riff(1, 2, 24, raw))
    wav = read_wav(path)
    assert wav.channels == 2 and np.allclose(wav.samples, _tone(), atol=1e-5)


def test_8_bit(tmp_path: Path) -> None:
    path = tmp_path / "b.wav"
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(1)
        w.setframerate(SR)
        w.writeframes(np.round(_tone() * 127 + 128).astype(np.uint8).tobytes())
    assert np.allclose(read_wav(path).samples, _tone(), atol=0.01)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "empty"),
        (b"RIFF\x00\x00\x00\x00WAVEfmt ", "fmt"),
        (b"not a wav file at all", "not a WAV"),
        (riff(1, 1, 16, b"", rate=0), "0 Hz"),
        (riff(1, 1, 16, b""), "no samples"),
        (riff(2, 1, 16, b"\x00\x00" * 10), "encoding 2"),
        (riff(3, 1, 32, np.array([0.0, np.nan], dtype="<f4").tobytes()), "non-finite"),
        # float32 whose header says 3 bytes a frame: numpy cannot split the data
        (riff(3, 1, 32, b"\x00" * 1001, align=3), "block_align is 3 bytes"),
        # stereo 16-bit whose header says 2 bytes a frame (one channel's worth)
        (riff(1, 2, 16, b"\x00" * 1002, align=2), r"2 channels × 2 bytes .* = 4"),
        (riff(1, 1, 16, b"\x00" * 100, align=0), "block_align is 0"),
        (riff(1, 0, 16, b"\x00" * 100, align=2), "0 channels"),
        (riff(1, 1, 12, b"\x00" * 100, align=2), "12-bit PCM"),
        (riff(3, 1, 16, b"\x00" * 100), "16-bit float"),
    ],
)
def test_bad_wav_files(tmp_path: Path, content: bytes, message: str) -> None:
    path = tmp_path / "bad.wav"
    path.write_bytes(content)
    with pytest.raises(InputError, match=message):
        read_wav(path)


def test_truncated_wav_keeps_the_whole_frames_and_says_so(tmp_path: Path) -> None:
    path = tmp_path / "t.wav"
    write_wav(path, _tone(), SR)
    sound = read_wav(path)
    assert (sound.truncated_frames, sound.partial_frame_bytes, sound.repairs) == (0, 0, ())
    data = path.read_bytes()
    path.write_bytes(data[: len(data) - 1001])  # cut mid-sample, data size now lies
    wav = read_wav(path)
    held = (len(data) - 1001 - 44) // 2
    assert wav.samples.size == wav.frames == held
    assert np.array_equal(wav.samples, sound.samples[:held])
    assert wav.truncated_frames == _tone().size - held == 501
    assert wav.partial_frame_bytes == 1
    (repair,) = wav.repairs
    assert f"promises {_tone().size} frames, it holds {held}" in repair
    assert "1 byte of a partial frame" in repair
    source = ArrayAudioSource.from_wav(path)
    assert source.repairs == wav.repairs and source.truncated_frames == 501


def test_incomplete_last_frame_is_dropped_and_said(tmp_path: Path) -> None:
    """Data whose size is no whole number of frames (here stereo, 1002 bytes of 4-byte frames)."""
    pcm = np.round(_tone(0.1) * 32767).astype("<i2")
    payload = np.stack([pcm, pcm], axis=1).tobytes()[:1002]
    path = tmp_path / "s.wav"
    path.write_bytes(riff(1, 2, 16, payload))
    wav = read_wav(path)
    assert wav.frames == 250 and wav.truncated_frames == 0 and wav.partial_frame_bytes == 2
    assert wav.repairs == ("the audio data ends in an incomplete frame; its 2 bytes are dropped",)
    assert np.allclose(wav.samples, _tone(0.1)[:250], atol=1e-4)


def test_truncated_float_wav(tmp_path: Path) -> None:
    raw = _tone().astype("<f4").tobytes()
    path = tmp_path / "f.wav"
    path.write_bytes(riff(3, 1, 32, raw[: len(raw) // 2 + 3], data_size=len(raw)))
    wav = read_wav(path)
    assert wav.frames == _tone().size // 2 and wav.truncated_frames == _tone().size // 2
    assert wav.partial_frame_bytes == 3 and "cut short" in wav.repairs[0]


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot read"):
        read_wav(tmp_path / "nope.wav")


def test_array_source_chunks_cover_the_signal() -> None:
    source = ArrayAudioSource(_tone(), SR, chunk=0.1)
    chunks = list(source.chunks())
    assert [t for t, _ in chunks][:3] == [0.0, 0.1, 0.2]
    assert np.array_equal(np.concatenate([c for _, c in chunks]), _tone())


def test_npy_and_image_folder_frames(tmp_path: Path) -> None:
    stack = np.random.default_rng(0).integers(0, 255, (4, 48, 64, 3), dtype=np.uint8)
    np.save(tmp_path / "v.npy", stack)
    frames = list(FrameSource(tmp_path / "v.npy", fps=10).frames())
    assert [t for t, _ in frames] == [0.0, 0.1, 0.2, 0.3]
    assert np.array_equal(frames[2][1], stack[2])
    folder = tmp_path / "images"
    folder.mkdir()
    for i in range(3):
        np.save(folder / f"{i:03d}.npy", stack[i])
    assert len(list(FrameSource(folder).frames())) == 3


def test_png_folder_and_video_file(tmp_path: Path) -> None:
    cv2 = pytest.importorskip("cv2", reason="images and video files need the vision extra")
    stack = np.random.default_rng(1).integers(0, 255, (5, 48, 64, 3), dtype=np.uint8)
    folder = tmp_path / "png"
    folder.mkdir()
    for i, frame in enumerate(stack):
        cv2.imwrite(str(folder / f"{i}.png"), frame[:, :, ::-1])
    got = [f for _, f in FrameSource(folder).frames()]
    assert np.array_equal(got[0], stack[0])
    movie = tmp_path / "m.avi"
    writer = cv2.VideoWriter(str(movie), cv2.VideoWriter_fourcc(*"MJPG"), 10.0, (64, 48))
    for frame in stack:
        writer.write(frame)
    writer.release()
    frames = list(FrameSource(movie).frames())
    assert len(frames) == 5 and frames[0][1].shape == (48, 64, 3)


def test_bad_frame_sources(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such"):
        FrameSource(tmp_path / "nothing.npy")
    np.save(tmp_path / "flat.npy", np.zeros(10))
    with pytest.raises(InputError, match="shape"):
        list(FrameSource(tmp_path / "flat.npy").frames())
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match="no images"):
        list(FrameSource(tmp_path / "empty").frames())


def test_feature_log(tmp_path: Path) -> None:
    log = tmp_path / "f.jsonl"
    log.write_text('{"t": 0.1, "pitch": 120.0}\n\n{"t": 0.2, "pitch": null}\n')
    assert [r["pitch"] for r in FeatureLogSource(log).records()] == [120.0, None]
    for text, message in [
        ('{"t": 0.1, "pitch": NaN}\n', "NaN"),
        ('{"pitch": 1}\n', "numeric `t`"),
        ('{"t": 1}\n{"t": 0.5}\n', "time goes back"),
        ("[1]\n", "object"),
        ("{oops\n", "not JSON"),
    ]:
        log.write_text(text)
        with pytest.raises(InputError, match=message):
            list(FeatureLogSource(log).records())


def test_touch_recording_round_trip_and_paced_replay(tmp_path: Path) -> None:
    samples = np.random.default_rng(0).random((6, 250))
    rec = TouchRecording(samples, 100.0, ("a", "b", "c", "d", "e", "f"))
    rec.save(tmp_path / "r.npz")
    back = TouchRecording.load(tmp_path / "r.npz")
    assert np.array_equal(back.samples, samples) and back.sensors == rec.sensors
    now = [0.0]
    slept: list[float] = []

    def sleep(seconds: float) -> None:
        slept.append(seconds)
        now[0] += seconds

    replay = TouchReplaySource(back, chunk=0.1, speed=2.0, clock=lambda: now[0], sleep=sleep)
    chunks = list(replay.chunks())
    assert len(chunks) == 25 and [t for t, _ in chunks][:3] == [0.0, 0.1, 0.2]
    assert now[0] == pytest.approx(2.5 / 2.0)  # 2.5 s of samples at double speed
    with pytest.raises(InputError, match="speed"):
        TouchReplaySource(back, speed=-1)
    (tmp_path / "bad.npz").write_bytes(b"junk")
    with pytest.raises(InputError, match=r"not an \.npz archive"):
        TouchRecording.load(tmp_path / "bad.npz")


def test_live_microphone_needs_its_extra() -> None:
    from empathy_rules.devices import MicrophoneSource, MissingExtraError

    try:
        import sounddevice  # noqa: F401
    except (ImportError, OSError):
        with pytest.raises(MissingExtraError, match=r"empathy-rules\[live\]"):
            MicrophoneSource()
    else:
        pytest.skip("sounddevice is installed; the missing-extra message cannot be shown")


def test_live_camera_that_does_not_exist() -> None:
    pytest.importorskip("cv2", reason="the live camera needs the vision extra")
    from empathy_rules.devices import CameraSource

    with pytest.raises(InputError, match="cannot be opened"):
        next(iter(CameraSource(97).frames()))
