"""Sources: where raw device data comes from — files, recordings, replays and live devices.

Each source is a small class with the same shape per modality, so a file can stand in for a
live device (paper 001 §4.1: simulated drivers "can be swapped for the drivers of the real
cameras"). Audio sources yield ``(t, samples)`` chunks, video sources ``(t, frame)``, touch
sources ``(t, samples[sensors, n])``; ``t`` is seconds on the source's clock.
"""

from __future__ import annotations

import json
import math
import os
import stat
import struct
import time
import wave
import zipfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from empathy_rules.devices._audio import as_audio
from empathy_rules.devices._validate import (
    MAX_AUDIO_RATE,
    MAX_FRAME_RATE,
    MAX_TOUCH_RATE,
    MIN_TOUCH_RATE,
    as_finite_array,
    check_rate,
)
from empathy_rules.devices._video import MissingExtraError, as_frame
from empathy_rules.errors import InputError

__all__ = [
    "ArrayAudioSource",
    "AudioSource",
    "CameraSource",
    "FeatureLogSource",
    "FrameSource",
    "MicrophoneSource",
    "RepairedAudioSource",
    "TouchRecording",
    "TouchReplaySource",
    "VideoSource",
    "WavAudio",
    "WavFileSource",
    "read_wav",
    "write_wav",
]

ImagePath = str | os.PathLike[str]


class AudioSource(Protocol):
    """Yields mono ``(t, samples)`` chunks at ``sample_rate``."""

    sample_rate: float

    def chunks(self) -> Iterator[tuple[float, NDArray[np.float64]]]:
        """Chunks in time order."""
        ...


@runtime_checkable
class RepairedAudioSource(AudioSource, Protocol):
    """An audio source that also says what it repaired while decoding (see :class:`WavAudio`).

    ``repairs`` says each repair in words; ``truncated_frames`` counts the frames a file cut
    short lacks. :func:`~empathy_rules.devices.feature_steps` copies both into its
    ``StreamStats``; a source without them (a live microphone) repaired nothing.
    """

    repairs: tuple[str, ...]
    truncated_frames: int


class VideoSource(Protocol):
    """Yields ``(t, frame)`` at about ``fps`` frames per second."""

    fps: float

    def frames(self) -> Iterator[tuple[float, NDArray[np.uint8]]]:
        """Frames in time order."""
        ...


# -- WAV ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WavAudio:
    """A decoded WAV file: mono float samples in [-1, 1] and what was repaired.

    ``truncated_frames`` counts the frames the header's data size promises that the file
    does not hold (a file cut short: the frames present are read); ``partial_frame_bytes``
    the bytes of an incomplete last frame, which are dropped. ``repairs`` says both in words.
    """

    samples: NDArray[np.float64] = field(repr=False)
    sample_rate: float
    channels: int
    encoding: str
    truncated_frames: int = 0
    partial_frame_bytes: int = 0

    @property
    def frames(self) -> int:
        """Frames read (one mono sample each after the channels are averaged)."""
        return int(self.samples.size)

    @property
    def repairs(self) -> tuple[str, ...]:
        """One line per repair made while decoding; empty for a sound file."""
        return _repair_lines(
            self.frames, self.truncated_frames, self.partial_frame_bytes, self.sample_rate
        )


def _repair_lines(frames: int, truncated: int, partial: int, rate: float) -> tuple[str, ...]:
    """What reading a file cut short repaired, one line each."""
    found: list[str] = []
    bytes_ = f"{partial} byte{'s' * (partial != 1)}"
    if truncated:
        promised = frames + truncated
        rest = f" (and {bytes_} of a partial frame, dropped)" if partial else ""
        found.append(
            f"the file is cut short: its header promises {promised} frames, it holds "
            f"{frames}{rest}; the {frames} present are read ({truncated / rate:.3g} s missing)"
        )
    elif partial:
        found.append(f"the audio data ends in an incomplete frame; its {bytes_} are dropped")
    return tuple(found)


