"""Visual features of paper 001 §3.2: motion, brightness, the face, and face motion over 7 steps.

The face-free features need numpy only. Face detection sits behind :class:`FaceDetector`;
:class:`HaarFaceDetector` is the one real implementation (OpenCV's bundled frontal-face
cascade, the ``vision`` extra). A frontal face found means the person faces the robot.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from empathy_rules.devices._config import VideoConfig
from empathy_rules.devices._face import FaceTracker, TrackedFace
from empathy_rules.errors import InputError, MissingExtraError

__all__ = [
    "FaceBox",
    "FaceDetector",
    "HaarFaceDetector",
    "MissingExtraError",
    "VideoFeatures",
    "as_frame",
    "brightness",
    "gray",
    "screen_motion",
]


@dataclass(frozen=True)
class FaceBox:
    """A face in pixel coordinates of the frame: left, top, width, height."""

    x: float
    y: float
    w: float
    h: float

    @property
    def centre(self) -> tuple[float, float]:
        """The box centre (x, y) in pixels."""
        return (self.x + 0.5 * self.w, self.y + 0.5 * self.h)


class FaceDetector(Protocol):
    """Finds frontal faces in a grey uint8 image; boxes are in that image's pixels."""

    def detect(self, image: NDArray[np.uint8]) -> Sequence[FaceBox]:
        """Every face found, in any order."""
        ...


def as_frame(frame: ArrayLike, what: str = "video frame") -> NDArray[np.uint8]:
    """A frame as uint8 of shape (H, W) or (H, W, 3); floats are taken as 0..1.

    Raises InputError for other shapes, dtypes and for non-finite float pixels.
    """
    try:
        raw = np.asarray(frame)
    except (ValueError, TypeError) as exc:
        raise InputError(f"{what} must be an array of pixels ({exc})") from None
    if raw.ndim == 3 and raw.shape[2] == 1:
        raw = raw[:, :, 0]
    if not (raw.ndim == 2 or (raw.ndim == 3 and raw.shape[2] in (3, 4))):
        raise InputError(f"{what} must have shape (H, W) or (H, W, 3), got {raw.shape}")
    if raw.shape[0] < 8 or raw.shape[1] < 8:
        raise InputError(f"{what} is too small: {raw.shape[1]}×{raw.shape[0]} pixels")
    if raw.ndim == 3 and raw.shape[2] == 4:
        raw = raw[:, :, :3]
    if raw.dtype == np.uint8:
        return raw
    if raw.dtype.kind == "f":
        if not np.isfinite(raw).all():
            raise InputError(f"{what} contains NaN or infinite pixels")
        return np.clip(raw * 255.0 + 0.5, 0, 255).astype(np.uint8)
    if raw.dtype.kind in "iu":
        if raw.min() < 0 or raw.max() > 255:
            raise InputError(f"{what} has integer pixels outside 0..255")
        return raw.astype(np.uint8)
    raise InputError(f"{what} must hold uint8 or float pixels, not dtype {raw.dtype}")


def gray(frame: NDArray[np.uint8], stride: int = 1) -> NDArray[np.uint8]:
    """Luma (BT.601 integer weights) of every ``stride``-th pixel."""
    part = frame[::stride, ::stride]
    if part.ndim == 2:
        return np.ascontiguousarray(part)
    r = part[:, :, 0].astype(np.uint16)
    g = part[:, :, 1].astype(np.uint16)
    b = part[:, :, 2].astype(np.uint16)
    return ((77 * r + 150 * g + 29 * b + 128) >> 8).astype(np.uint8)


def screen_motion(current: NDArray[np.uint8], previous: NDArray[np.uint8], threshold: int) -> float:
    """Fraction of pixels whose grey level changed by more than ``threshold``."""
    diff = np.abs(current.astype(np.int16) - previous.astype(np.int16))
    return float(np.count_nonzero(diff > threshold)) / diff.size


def brightness(image: NDArray[np.uint8]) -> float:
    """Mean grey level in 0..1."""
    return float(image.mean()) / 255.0


class HaarFaceDetector:
    """OpenCV's bundled frontal-face Haar cascade on a downscaled image."""

    def __init__(self, config: VideoConfig) -> None:
        try:
            import cv2  # noqa: PLC0415  (optional extra)
        except ImportError:
            raise MissingExtraError("face detection", "OpenCV", "vision") from None
        self._cv2 = cv2
        path = str(cv2.data.haarcascades) + "haarcascade_frontalface_default.xml"  # type: ignore[attr-defined]
        self._cascade = cv2.CascadeClassifier(path)
        if self._cascade.empty():
            raise MissingExtraError(
                "face detection", f"OpenCV's face cascade {path} (opencv<5)", "vision"
            )
        self.config = config

    def detect(self, image: NDArray[np.uint8]) -> Sequence[FaceBox]:
        """Faces in a grey image, in its pixel coordinates."""
        cfg = self.config
        scale = cfg.face_scale
        small: NDArray[np.uint8] = image
        if scale < 1.0:
            size = (max(1, round(image.shape[1] * scale)), max(1, round(image.shape[0] * scale)))
            small = np.asarray(
                self._cv2.resize(image, size, interpolation=self._cv2.INTER_AREA), dtype=np.uint8
            )
        smallest = max(12, round(cfg.face_min_size * small.shape[1]))
        found = self._cascade.detectMultiScale(
            small,
            scaleFactor=cfg.face_scale_factor,
            minNeighbors=cfg.face_min_neighbors,
            minSize=(smallest, smallest),
        )
        return [
            FaceBox(float(x) / scale, float(y) / scale, float(w) / scale, float(h) / scale)
            for x, y, w, h in found
        ]

    def detect_near(
        self, image: NDArray[np.uint8], hint: tuple[float, float, float, float], search: float
    ) -> Sequence[FaceBox]:
        """Faces in the region ``search`` box sizes around ``hint`` (x, y, w, h), at full
        resolution and of a size near the hint's, in the image's pixel coordinates."""
        x, y, w, h = hint
        x0, y0 = max(0, round(x - search * w)), max(0, round(y - search * h))
        x1 = min(image.shape[1], round(x + w + search * w))
        y1 = min(image.shape[0], round(y + h + search * h))
        if x1 - x0 < 16 or y1 - y0 < 16:
            return []
        lo, hi = max(12, round(w / 1.4)), max(13, round(w * 1.4))
        found = self._cascade.detectMultiScale(
            np.ascontiguousarray(image[y0:y1, x0:x1]),
            scaleFactor=self.config.face_scale_factor,
            minNeighbors=self.config.face_min_neighbors,
            minSize=(lo, lo),
            maxSize=(hi, hi),
        )
        return [FaceBox(float(a + x0), float(b + y0), float(c), float(d)) for a, b, c, d in found]


