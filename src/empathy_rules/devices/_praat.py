"""Praat's pitch tracker as an optional backend (``pitch: {tracker: praat}``; the ``praat`` extra).

Praat's "To Pitch (ac)" (Boersma 1993) through praat-parselmouth, with the profile's
``fmin``, ``fmax``, ``hop`` and path costs, so a study can be reproduced with the numbers of
the tool the field trusts. Praat's path finder looks at the whole sound, so this stream
decides every frame at ``finish``: records come out then, with the same keys as ours.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from empathy_rules.devices._config import AudioConfig
from empathy_rules.devices._yin import PitchTrack
from empathy_rules.errors import MissingExtraError

__all__ = ["PraatStream"]


def _parselmouth() -> Any:
    try:
        import parselmouth  # noqa: PLC0415  (optional extra)
    except ImportError:
        raise MissingExtraError("the praat pitch tracker", "praat-parselmouth", "praat") from None
    return parselmouth


class PraatStream:
    """Collects samples; ``finish`` runs Praat on them (the same interface as PitchStream)."""

    def __init__(self, config: AudioConfig, sample_rate: float, *, t0: float = 0.0) -> None:
        self._pm = _parselmouth()
        self.config = config
        self.sample_rate = float(sample_rate)
        self.t0 = float(t0)
        self._parts: list[NDArray[np.float64]] = []

    @property
    def next_time(self) -> float:
        """No frame is decided before ``finish``."""
        return -math.inf

    def feed(self, samples: NDArray[np.float64]) -> PitchTrack:
        """Keep the samples; nothing is decided yet."""
        self._parts.append(np.array(samples, dtype=np.float64))
        return PitchTrack.empty()

    def finish(self) -> PitchTrack:
        """Praat's pitch of everything fed, on Praat's frame times."""
        x = np.concatenate(self._parts) if self._parts else np.zeros(0)
        self._parts = []
        cfg = self.config
        if x.size < 3.0 * self.sample_rate / cfg.fmin:  # Praat needs three periods of fmin
            return PitchTrack.empty()
        pitch = self._pm.Sound(x, self.sample_rate).to_pitch_ac(
            time_step=cfg.hop,
            pitch_floor=cfg.fmin,
            pitch_ceiling=cfg.fmax,
            voicing_threshold=cfg.voicing_threshold,
            octave_cost=cfg.octave_cost,
            octave_jump_cost=cfg.octave_jump_cost,
            voiced_unvoiced_cost=cfg.voiced_unvoiced_cost,
        )
        times = np.asarray(pitch.xs(), dtype=np.float64)
        f0 = np.asarray(pitch.selected_array["frequency"], dtype=np.float64)
        strength = np.asarray(pitch.selected_array["strength"], dtype=np.float64)
        voiced = f0 > 0
        centre = np.clip(np.round(times * self.sample_rate).astype(np.int64), 0, x.size - 1)
        rms = np.sqrt(np.maximum(x[centre] ** 2, 1e-20))
        return PitchTrack(
            self.t0 + times,
            np.where(voiced, f0, 0.0),
            voiced,
            np.where(voiced, 1.0 - strength, 1.0),
            20.0 * np.log10(rms),
            f0,
        )