MAX_SAMPLE_RATE = round(MAX_AUDIO_RATE)
"""WAV files claiming a higher rate (Hz) are refused: no microphone records faster."""

MAX_WAV_FRAMES = 1 << 25
""":func:`read_wav` decodes at most this many frames (268 MB as float64 mono; 12.7 minutes
at 44.1 kHz); a longer file is refused there and streamed by :class:`WavFileSource`."""

_BLOCK_FRAMES = 1 << 18
"""Frames decoded at a time (bounded temporaries whatever the file's size)."""


@dataclass(frozen=True)
class _WavLayout:
    """Where a WAV file's audio is and how it is encoded, from its header alone."""

    tag: int
    channels: int
    rate: int
    align: int
    bits: int
    offset: int  # byte offset of the first frame
    frames: int  # whole frames the file holds
    declared_frames: int  # frames the `data` chunk's size promises
    partial_bytes: int  # bytes of an incomplete last frame

    @property
    def encoding(self) -> str:
        return f"{'pcm' if self.tag == _PCM else 'float'}{self.bits}"


def _chunk_table(handle: BinaryIO, size: int, name: str) -> dict[bytes, tuple[int, int, bytes]]:
    """Chunk tag → (declared size, body offset, first bytes of the body) by seeking."""
    head = handle.read(12)
    if not head:
        raise InputError(f"{name}: the file is empty (0 bytes)")
    if len(head) < 12 or head[:4] != b"RIFF" or head[8:12] != b"WAVE":
        raise InputError(f"{name}: not a WAV file (no RIFF/WAVE header)")
    chunks: dict[bytes, tuple[int, int, bytes]] = {}
    at = 12
    while at + 8 <= size and len(chunks) < 64:
        handle.seek(at)
        tag, length = struct.unpack("<4sI", handle.read(8))
        body = handle.read(min(length, 64)) if tag == b"fmt " else b""
        chunks.setdefault(tag, (length, at + 8, body))
        at += 8 + length + (length & 1)
    if b"fmt " not in chunks or len(chunks[b"fmt "][2]) < 16:
        raise InputError(f"{name}: WAV file has no valid `fmt ` chunk (truncated?)")
    if b"data" not in chunks:
        raise InputError(f"{name}: WAV file has no `data` chunk (truncated?)")
    return chunks


def _layout(handle: BinaryIO, name: str) -> _WavLayout:
    """The layout of an open WAV file; InputError for a header this reader cannot decode."""
    size = handle.seek(0, os.SEEK_END)
    handle.seek(0)
    chunks = _chunk_table(handle, size, name)
    fmt = chunks[b"fmt "][2]
    tag, channels, rate, _, align, bits = struct.unpack("<HHIIHH", fmt[:16])
    if tag == _EXTENSIBLE and len(fmt) >= 26:  # the sub-format's first word is the encoding
        tag = struct.unpack("<H", fmt[24:26])[0]
    _check_format(name, tag, channels, rate, align, bits)
    declared, offset, _ = chunks[b"data"]
    present = max(0, min(declared, size - offset))
    return _WavLayout(
        tag,
        channels,
        rate,
        align,
        bits,
        offset,
        present // align,
        declared // align,
        present % align,
    )


_PCM, _FLOAT, _EXTENSIBLE = 1, 3, 0xFFFE
_BITS = {_PCM: (8, 16, 24, 32), _FLOAT: (32, 64)}


