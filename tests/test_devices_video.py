"""Video: face-free features with numpy, a real face in a real photograph, 7-step motion."""

from __future__ import annotations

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
    still = _track([(0.5, 0.0), (-0.5, 0.0)] * 4)[-1]
    assert (
        still["face_no_motion"] and not still["face_jitter"] and not still["face_continuous_motion"]
    )
    rocking = _track([(4.0, 0.0)] * 8)[-1]  # steady drift to one side
    assert rocking["face_continuous_motion"] and rocking["face_motion"] == pytest.approx(4.0)
    assert rocking["face_motion_variance"] == pytest.approx(0.0)
    jitter = _track([(6.0, 0.0), (-6.0, 1.0)] * 4)[-1]
    assert jitter["face_jitter"] and not jitter["face_continuous_motion"]


def test_motion_variance_is_over_seven_steps() -> None:
    records = _track([(1.0, 0.0)] * 7 + [(5.0, 0.0)] + [(1.0, 0.0)] * 7)
    # the one fast step is inside the window for seven steps, then out of it
    inside = [r["face_motion_variance"] for r in records[8:15]]
    assert all(isinstance(v, float) and v > 1.0 for v in inside)
    assert records[15]["face_motion_variance"] == pytest.approx(0.0)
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
