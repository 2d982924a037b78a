"""The device layer: touch sensors, microphone and camera → touch events and feature records.

Pure numpy functions inside; I/O behind small source classes (files, replays, live devices)
that can be swapped. The numbers come from a ``kind: device-profile`` knowledge file.

Names are imported on first use: reading a device profile does not load numpy.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from empathy_rules.devices._audio import (
        AudioFeatures,
        AudioStats,
        as_audio,
        audio_feature_steps,
        onset_envelope,
        pitch_summary,
        pitch_track,
        tempo,
    )
    from empathy_rules.devices._config import (
        AUDIO_FEATURES,
        TOUCH_FEATURES,
        VISUAL_FEATURES,
        AudioConfig,
        DeviceProfile,
        GestureRule,
        PitchBand,
        TouchConfig,
        TouchSensor,
        VideoConfig,
    )
    from empathy_rules.devices._sources import (
        ArrayAudioSource,
        AudioSource,
        CameraSource,
        FeatureLogSource,
        FrameSource,
        MicrophoneSource,
        TouchRecording,
        TouchReplaySource,
        VideoSource,
        WavAudio,
        read_wav,
        write_wav,
    )
    from empathy_rules.devices._streams import (
        FeatureStep,
        StepConsumer,
        StreamStats,
        TouchSource,
        default_profile,
        drive,
        feature_steps,
        recorded_feature_steps,
    )
    from empathy_rules.devices._touch import (
        Gesture,
        TouchChanges,
        TouchEvent,
        TouchTracker,
        classify_gestures,
        detect_touches,
        touches_between,
    )
    from empathy_rules.devices._video import (
        FaceBox,
        FaceDetector,
        HaarFaceDetector,
        MissingExtraError,
        VideoFeatures,
        as_frame,
    )
    from empathy_rules.devices._yin import PitchTrack, YinSettings, yin

__all__ = [
    "AUDIO_FEATURES",
    "TOUCH_FEATURES",
    "VISUAL_FEATURES",
    "ArrayAudioSource",
    "AudioConfig",
    "AudioFeatures",
    "AudioSource",
    "AudioStats",
    "CameraSource",
    "DeviceProfile",
    "FaceBox",
    "FaceDetector",
    "FeatureLogSource",
    "FeatureStep",
    "FrameSource",
    "Gesture",
    "GestureRule",
    "HaarFaceDetector",
    "MicrophoneSource",
    "MissingExtraError",
    "PitchBand",
    "PitchTrack",
    "StepConsumer",
    "StreamStats",
    "TouchChanges",
    "TouchConfig",
    "TouchEvent",
    "TouchRecording",
    "TouchReplaySource",
    "TouchSensor",
    "TouchSource",
    "TouchTracker",
    "VideoConfig",
    "VideoFeatures",
    "VideoSource",
    "WavAudio",
    "YinSettings",
    "as_audio",
    "as_frame",
    "audio_feature_steps",
    "classify_gestures",
    "default_profile",
    "detect_touches",
    "drive",
    "feature_steps",
    "onset_envelope",
    "pitch_summary",
    "pitch_track",
    "read_wav",
    "recorded_feature_steps",
    "tempo",
    "touches_between",
    "write_wav",
    "yin",
]

_WHERE: dict[str, tuple[str, str]] = {
    "AUDIO_FEATURES": ("_config", "AUDIO_FEATURES"),
    "ArrayAudioSource": ("_sources", "ArrayAudioSource"),
    "AudioConfig": ("_config", "AudioConfig"),
    "AudioFeatures": ("_audio", "AudioFeatures"),
    "AudioSource": ("_sources", "AudioSource"),
    "AudioStats": ("_audio", "AudioStats"),
    "CameraSource": ("_sources", "CameraSource"),
    "DeviceProfile": ("_config", "DeviceProfile"),
    "FaceBox": ("_video", "FaceBox"),
    "FaceDetector": ("_video", "FaceDetector"),
    "FeatureLogSource": ("_sources", "FeatureLogSource"),
    "FeatureStep": ("_streams", "FeatureStep"),
    "FrameSource": ("_sources", "FrameSource"),
    "Gesture": ("_touch", "Gesture"),
    "GestureRule": ("_config", "GestureRule"),
    "HaarFaceDetector": ("_video", "HaarFaceDetector"),
    "MicrophoneSource": ("_sources", "MicrophoneSource"),
    "MissingExtraError": ("_video", "MissingExtraError"),
    "PitchBand": ("_config", "PitchBand"),
    "PitchTrack": ("_yin", "PitchTrack"),
    "StepConsumer": ("_streams", "StepConsumer"),
    "StreamStats": ("_streams", "StreamStats"),
    "TOUCH_FEATURES": ("_config", "TOUCH_FEATURES"),
    "TouchChanges": ("_touch", "TouchChanges"),
    "TouchConfig": ("_config", "TouchConfig"),
    "TouchEvent": ("_touch", "TouchEvent"),
    "TouchRecording": ("_sources", "TouchRecording"),
    "TouchReplaySource": ("_sources", "TouchReplaySource"),
    "TouchSensor": ("_config", "TouchSensor"),
    "TouchSource": ("_streams", "TouchSource"),
    "TouchTracker": ("_touch", "TouchTracker"),
    "VISUAL_FEATURES": ("_config", "VISUAL_FEATURES"),
    "VideoConfig": ("_config", "VideoConfig"),
    "VideoFeatures": ("_video", "VideoFeatures"),
    "VideoSource": ("_sources", "VideoSource"),
    "WavAudio": ("_sources", "WavAudio"),
    "YinSettings": ("_yin", "YinSettings"),
    "as_audio": ("_audio", "as_audio"),
    "as_frame": ("_video", "as_frame"),
    "audio_feature_steps": ("_audio", "audio_feature_steps"),
    "classify_gestures": ("_touch", "classify_gestures"),
    "default_profile": ("_streams", "default_profile"),
    "detect_touches": ("_touch", "detect_touches"),
    "drive": ("_streams", "drive"),
    "feature_steps": ("_streams", "feature_steps"),
    "onset_envelope": ("_audio", "onset_envelope"),
    "pitch_summary": ("_audio", "pitch_summary"),
    "pitch_track": ("_audio", "pitch_track"),
    "read_wav": ("_sources", "read_wav"),
    "recorded_feature_steps": ("_streams", "recorded_feature_steps"),
    "tempo": ("_audio", "tempo"),
    "touches_between": ("_touch", "touches_between"),
    "write_wav": ("_sources", "write_wav"),
    "yin": ("_yin", "yin"),
}


def __getattr__(name: str) -> Any:
    where = _WHERE.get(name)
    if where is None:
        raise AttributeError(f"module 'empathy_rules.devices' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"empathy_rules.devices.{where[0]}"), where[1])
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