def _check_format(name: str, tag: int, channels: int, rate: int, align: int, bits: int) -> None:
    """InputError unless the ``fmt `` chunk describes audio this reader decodes exactly."""
    if tag not in _BITS:
        raise InputError(f"{name}: WAV encoding {tag} is not supported (PCM or IEEE float only)")
    if bits not in _BITS[tag]:
        kind, allowed = ("PCM", "8, 16, 24 or 32") if tag == _PCM else ("float", "32 or 64")
        raise InputError(f"{name}: {bits}-bit {kind} WAV is not supported ({allowed})")
    if rate == 0:
        raise InputError(f"{name}: WAV header says the sample rate is 0 Hz")
    if rate > MAX_SAMPLE_RATE:
        raise InputError(
            f"{name}: WAV header says {rate} Hz; rates above {MAX_SAMPLE_RATE} Hz are refused"
        )
    if channels == 0:
        raise InputError(f"{name}: WAV header says 0 channels")
    expected = channels * (bits // 8)
    if align != expected:
        raise InputError(
            f"{name}: inconsistent WAV header: block_align is {align} bytes, but {channels} "
            f"channel{'s' * (channels != 1)} × {bits // 8} bytes per {bits}-bit sample "
            f"= {expected}"
        )


def _decode(raw: bytes, tag: int, bits: int) -> NDArray[np.float64]:
    """Interleaved samples of whole frames as float64 (PCM scaled to full scale 1)."""
    if tag == _FLOAT:
        return np.frombuffer(raw, dtype=np.dtype(f"<f{bits // 8}")).astype(np.float64)
    if bits == 24:
        b = np.frombuffer(raw, dtype=np.uint8).reshape(-1, 3)
        ints = (
            b[:, 0].astype(np.int32)
            | (b[:, 1].astype(np.int32) << 8)
            | (b[:, 2].astype(np.int32) << 16)
        )
        ints = np.where(ints >= 1 << 23, ints - (1 << 24), ints)
        return ints / float(1 << 23)
    if bits == 8:
        return (np.frombuffer(raw, dtype=np.uint8).astype(np.float64) - 128.0) / 128.0
    dtype = np.dtype(f"<i{bits // 8}")
    return np.frombuffer(raw, dtype=dtype).astype(np.float64) / float(1 << (bits - 1))


def _frames(handle: BinaryIO, layout: _WavLayout, count: int, name: str) -> NDArray[np.float64]:
    """The next ``count`` frames, mono, checked (NaN or inf in a float WAV is an error)."""
    raw = handle.read(count * layout.align)
    raw = raw[: len(raw) - len(raw) % layout.align]
    x = _decode(raw, layout.tag, layout.bits).reshape(-1, layout.channels).mean(axis=1)
    return as_audio(x, f"{name}: samples")


def _open(path: ImagePath) -> tuple[str, BinaryIO]:
    """(name, binary handle) of a regular file; InputError otherwise (a FIFO would block)."""
    name = os.fspath(path)
    try:
        if not stat.S_ISREG(Path(name).stat().st_mode):
            raise InputError(f"{name}: not a regular file")
        handle = Path(name).open("rb")  # noqa: SIM115  (the callers close it with `with`)
    except OSError as exc:
        raise InputError(f"{name}: cannot read ({exc.strerror})") from None
    return name, handle


def read_wav(path: ImagePath) -> WavAudio:
    """Decode 8/16/24/32-bit PCM or 32/64-bit float WAV; several channels are averaged.

    A header that does not describe such audio exactly (encoding, bit depth, 0 Hz, a rate
    above ``MAX_SAMPLE_RATE``, 0 channels, a ``block_align`` other than channels × bytes per
    sample) is an InputError, and so is a file of more than ``MAX_WAV_FRAMES`` frames (use
    :class:`WavFileSource`, which streams). A file cut short is read up to its last whole
    frame, and the repair is recorded (``truncated_frames``, ``partial_frame_bytes``).
    """
    name, handle = _open(path)
    with handle:
        layout = _layout(handle, name)
        if layout.frames > MAX_WAV_FRAMES:
            raise InputError(
                f"{name}: {layout.frames} frames is more than read_wav decodes at once "
                f"({MAX_WAV_FRAMES}); stream it with WavFileSource"
            )
        if layout.frames == 0:
            raise InputError(f"{name}: WAV file holds no samples")
        handle.seek(layout.offset)
        x = np.empty(layout.frames)
        for at in range(0, layout.frames, _BLOCK_FRAMES):
            block = _frames(handle, layout, min(_BLOCK_FRAMES, layout.frames - at), name)
            x[at : at + block.size] = block
    return WavAudio(
        x,
        float(layout.rate),
        int(layout.channels),
        layout.encoding,
        truncated_frames=max(0, layout.declared_frames - layout.frames),
        partial_frame_bytes=layout.partial_bytes,
    )


class WavFileSource:
    """Audio streamed from a WAV file in ``chunk``-second pieces: memory stays bounded.

    Only the header is read up front; ``seconds`` (when given) stops after that much audio
    (a prefix is enough). ``repairs`` and ``truncated_frames`` say what a file cut short
    lacks, as :class:`WavAudio` does, so it is a :class:`RepairedAudioSource`.
    """

    def __init__(
        self, path: ImagePath, *, chunk: float = 0.1, seconds: float | None = None
    ) -> None:
        self.name, handle = _open(path)
        with handle:
            self._layout = _layout(handle, self.name)
        if self._layout.frames == 0:
            raise InputError(f"{self.name}: WAV file holds no samples")
        self.sample_rate = float(self._layout.rate)
        if not (math.isfinite(chunk) and chunk > 0):
            raise InputError(f"chunk must be a positive number of seconds, not {chunk!r}")
        self.chunk = max(1, round(min(chunk, 60.0) * self.sample_rate))
        limit = self._layout.frames
        if seconds is not None:
            limit = min(limit, max(0, math.floor(seconds * self.sample_rate)))
        self.frames = limit
        layout = self._layout
        self.truncated_frames = max(0, layout.declared_frames - layout.frames)
        self.repairs = _repair_lines(
            layout.frames, self.truncated_frames, layout.partial_bytes, self.sample_rate
        )

    def chunks(self) -> Iterator[tuple[float, NDArray[np.float64]]]:
        """Consecutive chunks from t = 0, read from the file as they are needed."""
        name, handle = _open(self.name)
        with handle:
            handle.seek(self._layout.offset)
            for at in range(0, self.frames, self.chunk):
                block = _frames(handle, self._layout, min(self.chunk, self.frames - at), name)
                if not block.size:
                    return
                yield at / self.sample_rate, block


def write_wav(path: ImagePath, samples: NDArray[np.float64], sample_rate: int) -> None:
    """Write mono 16-bit PCM (values clipped to [-1, 1])."""
    x = as_audio(samples)
    pcm = np.round(np.clip(x, -1.0, 1.0) * 32767.0).astype("<i2")
    with wave.open(os.fspath(path), "wb") as writer:
        writer.setnchannels(1)
        writer.setsampwidth(2)
        writer.setframerate(int(sample_rate))
        writer.writeframes(pcm.tobytes())


class ArrayAudioSource:
    """Audio from an array (or a decoded WAV), cut into ``chunk`` second pieces.

    ``repairs`` and ``truncated_frames`` carry what decoding repaired (see :class:`WavAudio`),
    so it is a :class:`RepairedAudioSource`.
    """

    def __init__(
        self,
        samples: NDArray[np.float64],
        sample_rate: float,
        *,
        chunk: float = 0.1,
        repairs: tuple[str, ...] = (),
        truncated_frames: int = 0,
    ) -> None:
        self.samples = as_audio(samples)
        self.sample_rate = check_rate(sample_rate, "audio sample rate", MAX_AUDIO_RATE)
        self.chunk = max(1, round(chunk * self.sample_rate))
        self.repairs = tuple(repairs)
        self.truncated_frames = int(truncated_frames)

    @classmethod
    def from_wav(cls, path: ImagePath, *, chunk: float = 0.1) -> ArrayAudioSource:
        """A source reading a WAV file, with the repairs decoding made."""
        wav = read_wav(path)
        return cls(
            wav.samples,
            wav.sample_rate,
            chunk=chunk,
            repairs=wav.repairs,
            truncated_frames=wav.truncated_frames,
        )

    def chunks(self) -> Iterator[tuple[float, NDArray[np.float64]]]:
        """Consecutive chunks from t = 0."""
        for at in range(0, self.samples.size, self.chunk):
            yield at / self.sample_rate, self.samples[at : at + self.chunk]


# -- frames ------------------------------------------------------------------------------------
def _cv2() -> Any:
    try:
        import cv2  # noqa: PLC0415  (optional extra)
    except ImportError:
        raise MissingExtraError("reading images and video", "OpenCV", "vision") from None
    return cv2


class FrameSource:
    """Frames from a ``.npy`` array (T, H, W[, 3]), a folder of images or a video file."""

    IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".npy")
    VIDEO_SUFFIXES = (".avi", ".mp4", ".mov", ".mkv", ".webm")

    def __init__(self, path: ImagePath, *, fps: float = 10.0) -> None:
        self.path = Path(path)
        self.fps = check_rate(fps, "frame rate", MAX_FRAME_RATE)
        if not self.path.exists():
            raise InputError(f"{self.path}: no such file or folder")
        if self.path.is_file() and self.path.suffix.lower() not in (".npy", *self.VIDEO_SUFFIXES):
            raise InputError(
                f"{self.path}: not a frame source (.npy, a video file or an image folder)"
            )

    def frames(self) -> Iterator[tuple[float, NDArray[np.uint8]]]:
        """``(i / fps, frame i)`` for every frame (video files use their own timestamps)."""
        if self.path.is_dir():
            files = sorted(
                p for p in self.path.iterdir() if p.suffix.lower() in self.IMAGE_SUFFIXES
            )
            if not files:
                raise InputError(f"{self.path}: the folder holds no images")
            for i, file in enumerate(files):
                yield i / self.fps, self._image(file)
        elif self.path.suffix.lower() == ".npy":
            try:
                stack = np.load(self.path, allow_pickle=False, mmap_mode="r")
            except (OSError, ValueError) as exc:
                raise InputError(f"{self.path}: not a readable .npy array ({exc})") from None
            if stack.ndim not in (3, 4):
                raise InputError(
                    f"{self.path}: frames must have shape (T, H, W[, 3]), got {stack.shape}"
                )
            for i in range(stack.shape[0]):
                yield i / self.fps, as_frame(np.asarray(stack[i]), f"{self.path} frame {i}")
        else:
            yield from self._video()

    def _image(self, file: Path) -> NDArray[np.uint8]:
        if file.suffix.lower() == ".npy":
            return as_frame(np.load(file, allow_pickle=False), str(file))
        image = _cv2().imread(str(file), 1)
        if image is None:
            raise InputError(f"{file}: not a readable image")
        return as_frame(image[:, :, ::-1], str(file))

    def _video(self) -> Iterator[tuple[float, NDArray[np.uint8]]]:
        cv2 = _cv2()
        capture = cv2.VideoCapture(str(self.path))
        if not capture.isOpened():
            raise InputError(f"{self.path}: OpenCV cannot open this video")
        try:
            i = 0
            while True:
                ok, image = capture.read()
                if not ok:
                    break
                msec = capture.get(cv2.CAP_PROP_POS_MSEC)
                t = msec / 1000.0 if msec and msec > 0 else i / self.fps
                yield t, as_frame(image[:, :, ::-1], f"{self.path} frame {i}")
                i += 1
        finally:
            capture.release()


