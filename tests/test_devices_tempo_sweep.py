"""Tempo on drum patterns of many kinds: the beat, not the hi-hats' tatum."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import NDArray

from empathy_rules.devices import AudioConfig, onset_strength, tempo
from empathy_rules.testing import GROOVES, TAKE_KITS, drum_kit, drum_patterns, drum_take

RATE = 22_050


def _config() -> AudioConfig:
    from tests.test_devices_touch import _profile

    mic = _profile().microphone
    assert mic is not None
    return mic


def _tempi(x: NDArray[np.float64], cfg: AudioConfig) -> list[float | None]:
    """The tempo of the rhythm windows ending at 6.2, 6.6, … 8.6 s."""
    env = onset_strength(x, RATE, cfg)
    hop = max(1, round(cfg.hop * RATE)) / RATE
    size = round(cfg.rhythm_window / hop)
    ends = [round(e / hop) for e in np.arange(6.2, 9.0, 0.4)]
    return [tempo(env[:, e - size : e], 1.0 / hop, cfg)[0] for e in ends]


def _right(found: list[float | None], bpm: float) -> bool:
    return all(b is not None and abs(b / bpm - 1) <= 0.04 for b in found)


@pytest.mark.parametrize("kit", ["synth", "acoustic"])
@pytest.mark.parametrize("bpm", [80.0, 95.0, 110.0, 125.0])
@pytest.mark.parametrize("snare", [1.0, 3.0])
def test_straight_eighth_hats_as_strong_as_the_drums_are_the_tatum(
    kit: str, bpm: float, snare: float
) -> None:
    """Hi-hats on every eighth note, as strong in spectral flux as the kick and snare, used to
    read twice the tempo: the kick and snare in the accent band mark the beat."""
    found = _tempi(drum_kit(bpm, snare, 0.0, hats=4.0, kit=kit), _config())
    assert _right(found, bpm), found


def test_the_flux_alone_still_gives_a_tempo() -> None:
    """The one-row envelope (``onset_envelope``) is still read: no accent band, no choice."""
    cfg = _config()
    env = onset_strength(drum_kit(100.0, 1.0, None), RATE, cfg)
    hop = max(1, round(cfg.hop * RATE)) / RATE
    bpm, _ = tempo(env[0, -round(cfg.rhythm_window / hop) :], 1.0 / hop, cfg)
    assert bpm is not None and bpm == pytest.approx(100.0, rel=0.04)


def test_drums_in_noise_keep_their_tempo() -> None:
    """White noise at 20 dB raises the flux's floor above a tenth of its peak; the onsets
    still stand far above the floor's spread."""
    cfg = _config()
    for bpm in (70.0, 100.0, 130.0):
        found = _tempi(drum_kit(bpm, 1.0, 1 / 3, noise_db=20.0, seed=3), cfg)
        assert _right(found, bpm), (bpm, found)


@pytest.mark.parametrize("kit", ["synth", "acoustic"])
@pytest.mark.parametrize("swing", [None, 1 / 3])
def test_drums_at_6_db_snr_keep_their_tempo(kit: str, swing: float | None) -> None:
    """At 6 dB the noise hides the flux's onsets; the kick's and snare's rises below the
    accent band's edge still stand out, and their pulse is the tempo."""
    cfg = _config()
    for bpm in (70.0, 100.0, 130.0):
        found = _tempi(drum_kit(bpm, 1.0, swing, kit=kit, noise_db=6.0, seed=3), cfg)
        assert _right(found, bpm), (bpm, found)


def test_noise_alone_has_no_tempo() -> None:
    rng = np.random.default_rng(5)
    found = _tempi(0.1 * rng.standard_normal(9 * RATE), _config())
    assert all(b is None for b in found), found


@pytest.mark.slow
def test_the_held_out_drum_sweep_mostly_reads_the_beat() -> None:
    """Every other case of the sweep's held-out half (never tuned on): at most 15 % of the
    patterns wrong on any window (10 of these 104 and 20 of the whole half's 208 now; 20 and
    46 before the beat range, the fallback from the accents and the quiet snare's contrast;
    the flux alone got 149 of 208). ``benchmarks/devices.py`` runs the whole sweep, by class."""
    cfg = _config()
    cases = [p for p in drum_patterns("held") if not p.take][::2]
    wrong = [p.name for p in cases if not _right(_tempi(p.signal(RATE), cfg), p.bpm)]
    assert len(wrong) <= math.floor(0.15 * len(cases)), wrong


def test_the_sweep_is_split_once_and_covers_its_kinds() -> None:
    every = drum_patterns()
    tune, held = drum_patterns("tune"), drum_patterns("held")
    assert {p.name for p in tune} | {p.name for p in held} == {p.name for p in every}
    assert not {p.name for p in tune} & {p.name for p in held}
    assert {p.kind for p in held} == {p.kind for p in every}
    assert all(60.0 <= p.bpm <= 150.0 for p in every)
    assert {p.options["kit"] for p in held} == {"synth", "acoustic", "electronic"} | set(TAKE_KITS)
    assert all(p.held_out for p in every if p.take)  # the played-sounding takes: never tuned on
    assert {p.kind for p in every if p.take} == {f"take_{g}" for g in GROOVES}


def test_a_take_is_deterministic_and_its_drift_and_timing_are_bounded() -> None:
    """Same seed, same audio, another seed other audio; the hits fall on the groove."""
    a = drum_take(100.0, groove="rock", seed=4, drift=0.01)
    assert np.array_equal(a, drum_take(100.0, groove="rock", seed=4, drift=0.01))
    assert not np.array_equal(a, drum_take(100.0, groove="rock", seed=5, drift=0.01))
    assert a.shape == (9 * RATE,) and float(np.abs(a).max()) == pytest.approx(0.4)
    env = onset_strength(drum_take(100.0, groove="sparse", humanise=0.0, hats=0.0), RATE, _config())
    hop = max(1, round(_config().hop * RATE)) / RATE
    kicks = np.flatnonzero(env[2] > 0.2 * env[2].max()) * hop
    gaps = np.diff(kicks[np.diff(kicks, prepend=-1.0) > 0.1])
    assert np.allclose(gaps, 0.6, atol=0.03), gaps  # a kick or snare on every beat
