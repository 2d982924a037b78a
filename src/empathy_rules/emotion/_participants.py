"""Simulated participants for the emotion games: scripted and seeded stochastic feature streams.

A participant is an iterator of feature records with the device layer's keys (paper 001 §3.2),
so it can stand in for a camera and a microphone in a game or a test. Same seed, same stream,
to the byte.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np

from empathy_rules.devices import AudioConfig
from empathy_rules.emotion._games import ParticipantProfile
from empathy_rules.emotion._records import feature_record
from empathy_rules.errors import InputError

__all__ = ["FEATURE_KEYS", "ScriptedParticipant", "StochasticParticipant"]

FEATURE_KEYS: tuple[str, ...] = (
    "screen_motion", "brightness", "facing", "face_x", "face_y", "face_motion", "face_jitter",
    "face_continuous_motion", "face_no_motion", "face_motion_variance",
    "bpm", "pitch_mean", "pitch_band", "pitch_mode", "pitch_variance",
)  # fmt: skip
"""The keys of every record a simulated participant yields (the agreed device vocabulary)."""

_NEUTRAL: Mapping[str, Any] = {
    "screen_motion": 0.0, "brightness": 0.5, "facing": True, "face_x": 0.5, "face_y": 0.5,
    "face_motion": 0.0, "face_jitter": 0.0, "face_continuous_motion": 0.0,
    "face_no_motion": 1.0, "face_motion_variance": 0.0, "bpm": None, "pitch_mean": 0.0,
    "pitch_band": "low", "pitch_mode": 0.0, "pitch_variance": 0.0,
}  # fmt: skip


_BANDS = AudioConfig()
"""The device layer's pitch bands when no profile is given (the bundled profile's 150/300 Hz)."""


def _record(
    facing: bool,
    pitch_variance: float,
    motion_variance: float,
    pitch_mean: float,
    face_x: float,
    audio: AudioConfig = _BANDS,
) -> dict[str, Any]:
    """A full feature record consistent with the three quantities the trees read."""
    return feature_record(facing, pitch_variance, motion_variance, pitch_mean, audio, face_x)


class ScriptedParticipant:
    """Replays given feature records, or a facing pattern with fixed variances.

    ``records`` are yielded in order (merged over neutral defaults for missing keys); with
    ``loop`` the script repeats forever, otherwise the stream ends after the last record.
    """

    def __init__(self, records: Sequence[Mapping[str, Any]], *, loop: bool = False) -> None:
        if not records:
            raise InputError("a scripted participant needs at least one record")
        self._records = [dict(_NEUTRAL) | dict(r) for r in records]
        self.loop = loop

    @classmethod
    def pattern(
        cls,
        *,
        pitch_variance: float,
        motion_variance: float,
        facing: str = "1",
        loop: bool = True,
    ) -> ScriptedParticipant:
        """A participant with constant variances facing by ``facing`` ("1" faces, "0" not)."""
        if not facing or set(facing) - {"0", "1"}:
            raise InputError(f"a facing pattern is a string of 0 and 1, got {facing!r}")
        records = [_record(c == "1", pitch_variance, motion_variance, 180.0, 0.5) for c in facing]
        return cls(records, loop=loop)

    def __iter__(self) -> Iterator[dict[str, Any]]:
        while True:
            for record in self._records:
                yield dict(record)
            if not self.loop:
                return


class StochasticParticipant:
    """A seeded participant whose variances wander log-normally around a profile's values.

    ``log x_t = log x + rho * (log x_{t-1} - log x) + sqrt(1 - rho^2) * spread * z_t`` for the
    pitch and motion variances (``rho`` is the profile's persistence); facing holds with
    probability ``persistence`` and is otherwise redrawn with probability ``facing``. The
    pitch band of each record is ``audio``'s (a device profile's ``audio``; default: the
    device layer's bands).
    """

    def __init__(
        self, profile: ParticipantProfile, *, seed: int, audio: AudioConfig | None = None
    ) -> None:
        if not isinstance(profile, ParticipantProfile):
            raise InputError(f"expected a ParticipantProfile, got {type(profile).__name__}")
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise InputError(f"a seed is a whole number >= 0, got {seed!r}")
        self.profile = profile
        self.seed = seed
        self.audio = _BANDS if audio is None else audio

    def __iter__(self) -> Iterator[dict[str, Any]]:
        p = self.profile
        rng = np.random.Generator(np.random.PCG64(self.seed))
        rho = p.persistence
        kick = math.sqrt(1.0 - rho * rho) * p.spread
        mu_p, mu_m = math.log(p.pitch_variance), math.log(p.motion_variance)
        z = rng.standard_normal(2)
        log_p, log_m = mu_p + p.spread * float(z[0]), mu_m + p.spread * float(z[1])
        facing = bool(rng.random() < p.facing)
        while True:
            draws = rng.random(2)
            z = rng.standard_normal(3)
            if draws[0] >= rho:
                facing = bool(draws[1] < p.facing)
            log_p = mu_p + rho * (log_p - mu_p) + kick * float(z[0])
            log_m = mu_m + rho * (log_m - mu_m) + kick * float(z[1])
            pitch_mean = 180.0 + 20.0 * float(z[2])
            yield _record(facing, math.exp(log_p), math.exp(log_m), pitch_mean, 0.5, self.audio)
