"""Full feature records for simulated players, consistent with what the trees read."""

from __future__ import annotations

import math
from typing import Any, Protocol

__all__ = ["PitchBands", "feature_record"]


class PitchBands(Protocol):
    """Anything that names the pitch band of a mean pitch (a device profile's audio settings)."""

    def band_of(self, pitch: float) -> str:
        """The band name holding ``pitch``."""
        ...


def _default_bands() -> PitchBands:
    from empathy_rules.devices import AudioConfig  # noqa: PLC0415 - only when none is given

    return AudioConfig()


def feature_record(
    facing: bool,
    pitch_variance: float,
    motion_variance: float,
    pitch_mean: float,
    audio: PitchBands | None = None,
    face_x: float = 0.5,
) -> dict[str, Any]:
    """A record with every device key, consistent with facing, P and M; the pitch band is
    ``audio.band_of`` (a device profile's; default: the device layer's bands, 150/300 Hz)."""
    motion = math.sqrt(motion_variance)
    band = (audio or _default_bands()).band_of(pitch_mean)
    return {
        "screen_motion": motion, "brightness": 0.5, "facing": facing, "face_x": face_x,
        "face_y": 0.5, "face_motion": motion, "face_jitter": min(1.0, motion_variance / 10.0),
        "face_continuous_motion": 1.0 if motion > 0.45 else 0.0,
        "face_no_motion": 1.0 if motion_variance <= 0.2 else 0.0,
        "face_motion_variance": motion_variance, "bpm": None, "pitch_mean": pitch_mean,
        "pitch_band": band, "pitch_mode": round(pitch_mean), "pitch_variance": pitch_variance,
    }  # fmt: skip
