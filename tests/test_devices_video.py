"""Video: face-free features with numpy, a real face in a real photograph, 7-step motion."""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np
import pytest
from numpy.typing import NDArray

from empathy_rules.devices import FaceBox, HaarFaceDetector, VideoConfig, VideoFeatures, as_frame
from empathy_rules.errors import InputError


def _config() -> VideoConfig:
    from tests.test_devices_touch import _profile

    camera = _profile().camera
    assert camera is not None
    return camera


class ScriptedFaces:
    """A detector double: replays one face box (or none) per frame."""

    def __init__(self, boxes: Sequence[FaceBox | None]) -> None:
        self.boxes = list(boxes)

    def detect(self, image: NDArray[np.uint8]) -> Sequence[FaceBox]:
        box = self.boxes.pop(0)
        return [] if box is None else [box]


def _astronaut() -> NDArray[np.uint8]:
    data = pytest.importorskip("skimage.data", reason="scikit-image (test extra) ships the photo")
    cv2 = pytest.importorskip("cv2", reason="face detection needs the vision extra (OpenCV < 5)")
    return np.asarray(cv2.resize(data.astronaut(), (640, 480)), dtype=np.uint8)


def test_face_found_in_a_real_photograph_and_not_in_noise() -> None:
    photo = _astronaut()
    cfg = _config()
    features = VideoFeatures(cfg, detector=HaarFaceDetector(cfg))
    record = features.feed(photo)
    assert record["facing"] is True
    # the astronaut's face is in the upper middle of the photograph
    assert 0.4 < record["face_x"] < 0.7 and 0.1 < record["face_y"] < 0.4
    assert 0.1 < record["face_size"] < 0.35
    noise = np.random.default_rng(0).integers(0, 256, photo.shape, dtype=np.uint8)
    assert features.feed(noise)["facing"] is False
    assert (
        VideoFeatures(cfg, detector=HaarFaceDetector(cfg)).feed(np.zeros_like(photo))["facing"]
        is False
    )


def test_face_free_features_need_numpy_only() -> None:
    cfg = _config()
    features = VideoFeatures(cfg)
    dark = np.zeros((480, 640, 3), dtype=np.uint8)
    first = features.feed(dark)
    assert first["screen_motion"] == 0.0 and first["brightness"] == 0.0
    assert first["facing"] is False and first["face_motion"] is None
    half = dark.copy()
    half[:, :320] = 255
    second = features.feed(half)
    assert second["screen_motion"] == pytest.approx(0.5)
    assert second["brightness"] == pytest.approx(0.5, abs=0.01)
    assert features.feed(half)["screen_motion"] == 0.0


def _track(moves: Sequence[tuple[float, float]]) -> list[dict[str, object]]:
    centre = np.array([320.0, 240.0])
    boxes: list[FaceBox | None] = []
    for dx, dy in [(0.0, 0.0), *moves]:
        centre = centre + np.array([dx, dy])
        boxes.append(FaceBox(centre[0] - 50, centre[1] - 50, 100, 100))
    features = VideoFeatures(_config(), detector=ScriptedFaces(boxes))
    frame = np.zeros((480, 640), dtype=np.uint8)
    return [features.feed(frame) for _ in boxes]


def test_no_continuous_and_jittery_face_motion() -> None:
    """Boxes alone (no texture to register): smoothed centres, still the right classes."""
    still = _track([(0.5, 0.0), (-0.5, 0.0)] * 4)[-1]
    assert (
        still["face_no_motion"] and not still["face_jitter"] and not still["face_continuous_motion"]
    )
    rocking = _track([(4.0, 0.0)] * 8)[-1]  # steady drift to one side
    assert rocking["face_continuous_motion"] and rocking["face_motion"] == pytest.approx(
        4.0, abs=0.1
    )
    variance = rocking["face_motion_variance"]
    assert isinstance(variance, float) and variance <= 0.2  # the paper's "no motion" band
    jitter = _track([(6.0, 0.0), (-6.0, 1.0)] * 4)[-1]
    assert jitter["face_jitter"] and not jitter["face_continuous_motion"]