# -- feature logs ------------------------------------------------------------------------------
class FeatureLogSource:
    """Recorded feature records, one JSON object per line with a numeric ``"t"``."""

    def __init__(self, path: ImagePath) -> None:
        self.path = Path(path)

    def records(self) -> Iterator[dict[str, Any]]:
        """Each record in file order; InputError for a bad line, NaN or a time going back."""
        try:
            handle = self.path.open(encoding="utf-8")
        except OSError as exc:
            raise InputError(f"{self.path}: cannot read ({exc.strerror})") from None

        def refuse(token: str) -> float:
            raise InputError(f"{self.path}: `{token}` is not a feature value")

        last = -math.inf
        with handle:
            for number, line in enumerate(handle, 1):
                if not line.strip():
                    continue
                try:
                    record = json.loads(line, parse_constant=refuse)
                except json.JSONDecodeError as exc:
                    raise InputError(f"{self.path}:{number}: not JSON ({exc.msg})") from None
                if not isinstance(record, dict):
                    raise InputError(f"{self.path}:{number}: a record must be a JSON object")
                t = record.get("t")
                if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t):
                    raise InputError(f"{self.path}:{number}: a record needs a numeric `t`")
                if t < last:
                    raise InputError(f"{self.path}:{number}: time goes back ({t} after {last})")
                last = float(t)
                yield record


