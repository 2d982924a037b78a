"""Synthesized speech with the ``espeak-ng`` program (offline; a Debian package)."""

from __future__ import annotations

import shutil
import subprocess

from empathy_rules.errors import InputError
from empathy_rules.speech._pcm import read_wav_bytes, resample, wav_bytes
from empathy_rules.speech._protocols import SpeechUnavailable

__all__ = ["EspeakSynthesizer"]

_MAX_TEXT = 2000


class EspeakSynthesizer:
    """Speaks with ``espeak-ng`` (``voice`` and ``speed`` in words per minute as it takes them).

    The program is looked up on PATH when the synthesizer is made; without it the constructor
    raises :class:`SpeechUnavailable`. ``timeout`` bounds one synthesis in seconds.
    """

    def __init__(
        self,
        *,
        voice: str = "en-us",
        speed: int = 150,
        program: str = "espeak-ng",
        timeout: float = 20.0,
    ) -> None:
        found = shutil.which(program)
        if found is None:
            raise SpeechUnavailable(
                f"`{program}` is not on PATH: install it (Debian: apt-get install espeak-ng)"
            )
        if not 80 <= speed <= 450:
            raise InputError(f"espeak-ng speed is 80..450 words per minute, not {speed}")
        self.program = found
        self.voice = voice
        self.speed = speed
        self.timeout = timeout

    def synthesize(self, text: str, *, sample_rate: float | None = None) -> bytes:
        """The WAV bytes of ``text`` (espeak-ng's own 22,050 Hz unless ``sample_rate``)."""
        if not isinstance(text, str) or not text.strip():
            raise InputError("there is no text to speak")
        if len(text) > _MAX_TEXT:
            raise InputError(f"text to speak is over {_MAX_TEXT} characters")
        try:
            done = subprocess.run(
                [self.program, "--stdout", "-v", self.voice, "-s", str(self.speed), "--", text],
                capture_output=True,
                timeout=self.timeout,
                check=False,
            )
        except (OSError, subprocess.TimeoutExpired) as exc:
            raise SpeechUnavailable(f"espeak-ng did not speak: {exc}") from None
        if done.returncode != 0 or not done.stdout:
            message = done.stderr.decode("utf-8", "replace").strip() or f"exit {done.returncode}"
            raise SpeechUnavailable(f"espeak-ng did not speak: {message}")
        if sample_rate is None:
            return done.stdout
        rate, samples = read_wav_bytes(done.stdout)
        return wav_bytes(resample(samples, rate, sample_rate), sample_rate)