def test_motion_variance_is_over_seven_steps() -> None:
    records = _track([(1.0, 0.0)] * 7 + [(5.0, 0.0)] + [(1.0, 0.0)] * 7)
    # the one fast step is inside the window for seven steps, then out of it
    inside = [r["face_motion_variance"] for r in records[8:15]]
    assert all(isinstance(v, float) and v > 1.0 for v in inside)
    assert records[15]["face_motion_variance"] == pytest.approx(0.0, abs=0.05)
    assert records[1]["face_motion_variance"] is None  # one displacement only


def test_face_lost_gives_no_position_and_no_nan() -> None:
    boxes = [FaceBox(100, 100, 80, 80), None, FaceBox(104, 100, 80, 80)]
    features = VideoFeatures(_config(), detector=ScriptedFaces(boxes))
    frame = np.zeros((480, 640), dtype=np.uint8)
    records = [features.feed(frame) for _ in boxes]
    assert records[1]["facing"] is False and records[1]["face_x"] is None
    assert records[2]["face_motion"] is None  # no previous centre to move from
    for record in records:
        assert not any(isinstance(v, float) and np.isnan(v) for v in record.values())


@pytest.mark.parametrize(
    ("frame", "message"),
    [
        (np.zeros((480, 640, 5)), "shape"),
        (np.zeros(10), "shape"),
        (np.full((48, 64), np.nan), "NaN"),
        (np.full((48, 64), 300, dtype=np.int32), "0..255"),
        (np.zeros((4, 4)), "too small"),
        (np.array([["x"] * 10] * 10), "dtype"),
    ],
)
def test_bad_frames(frame: NDArray[np.float64], message: str) -> None:
    with pytest.raises(InputError, match=message):
        as_frame(frame)


def test_frames_of_changing_size_are_refused() -> None:
    features = VideoFeatures(_config())
    features.feed(np.zeros((480, 640), dtype=np.uint8))
    with pytest.raises(InputError, match="earlier frames"):
        features.feed(np.zeros((240, 320), dtype=np.uint8))


def test_float_frames_are_taken_as_0_to_1() -> None:
    record = VideoFeatures(_config()).feed(np.full((48, 64, 3), 0.5))
    assert record["brightness"] == pytest.approx(0.5, abs=0.01)


def test_config_defaults_match_the_bundled_yaml() -> None:
    """The dataclass defaults are only fallbacks: the bundled YAML states the same numbers."""
    assert _config() == VideoConfig()


# -- tracking a real face moved by known offsets -------------------------------------------
_FACE = (224.5, 113.5)  # the astronaut's face centre in scikit-image's 512 × 512 photo


@functools.cache
def _grain(count: int, noise: float) -> NDArray[np.float32]:
    """``count`` fields of Gaussian noise for 640 × 480 grey frames (made once)."""
    rng = np.random.default_rng(0)
    return rng.standard_normal((count, 480, 640), dtype=np.float32) * np.float32(noise)


def _moved(
    offsets: NDArray[np.float64], scales: NDArray[np.float64], noise: float
) -> list[NDArray[np.uint8]]:
    """640 × 480 grey frames of the photo, its face centre at (320, 200) + offset, scaled."""
    data = pytest.importorskip("skimage.data", reason="scikit-image (test extra) ships the photo")
    cv2 = pytest.importorskip("cv2", reason="face detection needs the vision extra (OpenCV < 5)")
    photo = np.asarray(cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2GRAY), dtype=np.uint8)
    grain = _grain(len(offsets), noise) if noise else None
    frames = []
    for i, ((dx, dy), s) in enumerate(zip(offsets, scales, strict=True)):
        m = np.array(
            [[s, 0, 320 + dx - s * _FACE[0]], [0, s, 200 + dy - s * _FACE[1]]], dtype=np.float64
        )
        frame = cv2.warpAffine(photo, m, (640, 480), flags=cv2.INTER_LINEAR)
        if grain is not None:
            frame = np.clip(frame + grain[i], 0, 255)
        frames.append(np.asarray(frame, dtype=np.uint8))
    return frames


def _scenarios(n: int = 30) -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]]:
    z, one, i = np.zeros(n), np.ones(n), np.arange(n, dtype=np.float64)
    jitter = np.random.default_rng(3).uniform(-3, 3, (n, 2))
    return {
        "still": (np.stack([z, z], 1), one),
        "constant": (np.stack([4.0 * i - 60, z], 1), one),
        "drift": (np.stack([0.5 * i, 0.25 * i], 1), one),
        "jitter": (jitter, one),
        "zoom": (np.stack([z, z], 1), np.linspace(1.0, 1.25, n)),
    }


