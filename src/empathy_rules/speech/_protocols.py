"""The speech interface: what a recogniser and a synthesizer must offer."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from empathy_rules.errors import InputError

__all__ = ["Recognition", "Recognizer", "RecognizerStream", "SpeechUnavailable", "Synthesizer"]


class SpeechUnavailable(InputError):
    """The recogniser or voice cannot run here (a missing extra or program); says which."""


@dataclass(frozen=True)
class Recognition:
    """One recognised utterance: the words (lower case) and a confidence in [0, 1] if known."""

    utterance: str
    confidence: float | None = None


@runtime_checkable
class RecognizerStream(Protocol):
    """One utterance being heard: feed PCM16 chunks, then :meth:`finish` for the words."""

    def feed(self, pcm16: bytes) -> None:
        """Take the next chunk of little-endian signed 16-bit mono samples."""
        ...

    def finish(self) -> Recognition | None:
        """The utterance heard since the stream began (None: nothing recognisable)."""
        ...


@runtime_checkable
class Recognizer(Protocol):
    """Makes one :class:`RecognizerStream` per utterance, at the audio's sample rate."""

    def stream(self, sample_rate: float) -> RecognizerStream:
        """A fresh stream for audio at ``sample_rate`` Hz."""
        ...


@runtime_checkable
class Synthesizer(Protocol):
    """Speaks text: a mono PCM16 WAV file's bytes (at ``sample_rate`` when given)."""

    def synthesize(self, text: str, *, sample_rate: float | None = None) -> bytes:
        """The WAV bytes of ``text`` spoken."""
        ...
