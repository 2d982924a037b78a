"""Speech in and out, offline: espeak-ng speaks, PocketSphinx hears, through the PCM16 path."""

from __future__ import annotations

import importlib.util
import shutil

import numpy as np
import pytest

from empathy_rules.errors import InputError
from empathy_rules.speech import (
    EspeakSynthesizer,
    PocketSphinxRecognizer,
    Recognizer,
    SpeechUnavailable,
    Synthesizer,
    decode_pcm16,
    encode_pcm16,
    read_wav_bytes,
    resample,
    wav_bytes,
)

HAVE_ESPEAK = shutil.which("espeak-ng") is not None
HAVE_SPHINX = importlib.util.find_spec("pocketsphinx") is not None
needs_espeak = pytest.mark.skipif(not HAVE_ESPEAK, reason="espeak-ng is not on PATH")
needs_sphinx = pytest.mark.skipif(
    not HAVE_SPHINX, reason="pocketsphinx (the `speech` extra) is not installed"
)
PROFILE_RATE = 44_100.0  # the bundled device profile's microphone rate


def test_pcm16_round_trip_and_bad_bytes() -> None:
    x = np.array([0.0, 0.5, -0.5, 0.999, -1.0])
    assert np.allclose(decode_pcm16(encode_pcm16(x)), x, atol=1 / 32768)
    assert decode_pcm16(encode_pcm16([2.0]))[0] == pytest.approx(32767 / 32768)  # clipped
    with pytest.raises(InputError, match="odd number"):
        decode_pcm16(b"\x00")
    with pytest.raises(InputError, match="finite"):
        encode_pcm16([float("nan")])


def test_wav_bytes_round_trip() -> None:
    x = np.sin(np.linspace(0, 20, 800)) * 0.3
    rate, y = read_wav_bytes(wav_bytes(x, 8000))
    assert rate == 8000
    assert np.allclose(x, y, atol=1e-4)
    with pytest.raises(InputError, match="not a WAV"):
        read_wav_bytes(b"RIFF....nonsense")


@pytest.mark.parametrize(("rate", "target"), [(44_100.0, 16_000.0), (16_000.0, 44_100.0)])
def test_resample_keeps_a_tone_and_its_length(rate: float, target: float) -> None:
    t = np.arange(int(rate)) / rate  # one second of 440 Hz
    y = resample(np.sin(2 * np.pi * 440 * t), rate, target)
    assert y.size == int(target)
    spectrum = np.abs(np.fft.rfft(y[1000:-1000] * np.hanning(y.size - 2000)))
    peak = np.argmax(spectrum) * target / (y.size - 2000)
    assert peak == pytest.approx(440, abs=3)


def test_resample_removes_what_the_new_rate_cannot_hold() -> None:
    rate = 44_100.0
    t = np.arange(int(rate)) / rate
    tone = np.sin(2 * np.pi * 12_000 * t)  # above 8 kHz, the Nyquist frequency of 16 kHz
    y = resample(tone, rate, 16_000.0)
    assert np.sqrt(np.mean(y[500:-500] ** 2)) < 0.05  # not folded back as an alias


def test_resample_refuses_bad_rates() -> None:
    with pytest.raises(InputError):
        resample([0.0], 0.0, 16_000.0)
    with pytest.raises(InputError):
        resample([0.0], 16_000.0, float("inf"))


@needs_espeak
def test_espeak_speaks_a_wav_at_the_asked_rate() -> None:
    voice = EspeakSynthesizer()
    assert isinstance(voice, Synthesizer)
    rate, samples = read_wav_bytes(voice.synthesize("Hello there", sample_rate=PROFILE_RATE))
    assert rate == PROFILE_RATE
    assert samples.size > PROFILE_RATE * 0.3
    assert np.abs(samples).max() > 0.05
    with pytest.raises(InputError, match="no text"):
        voice.synthesize("   ")


def test_missing_voice_program_says_which() -> None:
    with pytest.raises(SpeechUnavailable, match="not on PATH"):
        EspeakSynthesizer(program="no-such-espeak-program")


@needs_sphinx
@needs_espeak
def test_espeak_speech_streamed_as_pcm16_chunks_is_recognised() -> None:
    """espeak-ng → the profile's 44.1 kHz → 100 ms PCM16 chunks → PocketSphinx."""
    spoken = "yes I will"
    wav = EspeakSynthesizer(speed=120).synthesize(spoken, sample_rate=PROFILE_RATE)
    rate, samples = read_wav_bytes(wav)
    pcm = encode_pcm16(samples)
    recognizer = PocketSphinxRecognizer()
    assert isinstance(recognizer, Recognizer)
    stream = recognizer.stream(rate)
    chunk = int(rate * 0.1) * 2
    for start in range(0, len(pcm), chunk):
        stream.feed(pcm[start : start + chunk])
    heard = stream.finish()
    assert heard is not None
    words = set(heard.utterance.split())
    assert len(words & {"yes", "i", "will"}) >= 2, heard
    assert heard.confidence is None or 0.0 <= heard.confidence <= 1.0
    assert stream.finish() is None  # the stream is empty afterwards


@needs_sphinx
def test_silence_is_nothing_and_overlong_audio_is_counted() -> None:
    recognizer = PocketSphinxRecognizer(max_seconds=0.5)
    stream = recognizer.stream(16_000)
    stream.feed(encode_pcm16(np.zeros(16_000)))
    assert stream.dropped_samples == 8000
    assert stream.finish() is None
    with pytest.raises(InputError, match="audio rate"):
        recognizer.stream(100.0)