# -- touch recordings and replay ---------------------------------------------------------------
MAX_TOUCH_BYTES = 256 << 20
"""The members of a touch ``.npz`` may inflate to at most this many bytes together."""


def _check_archive(name: str) -> None:
    """InputError unless ``name`` is a zip archive whose members inflate to a bounded size."""
    try:
        with zipfile.ZipFile(name) as archive:
            total = sum(info.file_size for info in archive.infolist())
    except (OSError, zipfile.BadZipFile, ValueError) as exc:
        raise InputError(f"{name}: not an .npz archive ({exc})") from None
    if total > MAX_TOUCH_BYTES:
        raise InputError(
            f"{name}: the archive inflates to {total} bytes, more than the "
            f"{MAX_TOUCH_BYTES} a touch recording may hold"
        )


def _one_number(value: NDArray[Any], what: str) -> float:
    """The single real number ``value`` holds; InputError for arrays, complex, text."""
    if value.dtype.kind not in "iuf" or value.size != 1 or value.ndim > 1:
        raise InputError(
            f"{what} must be one real number of Hz, got shape {value.shape} of {value.dtype}"
        )
    return float(value.reshape(-1)[0])


@dataclass(frozen=True)
class TouchRecording:
    """Raw pressure samples (sensors × samples) at ``rate`` Hz with the sensor ids of the rows."""

    samples: NDArray[np.float64] = field(repr=False)
    rate: float
    sensors: tuple[str, ...]

    @classmethod
    def load(cls, path: ImagePath) -> TouchRecording:
        """Read an ``.npz`` with arrays ``samples``, ``rate`` and ``sensors``.

        The archive's members may inflate to at most ``MAX_TOUCH_BYTES`` together (a zip
        bomb is refused before anything is inflated); ``rate`` must be one real number of
        Hz up to ``MAX_TOUCH_RATE``, ``sensors`` a 1-D array of ids. Anything else is an
        InputError that says what is wrong.
        """
        name = os.fspath(path)
        _open(name)[1].close()  # a regular, readable file
        _check_archive(name)
        try:
            with np.load(name, allow_pickle=False) as data:
                raw = {key: data[key] for key in ("samples", "rate", "sensors")}
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
            raise InputError(
                f"{name}: not a touch recording (.npz with samples, rate, sensors): {exc}"
            ) from None
        samples = as_finite_array(raw["samples"], f"{name}: samples", ndim=2)
        rate = check_rate(
            _one_number(raw["rate"], f"{name}: rate"),
            f"{name}: rate",
            MAX_TOUCH_RATE,
            low=MIN_TOUCH_RATE,
        )
        ids = raw["sensors"]
        if ids.ndim != 1 or ids.dtype.kind not in "US":
            raise InputError(
                f"{name}: sensors must be a 1-D array of sensor ids, got shape {ids.shape} of "
                f"{ids.dtype}"
            )
        sensors = tuple(str(s) for s in ids)
        if len(sensors) != samples.shape[0]:
            raise InputError(
                f"{name}: {samples.shape[0]} rows of samples but {len(sensors)} sensor ids"
            )
        return cls(samples, rate, sensors)

    def save(self, path: ImagePath) -> None:
        """Write as ``.npz``."""
        np.savez(
            path, samples=self.samples, rate=np.float64(self.rate), sensors=np.array(self.sensors)
        )


