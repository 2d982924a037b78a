"""Speech in and out, offline: a :class:`Recognizer` turns PCM16 audio into utterances and a
:class:`Synthesizer` turns text into a WAV file.

Two small protocols so a lab can plug in another recogniser or voice; two implementations:

* :class:`PocketSphinxRecognizer` — CMU PocketSphinx with the English model its wheel ships
  (the optional extra ``speech``: ``pip install 'empathy-rules[speech]'``);
* :class:`EspeakSynthesizer` — the ``espeak-ng`` program (a Debian package) found on PATH.

Robots that do their own recognition send text and need neither.
"""

from __future__ import annotations

from empathy_rules.speech._espeak import EspeakSynthesizer
from empathy_rules.speech._pcm import (
    decode_pcm16,
    encode_pcm16,
    read_wav_bytes,
    resample,
    wav_bytes,
)
from empathy_rules.speech._protocols import (
    Recognition,
    Recognizer,
    RecognizerStream,
    SpeechUnavailable,
    Synthesizer,
)
from empathy_rules.speech._sphinx import PocketSphinxRecognizer

__all__ = [
    "EspeakSynthesizer",
    "PocketSphinxRecognizer",
    "Recognition",
    "Recognizer",
    "RecognizerStream",
    "SpeechUnavailable",
    "Synthesizer",
    "decode_pcm16",
    "encode_pcm16",
    "read_wav_bytes",
    "resample",
    "wav_bytes",
]
