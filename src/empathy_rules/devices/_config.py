"""The compiled device profile: frozen records the feature extractors read their numbers from.

Every number here comes from a ``kind: device-profile`` YAML file (the bundled one is
``rules/default/devices/profile.yaml``); the extractors hold mechanisms only.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType

from empathy_rules.diagnostics import SourceLocation

__all__ = [
    "AUDIO_FEATURES",
    "TOUCH_FEATURES",
    "VISUAL_FEATURES",
    "AudioConfig",
    "DeviceProfile",
    "GestureRule",
    "PitchBand",
    "TouchConfig",
    "TouchSensor",
    "VideoConfig",
]

VISUAL_FEATURES: tuple[str, ...] = (
    "screen_motion",
    "brightness",
    "facing",
    "face_x",
    "face_y",
    "face_size",
    "face_motion",
    "face_jitter",
    "face_continuous_motion",
    "face_no_motion",
    "face_motion_variance",
    "face_region_motion",
    "face_brightness",
)
"""Keys of a visual feature record: the ten of paper 001 §3.2 (position split into x and y),
with "motion on the screen **or face**" and "brightness of screen **or face**" as both
whole-frame (``screen_motion``, ``brightness``) and face-region features."""

AUDIO_FEATURES: tuple[str, ...] = (
    "bpm",
    "bpm_confidence",
    "pitch",
    "pitch_mean",
    "pitch_band",
    "pitch_mode",
    "pitch_variance",
    "pitch_variance_cents",
)
"""Keys of an audio feature record (the four of paper 001 §3.2 plus per-frame pitch)."""

TOUCH_FEATURES: tuple[str, ...] = ("touch_positions",)
"""Keys a touch array adds to a step record: the positions in contact during the step."""


@dataclass(frozen=True)
class TouchSensor:
    """One pressure sensor: its id, the body position concept it sits on, its neighbours."""

    id: str
    position: str
    neighbours: tuple[str, ...] = ()


@dataclass(frozen=True)
class GestureRule:
    """One gesture class; a group of contacts is the first rule whose bounds all hold.

    ``sensors`` counts the distinct neighbouring sensors a group moved across, ``count`` its
    contacts, ``duration`` its longest contact in seconds.
    """

    gesture: str
    min_sensors: int = 1
    max_sensors: int = 1_000_000
    min_count: int = 1
    max_count: int = 1_000_000
    min_duration: float = 0.0
    max_duration: float = math.inf

    def matches(self, sensors: int, count: int, duration: float) -> bool:
        """True when a group with these measures falls in every bound of the rule."""
        return (
            self.min_sensors <= sensors <= self.max_sensors
            and self.min_count <= count <= self.max_count
            and self.min_duration <= duration <= self.max_duration
        )


@dataclass(frozen=True)
class TouchConfig:
    """Threshold processing of a pressure-sensor array (paper 000 §2.2).

    Pressures are in the sensors' own units; thresholds are heights above the tracked
    baseline. A contact starts after ``debounce`` samples above ``touch_threshold`` and ends
    after ``debounce`` samples below ``release_threshold`` (hysteresis).

    The baseline is the median of the first ``baseline_init`` samples, then a Holt linear
    trend (a level and a slope) updated every ``baseline_block`` samples from the samples
    below the release threshold: the level with time constant ``baseline_time_constant``
    seconds, the slope with ``baseline_trend_time_constant``. While a sensor is pressed
    (no sample of a block below release) the level moves along the slope only, so a rest
    level drifting under a contact is still followed and a contact never enters the
    baseline. A rest level that moved up (a re-seated sensor) shows as a sensor pressed for
    ``rest_settle`` seconds whose pressure still rises and falls by twice the touch
    threshold within one block (touches riding on a floor): the baseline restarts at that
    floor. A sensor pressed for ``max_hold`` seconds in a row is a moved rest level too.

    Every default equals the bundled profile (``rules/default/devices/profile.yaml``).
    """

    sample_rate: float = 100.0
    touch_threshold: float = 0.25
    release_threshold: float = 0.12
    debounce: int = 3
    sensors: tuple[TouchSensor, ...] = ()
    baseline_time_constant: float = 1.0
    baseline_block: int = 100
    baseline_init: int = 5
    baseline_trend_time_constant: float = 5.0
    max_hold: float = 45.0
    rest_settle: float = 3.0
    gesture_gap: float = 0.6
    gestures: tuple[GestureRule, ...] = ()

    def at_rate(self, sample_rate: float) -> TouchConfig:
        """These settings for samples at ``sample_rate`` Hz (a recording at another rate).

        The sample counts (``debounce``, ``baseline_block``, ``baseline_init``) are durations
        at ``self.sample_rate``: each is rescaled to the new rate and rounded half up to
        whole samples, at least 1; the settings in seconds stay as they are.
        """
        if sample_rate == self.sample_rate:
            return self
        scale = sample_rate / self.sample_rate

        def count(samples: int) -> int:
            return max(1, math.floor(samples * scale + 0.5))

        return replace(
            self,
            sample_rate=sample_rate,
            debounce=count(self.debounce),
            baseline_block=count(self.baseline_block),
            baseline_init=count(self.baseline_init),
        )

    @property
    def sensor_ids(self) -> tuple[str, ...]:
        """Sensor ids in row order of a samples array."""
        return tuple(s.id for s in self.sensors)

    @property
    def positions(self) -> Mapping[str, str]:
        """Sensor id → position concept."""
        return MappingProxyType({s.id: s.position for s in self.sensors})


@dataclass(frozen=True)
class PitchBand:
    """A named pitch band ``[low, high)`` in Hz for the mean pitch of the last second."""

    name: str
    low: float
    high: float


@dataclass(frozen=True)
class AudioConfig:
    """Microphone and pitch/rhythm analysis settings (paper 001 §3.2, §4.1)."""

    sample_rate: float = 44_100.0
    channels: int = 1
    min_sample_rate: float = 8_000.0
    fmin: float = 60.0
    fmax: float = 500.0
    window: float = 0.025
    hop: float = 0.01
    tracker: str = "yin"
    analysis_rate: float = 8_000.0
    candidates: int = 5
    octave_cost: float = 0.02
    octave_jump_cost: float = 0.35
    voiced_unvoiced_cost: float = 0.14
    voicing_threshold: float = 0.45
    energy_gate_db: float = -50.0
    lookahead: float = 0.15
    pitch_memory: float = 0.1
    feature_window: float = 1.0
    min_voiced_frames: int = 3
    mode_bin_cents: float = 100.0
    bands: tuple[PitchBand, ...] = (
        PitchBand("low", 0.0, 150.0),
        PitchBand("medium", 150.0, 300.0),
        PitchBand("high", 300.0, math.inf),
    )
    rhythm_window: float = 6.0
    rhythm_frame: float = 0.023
    bpm_min: float = 40.0
    bpm_max: float = 240.0
    bpm_prior: float = 120.0
    bpm_prior_octaves: float = 1.0
    rhythm_min_confidence: float = 0.35
    rhythm_peak_ratio: float = 10.0
    rhythm_double_ratio: float = 0.25
    rhythm_spread_ratio: float = 10.0
    rhythm_min_rise: float = 20.0
    rhythm_accent_hz: float = 250.0
    rhythm_accent_floor: float = 0.05
    rhythm_accent_share: float = 0.05
    rhythm_accent_ratio: float = 0.5
    rhythm_tatum_ratio: float = 1.5
    rhythm_kick_ratio: float = 0.1
    rhythm_kick_share: float = 0.6
    rhythm_band_peak_ratio: float = 12.0
    rhythm_accent_noise: float = 1.0
    rhythm_smooth: float = 0.01
    rhythm_band_min_confidence: float = 0.42
    rhythm_body_hz: float = 2000.0
    rhythm_body_leak: float = 3.0
    rhythm_body_ratio: float = 3.0
    rhythm_body_min: float = 0.1
    rhythm_beat_min: float = 58.0
    rhythm_beat_max: float = 156.0
    rhythm_own_periodicity: float = 0.1
    rhythm_whole_peak_ratio: float = 12.0
    rhythm_off_min: float = 0.05
    rhythm_off_contrast: float = 3.0
    clip_level: float = 0.999

    def band_of(self, pitch: float) -> str:
        """The band name holding ``pitch`` (the last band for anything above)."""
        for band in self.bands:
            if band.low <= pitch < band.high:
                return band.name
        return self.bands[-1].name if pitch >= self.bands[-1].low else self.bands[0].name


@dataclass(frozen=True)
class VideoConfig:
    """Camera and visual-feature settings (paper 001 §3.2, §4.1)."""

    width: int = 640
    height: int = 480
    fps: float = 10.0
    analysis_stride: int = 2
    pixel_threshold: int = 25
    face_scale: float = 0.4
    face_min_size: float = 0.12
    face_scale_factor: float = 1.1
    face_min_neighbors: int = 4
    motion_window: int = 7
    still_px: float = 1.5
    continuous_consistency: float = 0.6
    track_search: float = 0.5
    track_detect_every: int = 5
    track_gate: float = 0.35
    track_size_ratio: float = 1.3
    track_max_jump: float = 0.5
    track_lost_after: int = 3
    track_anchor: float = 0.05
    track_min_peak: float = 0.05
    track_min_texture: float = 4.0
    track_min_cutoff: float = 1.0
    track_beta: float = 0.5


@dataclass(frozen=True)
class DeviceProfile:
    """A robot's devices: touch array, microphone and camera, each optional.

    ``features`` names every feature key the profile's devices provide; ``sensors`` maps a
    touch-sensor id to its body-position concept.
    """

    name: str
    step_rate: float = 10.0
    touch: TouchConfig | None = None
    microphone: AudioConfig | None = None
    camera: VideoConfig | None = None
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)

    @property
    def features(self) -> frozenset[str]:
        """The feature names this profile's devices provide."""
        names: set[str] = set()
        if self.camera is not None:
            names.update(VISUAL_FEATURES)
        if self.microphone is not None:
            names.update(AUDIO_FEATURES)
        if self.touch is not None:
            names.update(TOUCH_FEATURES)
        return frozenset(names)

    @property
    def sensors(self) -> Mapping[str, str]:
        """Touch-sensor id → position concept (empty without a touch array)."""
        return self.touch.positions if self.touch is not None else MappingProxyType({})
