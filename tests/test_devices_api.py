"""The public surface of the device layer changes only on purpose."""

from __future__ import annotations

from empathy_rules import devices


def test_public_names_are_pinned() -> None:
    assert sorted(devices.__all__) == sorted(
        [
            "KINDS", "PROFILES",
            "AUDIO_FEATURES", "TOUCH_FEATURES", "VISUAL_FEATURES", "ArrayAudioSource",
            "AudioConfig", "AudioFeatures", "AudioSource", "AudioStats", "CameraSource",
            "DeviceProfile", "FaceBox", "FaceDetector", "FeatureLogSource", "FeatureStep",
            "FrameSource", "Gesture", "GestureRule", "HaarFaceDetector", "MicrophoneSource",
            "MissingExtraError", "PitchBand", "PitchTrack", "RepairedAudioSource",
            "StepConsumer", "StreamStats", "TouchChanges", "TouchConfig", "TouchEvent",
            "TouchRecording", "TouchReplaySource", "TouchSensor", "TouchSource", "TouchTracker",
            "VideoConfig", "VideoFeatures", "VideoSource", "WavAudio", "WavFileSource",
            "YinSettings",
            "as_audio", "as_frame",
            "audio_feature_steps", "classify_gestures", "default_profile", "detect_touches",
            "drive", "feature_steps", "onset_envelope", "onset_strength", "pitch_summary",
            "pitch_track", "read_wav", "recorded_feature_steps", "tempo", "touches_between",
            "write_wav", "yin",
        ]
    )  # fmt: skip
    for name in devices.__all__:
        assert getattr(devices, name) is not None


def test_feature_keys_the_engines_read() -> None:
    assert set(devices.VISUAL_FEATURES) >= {
        "screen_motion", "brightness", "facing", "face_x", "face_y", "face_motion",
        "face_jitter", "face_continuous_motion", "face_no_motion", "face_motion_variance",
    }  # fmt: skip
    assert set(devices.AUDIO_FEATURES) >= {
        "bpm", "pitch", "pitch_mean", "pitch_band", "pitch_mode", "pitch_variance",
    }  # fmt: skip
    fields = devices.TouchEvent.__dataclass_fields__
    assert list(fields) == ["sensor", "position", "onset", "release", "duration", "peak"]