def _band(m: float) -> int:
    """Paper 001's M bands: none ≤ 0.2 < low ≤ 1.5 < medium ≤ 3.5 < high ≤ 10 < beyond."""
    return sum(m > edge for edge in (0.2, 1.5, 3.5, 10.0))


@pytest.mark.parametrize("noise", [0.0, 8.0])
def test_face_motion_of_a_photo_moved_by_known_offsets(noise: float) -> None:
    """Face tracking: mean error ≤ 1 px, M ≤ 0.2 on ≥ 90 % of still steps, band right on ≥ 80 %."""
    cfg = _config()
    detector = HaarFaceDetector(cfg)
    errors: list[float] = []
    still_ok: list[bool] = []
    bands: list[bool] = []
    for offsets, scales in _scenarios().values():
        features = VideoFeatures(cfg, detector=detector)
        records = [features.feed(f) for f in _moved(offsets, scales, noise)]
        speed = np.hypot(*np.diff(offsets, axis=0).T)
        for i, record in enumerate(records[1:], 1):
            if record["face_motion"] is not None:
                errors.append(abs(record["face_motion"] - speed[i - 1]))
                assert record["face_motion"] <= 20 or speed[i - 1] >= 10  # no spike
            if i >= cfg.motion_window:
                truth = float(np.var(speed[i - cfg.motion_window : i]))
                m = record["face_motion_variance"]
                bands.append(m is not None and _band(m) == _band(truth))
                if truth < 1e-12:
                    still_ok.append(m is not None and m <= 0.2)
    assert float(np.mean(errors)) <= 1.0
    assert float(np.mean(still_ok)) >= 0.9
    assert float(np.mean(bands)) >= 0.8


class _WithFalseFace:
    """The real detector plus a larger false face in the corner (whole-frame detection)."""

    def __init__(self, cfg: VideoConfig) -> None:
        self.real = HaarFaceDetector(cfg)

    def detect(self, image: NDArray[np.uint8]) -> Sequence[FaceBox]:
        return [*self.real.detect(image), FaceBox(450.0, 300.0, 170.0, 170.0)]


def test_a_larger_false_box_does_not_move_the_track() -> None:
    offsets, scales = _scenarios()["drift"]
    frames = _moved(offsets, scales, 8.0)
    features = VideoFeatures(_config(), detector=_WithFalseFace(_config()))
    first = features.feed(frames[0])  # acquisition takes the largest box: the false one
    records = [features.feed(f) for f in frames[1:]]
    assert first["facing"]
    assert all(r["face_motion"] is None or r["face_motion"] < 20 for r in records)


def test_a_lost_face_is_found_again_without_a_spike() -> None:
    offsets, scales = _scenarios()["still"]
    frames = _moved(offsets, scales, 8.0)
    blank = np.zeros_like(frames[0])
    moved = _moved(offsets + np.array([120.0, 40.0]), scales, 8.0)  # back 126 px away
    cfg = _config()
    features = VideoFeatures(cfg, detector=HaarFaceDetector(cfg))
    sequence = frames[:8] + [blank] * (cfg.track_lost_after + 2) + moved[:8]
    records = [features.feed(f) for f in sequence]
    gone = records[8 : 8 + cfg.track_lost_after + 2]
    assert not any(r["facing"] for r in gone)
    back = records[8 + cfg.track_lost_after + 2 :]
    assert back[0]["facing"] and back[0]["face_motion"] is None
    assert all(r["face_motion"] is None or r["face_motion"] < 2.0 for r in back)


def test_face_region_features_beside_the_whole_frame_ones() -> None:
    """Paper 001: "motion on the screen or face", "brightness of screen or face"."""
    offsets, scales = _scenarios()["constant"]
    frames = _moved(offsets, scales, 0.0)
    cfg = _config()
    features = VideoFeatures(cfg, detector=HaarFaceDetector(cfg))
    records = [features.feed(f) for f in frames[:5]]
    assert records[0]["face_region_motion"] is None  # no previous frame
    assert all(0.0 < r["face_region_motion"] <= 1.0 for r in records[1:])
    assert all(0.0 < r["face_brightness"] < 1.0 for r in records)
    assert records[1]["face_brightness"] != pytest.approx(records[1]["brightness"], abs=1e-6)