class VideoFeatures:
    """Streaming visual features, one record per frame (a frame is a step at the camera rate).

    The face is tracked (:class:`~empathy_rules.devices._face.FaceTracker`): ``face_motion``
    is its registered displacement since the previous frame, in pixels of a frame scaled to
    the profile's width; window features use the last ``motion_window`` displacements.
    ``face_region_motion`` and ``face_brightness`` are the whole-frame features measured
    inside the face box (paper 001: "motion on the screen or face", "brightness of screen
    or face").
    """

    def __init__(self, config: VideoConfig, *, detector: FaceDetector | None = None) -> None:
        self.config = config
        self.detector = detector
        self._tracker = None if detector is None else FaceTracker(config, detector)
        self._shape: tuple[int, ...] | None = None
        self._previous: NDArray[np.uint8] | None = None
        self._moves: deque[tuple[float, float] | None] = deque(maxlen=config.motion_window)
        self.frames = 0

    def feed(self, frame: ArrayLike) -> dict[str, Any]:
        """Features of the next frame; InputError when its size differs from earlier frames."""
        image = as_frame(frame)
        if self._shape is None:
            self._shape = image.shape
        elif image.shape != self._shape:
            raise InputError(
                f"frame {self.frames} has shape {image.shape}, earlier frames {self._shape}"
            )
        cfg = self.config
        small = gray(image, cfg.analysis_stride)
        previous = self._previous
        motion = 0.0 if previous is None else screen_motion(small, previous, cfg.pixel_threshold)
        self._previous = small
        record: dict[str, Any] = {
            "screen_motion": motion,
            "brightness": brightness(small),
            "facing": False,
            "face_x": None,
            "face_y": None,
            "face_size": None,
            "face_motion": None,
            "face_region_motion": None,
            "face_brightness": None,
        }
        move = None
        if self._tracker is not None:
            face = self._tracker.update(gray(image) if image.ndim == 3 else image)
            if face is not None and face.measured:
                move = self._face_record(record, face, image.shape, small, previous)
        self._moves.append(move)
        record.update(self._window())
        self.frames += 1
        return record

    def _face_record(
        self,
        record: dict[str, Any],
        face: TrackedFace,
        shape: tuple[int, ...],
        small: NDArray[np.uint8],
        previous: NDArray[np.uint8] | None,
    ) -> tuple[float, float] | None:
        """Fill the face keys of ``record``; the displacement in profile pixels, if any."""
        height, width = shape[:2]
        cx, cy = face.centre
        record.update(facing=True, face_x=cx / width, face_y=cy / height, face_size=face.w / width)
        stride = self.config.analysis_stride
        x0, y0 = max(0, int(face.x // stride)), max(0, int(face.y // stride))
        x1 = min(small.shape[1], int((face.x + face.w) // stride) + 1)
        y1 = min(small.shape[0], int((face.y + face.h) // stride) + 1)
        if x1 > x0 and y1 > y0:
            region = small[y0:y1, x0:x1]
            record["face_brightness"] = brightness(region)
            if previous is not None:
                before = previous[y0:y1, x0:x1]
                record["face_region_motion"] = screen_motion(
                    region, before, self.config.pixel_threshold
                )
        if face.motion is None:
            return None
        unit = self.config.width / width
        move = (face.motion[0] * unit, face.motion[1] * unit)
        record["face_motion"] = float(np.hypot(*move))
        return move

    def _window(self) -> dict[str, Any]:
        moves = [m for m in self._moves if m is not None]
        out: dict[str, Any] = {
            "face_motion_variance": None,
            "face_jitter": False,
            "face_continuous_motion": False,
            "face_no_motion": False,
        }
        if len(moves) < 2:
            return out
        vectors = np.array(moves)
        speed = np.hypot(vectors[:, 0], vectors[:, 1])
        out["face_motion_variance"] = float(speed.var())
        if speed.mean() < self.config.still_px:
            out["face_no_motion"] = True
        else:
            consistency = float(np.hypot(*vectors.sum(axis=0)) / speed.sum())
            if consistency >= self.config.continuous_consistency:
                out["face_continuous_motion"] = True
            else:
                out["face_jitter"] = True
        return out
