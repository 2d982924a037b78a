"""Tempo on the kinds the device layer meets: metronomes with accented downbeats over other
sounds, played drum takes, and sounds with no tempo (steady tones, chords, hums, noise,
speech)."""

from __future__ import annotations

import dataclasses
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from empathy_rules.devices import AudioConfig, onset_strength, read_wav, tempo
from empathy_rules.testing import BEDS, CLICKS, drum_patterns, metronome


def _config() -> AudioConfig:
    from tests.test_devices_touch import _profile

    mic = _profile().microphone
    assert mic is not None
    return mic


def _tempi(
    x: NDArray[np.float64], rate: int, cfg: AudioConfig, every: float = 0.4
) -> list[float | None]:
    """The tempo of the full rhythm windows ending every ``every`` s from 6.2 s on."""
    env = onset_strength(x, rate, cfg)
    hop = max(1, round(cfg.hop * rate)) / rate
    size = round(cfg.rhythm_window / hop)
    ends = [round(e / hop) for e in np.arange(6.2, x.size / rate - 0.3, every)]
    return [tempo(env[:, e - size : e], 1.0 / hop, cfg)[0] for e in ends]


def _right(found: list[float | None], bpm: float) -> bool:
    return all(b is not None and abs(b / bpm - 1) <= 0.04 for b in found)


def _metronomes(seed: int, count: int) -> list[tuple[float, dict[str, object]]]:
    """Drawn metronomes: tempo 60-150, meter 1-4, any click, accent 1-3x, no bed or any."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        bpm = float(np.round(rng.uniform(60, 150), 1))
        options: dict[str, object] = {
            "meter": int(rng.choice([1, 2, 3, 4])),
            "sound": str(rng.choice(CLICKS)),
            "accent": float(rng.uniform(1, 3)),
            "bed": [None, None, *BEDS][int(rng.integers(len(BEDS) + 2))],
            "seed": int(rng.integers(1 << 30)),
            "rate": int(rng.choice([16_000, 22_050, 44_100])),
        }
        out.append((bpm, options))
    return out


def test_metronomes_over_other_sounds_keep_their_tempo() -> None:
    """Clicks, beeps, woodblocks and noise bursts with accented downbeats, alone or over a
    tone, a chord, a hum or white noise: every window within 4 % on at least 22 of 24 (95 of
    96 of another draw when written; white noise used to hide the clicks in the flux and a
    chord's beating to take the beat)."""
    cfg = _config()
    wrong = []
    for bpm, options in _metronomes(2027, 24):
        rate = options["rate"]
        assert isinstance(rate, int)
        found = _tempi(metronome(bpm, **options), rate, cfg)
        if not _right(found, bpm):
            wrong.append((bpm, options, found))
    assert len(wrong) <= 2, wrong


def test_a_tempo_is_read_at_the_level_people_tap() -> None:
    """Clicks at 170 BPM read 85 with the bundled beat range (58-156 BPM); with the range
    moved to 80-200 by the profile they read 170."""
    cfg = _config()
    x = metronome(170.0, meter=1, sound="wood")
    assert _right(_tempi(x, 22_050, cfg), 85.0)
    fast = dataclasses.replace(cfg, rhythm_beat_min=80.0, rhythm_beat_max=200.0)
    assert _right(_tempi(x, 22_050, fast), 170.0)


@pytest.mark.parametrize("rate", [16_000, 44_100])
def test_steady_sounds_have_no_tempo(rate: int) -> None:
    """Steady harmonic tones, a chord, a hum with a slow vibrato and white noise: no tempo on
    any window."""
    cfg = _config()
    n = 9 * rate
    t = np.arange(n) / rate
    sounds = {}
    for f0 in (90.0, 130.0, 150.0, 220.0, 420.0):
        phase = 2 * np.pi * f0 * t
        sounds[f"tone {f0:g}"] = 0.3 * sum((0.6**k) * np.sin((k + 1) * phase) for k in range(5))
    for bed in BEDS:  # the metronome's beds without the metronome
        sounds[bed] = metronome(100.0, bed=bed, bed_level=0.3, rate=rate) - metronome(
            100.0, rate=rate
        )
    for name, x in sounds.items():
        found = _tempi(np.asarray(x), rate, cfg, every=0.2)
        assert all(b is None for b in found), (name, found)


VOICES = {
    "en": "The little robot listens to you every day. It asks how you feel, and it waits "
    "for your answer before it says anything else. Then it tells you a short story.",
    "de": "Der kleine Roboter hört dir jeden Tag zu. Er fragt, wie es dir geht, und wartet "
    "auf deine Antwort, bevor er etwas anderes sagt.",
    "fr": "Le petit robot t'écoute chaque jour. Il te demande comment tu vas, puis il attend "
    "ta réponse avant de dire autre chose.",
    "es": "El pequeño robot te escucha cada día. Te pregunta cómo estás y espera tu "
    "respuesta antes de decir otra cosa.",
}


@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="espeak-ng is not installed")
def test_speech_has_no_tempo(tmp_path: Path) -> None:
    """espeak-ng voices saying a few sentences (8-10 s): a tempo on at most 2 % of the full
    windows (none when written)."""
    cfg = _config()
    windows = with_tempo = 0
    for i, (voice, text) in enumerate(VOICES.items()):
        path = tmp_path / f"u{i}.wav"
        subprocess.run(
            ["espeak-ng", "-v", voice, "-s", "120", "-w", str(path), text], check=True, timeout=60
        )
        wav = read_wav(path)
        x, rate = wav.samples, round(wav.sample_rate)
        assert x.size >= 7 * rate, x.size / rate
        found = _tempi(x, rate, cfg, every=0.2)
        windows += len(found)
        with_tempo += sum(b is not None for b in found)
    assert windows > 0 and with_tempo <= 0.02 * windows, (with_tempo, windows)


@pytest.mark.slow
def test_played_takes_mostly_read_the_beat() -> None:
    """Every other played-sounding take of the held-out half (never tuned on): at most 12 %
    wrong on any window (13 of all 180 when written; 36 before the beat range, the fallback
    from the accents and the quiet snare's contrast; librosa's beat_track 76)."""
    cfg = _config()
    cases = [p for p in drum_patterns("held") if p.take][::2]
    wrong = [p.name for p in cases if not _right(_tempi(p.signal(22_050), 22_050, cfg), p.bpm)]
    assert len(wrong) <= math.floor(0.12 * len(cases)), wrong
