"""Touch events of a recording (``.npz``) for ``features``, ``respond`` and ``chat``.

A recording's contacts, each with its sensor, position, onset and duration (seconds from the
recording's start), peak (pressure above baseline, sensor units) and the gesture its group
was classified as (the profile's gesture rules: TAP, PAT, STROKE, HOLD; TOUCH for none).
``write_events`` saves them as an ``.npz`` of parallel 1-D arrays under the same names.
"""

from __future__ import annotations

import argparse
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from empathy_rules.devices import (
    DeviceProfile,
    TouchRecording,
    classify_gestures,
    detect_touches,
)
from empathy_rules.dialogue import Touch
from empathy_rules.errors import InputError

__all__ = [
    "EVENT_KEYS",
    "RecordedTouch",
    "add_touch_recording_option",
    "read_touch_recording",
    "touch_profile",
    "write_events",
]

EVENT_KEYS = ("sensor", "position", "onset", "duration", "peak", "gesture")
"""The arrays of an events ``.npz`` (and the keys of each JSON event), in this order."""


@dataclass(frozen=True)
class RecordedTouch:
    """One contact of a touch recording, with the gesture of its group."""

    sensor: str
    position: str
    onset: float
    duration: float
    peak: float
    gesture: str

    def to_json(self) -> dict[str, Any]:
        """The JSON shape: every field, times in seconds rounded to the microsecond."""
        record = asdict(self)
        for key in ("onset", "duration", "peak"):
            record[key] = round(float(record[key]), 6)
        return record

    def text(self) -> str:
        """``HEAD 0.50+0.70s peak 0.8 STROKE``."""
        return (
            f"{self.position} {self.onset:.2f}+{self.duration:.2f}s "
            f"peak {self.peak:.3g} {self.gesture}"
        )

    def as_touch(self, start: float) -> Touch:
        """The engine's Touch, its onset on a clock where the recording began at ``start``."""
        return Touch(
            self.position.lower(),
            onset=start + self.onset,
            duration=self.duration,
            pressure=self.peak,
            gesture=self.gesture,
        )


def touch_profile(profiles: Any, name: str | None = None) -> DeviceProfile:
    """The device profile ``name`` (default: ``default``, else the only one with touch)."""
    if name is not None or "default" in profiles:
        found = profiles.get(name or "default")
        if isinstance(found, DeviceProfile):
            return found
        raise InputError(f"no device profile `{name}`; the rule set has: {', '.join(profiles)}")
    touching = [p for p in profiles.values() if getattr(p, "touch", None) is not None]
    if len(touching) != 1:
        raise InputError("the rule set has no single device profile with touch sensors")
    profile: DeviceProfile = touching[0]
    return profile


def read_touch_recording(
    path: str | os.PathLike[str], profile: DeviceProfile
) -> list[RecordedTouch]:
    """The contacts of the recording at ``path`` read with ``profile``'s touch settings."""
    config = profile.touch
    if config is None:
        raise InputError(f"device profile `{profile.name}` has no touch sensors")
    recording = TouchRecording.load(path)
    if recording.sensors != config.sensor_ids:
        raise InputError(
            f"{os.fspath(path)}: sensors {', '.join(recording.sensors)} do not match "
            f"profile `{profile.name}` ({', '.join(config.sensor_ids)})"
        )
    events = detect_touches(recording.samples, config, sample_rate=recording.rate)
    gesture_of: dict[int, str] = {}
    for gesture in classify_gestures(events, config):
        for event in gesture.events:
            gesture_of[id(event)] = gesture.gesture
    return [
        RecordedTouch(
            e.sensor, e.position, e.onset, e.duration, e.peak, gesture_of.get(id(e), "TOUCH")
        )
        for e in events
    ]


def write_events(events: list[RecordedTouch], target: str | os.PathLike[str]) -> None:
    """Save ``events`` as an ``.npz`` of the arrays :data:`EVENT_KEYS`."""
    columns: dict[str, Any] = {
        "sensor": np.array([e.sensor for e in events], dtype=str),
        "position": np.array([e.position for e in events], dtype=str),
        "onset": np.array([e.onset for e in events], dtype=np.float64),
        "duration": np.array([e.duration for e in events], dtype=np.float64),
        "peak": np.array([e.peak for e in events], dtype=np.float64),
        "gesture": np.array([e.gesture for e in events], dtype=str),
    }
    try:
        with Path(target).open("wb") as stream:
            np.savez(stream, **columns)
    except OSError as exc:
        raise InputError(f"cannot write the touch events to {target}: {exc.strerror}") from None


def add_touch_recording_option(parser: argparse.ArgumentParser) -> None:
    """``--touch-recording FILE.npz``: touches from a recorded sensor array."""
    parser.add_argument(
        "--touch-recording",
        metavar="FILE.npz",
        default=None,
        help="touches from a touch recording (.npz: samples, rate, sensors; its t = 0 is "
        "when the first question is asked); those in a question's answer window count",
    )
