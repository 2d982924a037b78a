"""PCM16 and WAV in memory, and a band-limited resampler (numpy only)."""

from __future__ import annotations

import io
import math
import wave

import numpy as np
from numpy.typing import ArrayLike, NDArray

from empathy_rules.errors import InputError

__all__ = ["decode_pcm16", "encode_pcm16", "read_wav_bytes", "resample", "wav_bytes"]

_ZEROS_EACH_SIDE = 16
"""Zero crossings of the windowed-sinc kernel on each side (its length in output periods)."""
_BLOCK = 4096


def decode_pcm16(data: bytes) -> NDArray[np.float64]:
    """Little-endian signed 16-bit samples → floats in [-1, 1)."""
    if len(data) % 2:
        raise InputError(f"PCM16 data has an odd number of bytes ({len(data)})")
    return np.frombuffer(data, dtype="<i2").astype(np.float64) / 32768.0


def encode_pcm16(samples: ArrayLike) -> bytes:
    """Floats in [-1, 1] → little-endian signed 16-bit samples (clipped, rounded)."""
    x = np.asarray(samples, dtype=np.float64)
    if not np.all(np.isfinite(x)):
        raise InputError("audio samples must be finite to encode as PCM16")
    return np.clip(np.round(x * 32768.0), -32768, 32767).astype("<i2").tobytes()


def resample(samples: ArrayLike, rate: float, target: float) -> NDArray[np.float64]:
    """``samples`` at ``rate`` Hz as samples at ``target`` Hz (windowed-sinc interpolation,
    low-passed below the lower of the two Nyquist frequencies, so downsampling does not alias)."""
    x = np.asarray(samples, dtype=np.float64)
    for name, value in (("rate", rate), ("target", target)):
        if not (math.isfinite(value) and value > 0):
            raise InputError(f"resample {name} must be a positive number of Hz, not {value}")
    if rate == target or x.size == 0:
        return x.copy()
    ratio = target / rate
    cutoff = 0.5 * min(1.0, ratio) * 0.97  # cycles per input sample
    half = math.ceil(_ZEROS_EACH_SIDE / (2.0 * cutoff))
    count = math.floor(x.size * ratio)
    padded = np.concatenate([np.zeros(half), x, np.zeros(half + 1)])
    out = np.empty(count)
    offsets = np.arange(-half + 1, half + 1)
    for start in range(0, count, _BLOCK):
        where = np.arange(start, min(count, start + _BLOCK)) / ratio
        base = np.floor(where).astype(np.int64)
        taps = base[:, None] + offsets[None, :]
        distance = where[:, None] - taps
        window = 0.5 + 0.5 * np.cos(np.pi * np.clip(distance / half, -1.0, 1.0))
        kernel = 2.0 * cutoff * np.sinc(2.0 * cutoff * distance) * window
        out[start : start + where.size] = (padded[taps + half] * kernel).sum(axis=1)
    return out


def wav_bytes(samples: ArrayLike, rate: float) -> bytes:
    """A mono PCM16 WAV file of float ``samples`` at ``rate`` Hz, in memory."""
    buffer = io.BytesIO()
    with wave.open(buffer, "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(round(rate))
        out.writeframes(encode_pcm16(samples))
    return buffer.getvalue()


def read_wav_bytes(data: bytes) -> tuple[float, NDArray[np.float64]]:
    """``(rate, mono float samples)`` of PCM16 WAV bytes (channels averaged)."""
    try:
        with wave.open(io.BytesIO(data), "rb") as source:
            rate, width = source.getframerate(), source.getsampwidth()
            channels, frames = source.getnchannels(), source.readframes(source.getnframes())
    except (wave.Error, EOFError) as exc:
        raise InputError(f"not a WAV file: {exc}") from None
    if width != 2:
        raise InputError(f"a WAV of {8 * width}-bit samples; only 16-bit PCM is read")
    x = decode_pcm16(frames[: len(frames) - len(frames) % (2 * channels)])
    return float(rate), x.reshape(-1, channels).mean(axis=1)
