"""Hostile device inputs: a clear error, bounded memory, no traceback."""

from __future__ import annotations

import contextlib
import io
import os
import tracemalloc
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from empathy_rules.devices import (
    AudioConfig,
    AudioFeatures,
    TouchRecording,
    WavFileSource,
    default_profile,
    feature_steps,
    read_wav,
    write_wav,
)
from empathy_rules.devices._sources import MAX_TOUCH_BYTES
from empathy_rules.errors import InputError
from tests.wav_support import riff

RunCli = Callable[..., tuple[int, str, str]]


def _peak_mb(run: Callable[[], object]) -> float:
    tracemalloc.start()
    with contextlib.suppress(InputError):
        run()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak / 1e6


def test_a_wav_claiming_4_gigahertz_is_refused_without_allocating(
    tmp_path: Path, cli: RunCli
) -> None:
    path = tmp_path / "fast.wav"
    path.write_bytes(riff(1, 1, 16, b"\0\1" * 4400, rate=4_294_967_295))
    with pytest.raises(InputError, match="rates above 384000 Hz are refused"):
        read_wav(path)
    with pytest.raises(InputError, match="rates above"):
        WavFileSource(path)
    assert _peak_mb(lambda: read_wav(path)) < 5
    with pytest.raises(InputError, match="at most 384000 Hz"):
        AudioFeatures(AudioConfig(), 4_294_967_295.0)
    code, out, err = cli("features", str(path))
    assert code == 1 and "384000" in err and "Traceback" not in err and out == ""


def test_a_long_wav_is_streamed_and_a_prefix_reads_only_the_prefix(tmp_path: Path) -> None:
    path = tmp_path / "long.wav"
    rate = 16_000
    write_wav(path, 0.1 * np.sin(np.arange(60 * rate) * 0.05), rate)  # a minute
    source = WavFileSource(path, chunk=0.1, seconds=2.0)
    chunks = list(source.chunks())
    assert sum(c.size for _, c in chunks) == 2 * rate and chunks[1][0] == pytest.approx(0.1)
    assert np.allclose(np.concatenate([c for _, c in chunks]), read_wav(path).samples[: 2 * rate])
    assert _peak_mb(lambda: list(WavFileSource(path, seconds=2.0).chunks())) < 2
    assert _peak_mb(lambda: sum(c.size for _, c in WavFileSource(path).chunks())) < 2


def test_wav_header_faults_are_input_errors(tmp_path: Path) -> None:
    cases = {
        "empty.wav": b"",
        "junk.wav": b"hello world, not a wav file",
        "nofmt.wav": b"RIFF\x04\0\0\0WAVE",
        "zero.wav": riff(1, 1, 16, b"\0\0" * 10, rate=0),
    }
    for name, data in cases.items():
        (tmp_path / name).write_bytes(data)
        with pytest.raises(InputError):
            read_wav(tmp_path / name)
    fifo = tmp_path / "fifo.wav"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="not a regular file"):
        read_wav(fifo)


def _npz(path: Path, **arrays: object) -> Path:
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)  # type: ignore[arg-type]
    path.write_bytes(buffer.getvalue())
    return path


def _good() -> dict[str, object]:
    return {
        "samples": np.zeros((6, 100)),
        "rate": np.float64(100.0),
        "sensors": np.array(["a", "b", "c", "d", "e", "f"]),
    }


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"rate": np.array([100.0, 200.0])}, "one real number"),
        ({"rate": np.complex128(100 + 1j)}, "one real number"),
        ({"rate": np.array([])}, "one real number"),
        ({"rate": np.float64(1e-300)}, "at least 1 Hz"),
        ({"rate": np.float64(1e7)}, "at most 100000 Hz"),
        ({"rate": np.float64(np.nan)}, "positive number"),
        ({"sensors": np.array("abc")}, "1-D array of sensor ids"),
        ({"sensors": np.arange(6)}, "1-D array of sensor ids"),
        ({"samples": np.zeros(10)}, "2-D"),
    ],
)
def test_bad_touch_recordings_are_named(
    tmp_path: Path, change: dict[str, object], message: str
) -> None:
    path = _npz(tmp_path / "t.npz", **{**_good(), **change})
    with pytest.raises(InputError, match=message):
        TouchRecording.load(path)


def test_a_touch_zip_bomb_is_refused_before_inflating(tmp_path: Path) -> None:
    path = tmp_path / "bomb.npz"
    block = bytes(1 << 20)
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as archive:
        with archive.open("samples.npy", "w", force_zip64=True) as member:
            for _ in range(MAX_TOUCH_BYTES // len(block) + 2):  # inflates past the cap
                member.write(block)
        archive.writestr("rate.npy", b"")
        archive.writestr("sensors.npy", b"")
    assert path.stat().st_size < 2 * MAX_TOUCH_BYTES // 100
    with pytest.raises(InputError, match="inflates to"):
        TouchRecording.load(path)
    assert _peak_mb(lambda: TouchRecording.load(path)) < 5


def test_a_non_zip_touch_file_is_named(tmp_path: Path, cli: RunCli) -> None:
    path = tmp_path / "t.npz"
    path.write_bytes(b"\x93NUMPY not a zip at all")
    with pytest.raises(InputError, match=r"not an \.npz archive"):
        TouchRecording.load(path)
    code, _, err = cli("features", str(path))
    assert code == 1 and "not an .npz archive" in err and "Traceback" not in err


@pytest.mark.parametrize("rate", ["1e9", "1e7", "0.01", "nan", "inf"])
def test_features_rate_is_bounded(tmp_path: Path, cli: RunCli, rate: str) -> None:
    wav = tmp_path / "a.wav"
    write_wav(wav, np.zeros(16_000), 16_000)
    touch = tmp_path / "t.npz"
    profile = default_profile()
    assert profile.touch is not None
    TouchRecording(np.zeros((6, 100)), 100.0, profile.touch.sensor_ids).save(touch)
    for target in (wav, touch):
        code, out, err = cli("features", "--rate", rate, str(target))
        assert code == 2 and "--rate" in err and out == ""
    with pytest.raises(InputError, match="step rate"):
        next(iter(feature_steps(profile, rate=float(rate))))