class TouchReplaySource:
    """Replays a recording in chunks, at real time (``speed=1``), faster, or at once (``0``)."""

    def __init__(
        self,
        recording: TouchRecording,
        *,
        chunk: float = 0.1,
        speed: float = 0.0,
        clock: Callable[[], float] = time.monotonic,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        if speed < 0 or not math.isfinite(speed):
            raise InputError(
                f"replay speed must be 0 (as fast as possible) or positive, not {speed}"
            )
        self.recording = recording
        self.rate = recording.rate
        self.chunk = max(1, round(chunk * recording.rate))
        self.speed = speed
        self._clock = clock
        self._sleep = sleep

    def chunks(self) -> Iterator[tuple[float, NDArray[np.float64]]]:
        """``(t, samples)`` chunks, each released no earlier than its end time / speed."""
        start = self._clock()
        n = self.recording.samples.shape[1]
        for at in range(0, n, self.chunk):
            part = self.recording.samples[:, at : at + self.chunk]
            if self.speed > 0:
                due = start + (at + part.shape[1]) / self.rate / self.speed
                wait = due - self._clock()
                if wait > 0:
                    self._sleep(wait)
            yield at / self.rate, part


# -- live devices (optional extras) ------------------------------------------------------------
class MicrophoneSource:
    """Live mono microphone through ``sounddevice`` (the ``live`` extra)."""

    def __init__(
        self, *, sample_rate: float = 44_100.0, chunk: float = 0.1, device: int | str | None = None
    ) -> None:
        try:
            import sounddevice  # noqa: PLC0415  (optional extra)
        except (ImportError, OSError):
            raise MissingExtraError("the live microphone", "sounddevice", "live") from None
        self._sd = sounddevice
        self.sample_rate = check_rate(sample_rate, "microphone sample rate", MAX_AUDIO_RATE)
        self.chunk = max(1, round(chunk * self.sample_rate))
        self.device = device

    def chunks(self) -> Iterator[tuple[float, NDArray[np.float64]]]:
        """Blocks as they are recorded; stop by closing the generator."""
        done = 0
        with self._sd.InputStream(
            samplerate=self.sample_rate,
            channels=1,
            dtype="float32",
            blocksize=self.chunk,
            device=self.device,
        ) as stream:
            while True:
                block, _overflow = stream.read(self.chunk)
                yield done / self.sample_rate, np.asarray(block, dtype=np.float64)[:, 0]
                done += self.chunk


class CameraSource:
    """Live camera through OpenCV (the ``vision`` extra)."""

    def __init__(
        self, index: int = 0, *, fps: float = 10.0, clock: Callable[[], float] = time.monotonic
    ) -> None:
        self._cv2 = _cv2()
        self.index = index
        self.fps = check_rate(fps, "camera frame rate", MAX_FRAME_RATE)
        self._clock = clock

    def frames(self) -> Iterator[tuple[float, NDArray[np.uint8]]]:
        """Frames stamped with the clock, relative to the first; stop by closing the generator."""
        capture = self._cv2.VideoCapture(self.index)
        if not capture.isOpened():
            raise InputError(f"camera {self.index} cannot be opened")
        try:
            start = self._clock()
            while True:
                ok, image = capture.read()
                if not ok:
                    raise InputError(f"camera {self.index} stopped delivering frames")
                yield self._clock() - start, as_frame(image[:, :, ::-1])
        finally:
            capture.release()
