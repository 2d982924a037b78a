"""Offline recognition with CMU PocketSphinx and the US English model its wheel ships."""

from __future__ import annotations

import math
import threading
from typing import Any

import numpy as np

from empathy_rules.errors import InputError
from empathy_rules.speech._pcm import decode_pcm16, encode_pcm16, resample
from empathy_rules.speech._protocols import Recognition, SpeechUnavailable

__all__ = ["PocketSphinxRecognizer"]

MODEL_RATE = 16_000.0
"""The sample rate of the bundled acoustic model."""


def _decoder_class() -> Any:
    try:
        from pocketsphinx import Decoder  # noqa: PLC0415 - an optional extra
    except ImportError:
        raise SpeechUnavailable(
            "speech recognition needs the optional extra `speech` "
            "(pip install 'empathy-rules[speech]')"
        ) from None
    return Decoder


class PocketSphinxRecognizer:
    """Recognises utterances with PocketSphinx (``decoders`` of them, made on first use).

    A decoder takes about a second to load, so they are kept and shared: one utterance
    decodes at a time on each, under a lock (call :meth:`RecognizerStream.finish` from a worker
    thread in an event loop). ``max_seconds`` bounds the audio one utterance may hold; more is
    dropped and counted in ``dropped_samples``. Audio whose loudest 100 ms stays below
    ``silence_db`` (dBFS) is silence: nothing is recognised in it (the decoder would guess).
    """

    def __init__(
        self,
        *,
        decoders: int = 1,
        max_seconds: float = 30.0,
        silence_db: float = -50.0,
        **config: Any,
    ) -> None:
        self._decoder = _decoder_class()
        if decoders < 1:
            raise InputError(f"decoders must be at least 1, not {decoders}")
        if not (math.isfinite(max_seconds) and max_seconds > 0):
            raise InputError(f"max_seconds must be positive, not {max_seconds}")
        self.max_seconds = float(max_seconds)
        self.silence_db = float(silence_db)
        self._config = {"samprate": int(MODEL_RATE), "logfn": "/dev/null", **config}
        self._pool: list[Any] = []
        self._free = threading.Semaphore(decoders)
        self._lock = threading.Lock()
        self._made = 0
        self._limit = decoders

    def stream(self, sample_rate: float) -> _SphinxStream:
        """A stream for one utterance of PCM16 audio at ``sample_rate`` Hz."""
        if not (math.isfinite(sample_rate) and 8000 <= sample_rate <= 192_000):
            raise InputError(f"audio rate must be 8000..192000 Hz, not {sample_rate}")
        return _SphinxStream(self, float(sample_rate))

    def recognise(self, samples: np.ndarray[Any, Any], sample_rate: float) -> Recognition | None:
        """The words in float ``samples`` at ``sample_rate`` (resampled to the model's rate)."""
        audio = resample(samples, sample_rate, MODEL_RATE)
        if audio.size < MODEL_RATE * 0.1 or _loudest_db(audio) < self.silence_db:
            return None
        pad = np.zeros(int(MODEL_RATE * 0.25))
        pcm = encode_pcm16(np.concatenate([pad, np.clip(audio, -1.0, 1.0), pad]))
        self._free.acquire()
        try:
            decoder = self._take()
            try:
                decoder.start_utt()
                decoder.process_raw(pcm, False, True)
                decoder.end_utt()
                hyp = decoder.hyp()
            finally:
                with self._lock:
                    self._pool.append(decoder)
        finally:
            self._free.release()
        words = "" if hyp is None else " ".join(str(hyp.hypstr).split())
        if not words:
            return None
        prob = float(getattr(hyp, "prob", math.nan))
        return Recognition(words, min(1.0, max(0.0, prob)) if math.isfinite(prob) else None)

    def _take(self) -> Any:
        with self._lock:
            if self._pool:
                return self._pool.pop()
            self._made += 1
        return self._decoder(**self._config)


def _loudest_db(audio: np.ndarray[Any, Any]) -> float:
    """The level of the loudest 100 ms block, in dB below full scale."""
    block = int(MODEL_RATE * 0.1)
    usable = audio[: audio.size - audio.size % block].reshape(-1, block)
    power = float(np.max(np.mean(usable**2, axis=1))) if usable.size else 0.0
    return 10.0 * math.log10(power) if power > 0 else -math.inf


class _SphinxStream:
    """One utterance's audio, buffered (bounded) and decoded when it finishes."""

    def __init__(self, owner: PocketSphinxRecognizer, rate: float) -> None:
        self._owner = owner
        self._rate = rate
        self._chunks: list[np.ndarray[Any, Any]] = []
        self._held = 0
        self._limit = int(owner.max_seconds * rate)
        self.dropped_samples = 0

    def feed(self, pcm16: bytes) -> None:
        """Take the next PCM16 chunk (beyond ``max_seconds`` it is counted and dropped)."""
        samples = decode_pcm16(pcm16)
        room = self._limit - self._held
        if samples.size > room:
            self.dropped_samples += samples.size - max(room, 0)
            samples = samples[: max(room, 0)]
        if samples.size:
            self._chunks.append(samples)
            self._held += samples.size

    def finish(self) -> Recognition | None:
        """Decode everything fed so far; the stream is empty afterwards."""
        chunks, self._chunks, self._held = self._chunks, [], 0
        if not chunks:
            return None
        return self._owner.recognise(np.concatenate(chunks), self._rate)
