"""Face tracking: a detected face followed frame to frame, not re-detected independently.

Each frame, the face patch of the previous frame is registered against the current frame
around the predicted position (phase correlation, sub-pixel), which measures the face's
displacement far more precisely than two independent detector boxes (whose jitter of a few
pixels would otherwise *be* the motion variance M). The detector still runs in a region
around the track, and a box counts only when it is consistent with the track (centre within
``gate`` face widths, size within ``size_ratio``); it anchors the track against slow drift.
Where the image has no texture to register, the detector's centres are smoothed by a
one-euro filter (Casiez et al. 2012). A displacement beyond ``max_jump`` face widths is
rejected. While registration holds, the detector runs every ``detect_every`` frames
only; after ``lost_after`` frames without a face the track is dropped, and a face found
again starts a new track with no motion on its first frame (no spike).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from empathy_rules.devices._config import VideoConfig

__all__ = ["FaceTracker", "TrackedFace", "phase_shift"]


class _Box(Protocol):
    x: float
    y: float
    w: float
    h: float


@dataclass(frozen=True)
class TrackedFace:
    """The tracked face in one frame: its box and its displacement since the last frame.

    ``motion`` is None on a track's first frame; ``measured`` says whether the face was
    seen in this frame (registered or detected) rather than carried over a missed frame.
    """

    x: float
    y: float
    w: float
    h: float
    motion: tuple[float, float] | None
    measured: bool

    @property
    def centre(self) -> tuple[float, float]:
        """The box centre (x, y) in pixels."""
        return (self.x + 0.5 * self.w, self.y + 0.5 * self.h)


def _smooth(patch: NDArray[np.float64]) -> NDArray[np.float64]:
    """A separable binomial blur (1 4 6 4 1)/16: registration weighs the face, not noise."""
    p = np.pad(patch, 2, mode="edge")
    rows = (p[:, :-4] + 4 * p[:, 1:-3] + 6 * p[:, 2:-2] + 4 * p[:, 3:-1] + p[:, 4:]) / 16
    return np.asarray(
        (rows[:-4] + 4 * rows[1:-3] + 6 * rows[2:-2] + 4 * rows[3:-1] + rows[4:]) / 16
    )


def phase_shift(
    before: NDArray[np.float64], after: NDArray[np.float64]
) -> tuple[float, float, float]:
    """(dx, dy, peak): how far ``after``'s content moved from ``before``'s (same shapes).

    Phase correlation with a Hann window and parabolic sub-pixel peaks; ``peak`` in [0, 1]
    is the correlation peak (near 1 for a clean shift, near 0 for unrelated patches).
    """
    h, w = before.shape
    window = np.outer(np.hanning(h), np.hanning(w))
    a = np.fft.rfft2((before - before.mean()) * window)
    b = np.fft.rfft2((after - after.mean()) * window)
    cross = b * np.conj(a)
    cross /= np.maximum(np.abs(cross), 1e-9 * max(1e-300, float(np.abs(cross).max())))
    surface = np.fft.irfft2(cross, s=(h, w))
    iy, ix = np.unravel_index(int(np.argmax(surface)), surface.shape)
    peak = float(surface[iy, ix])

    def refine(m: float, c: float, p: float) -> float:
        curve = m - 2.0 * c + p
        return 0.0 if abs(curve) < 1e-12 else float(np.clip(0.5 * (m - p) / curve, -0.5, 0.5))

    dy = iy + refine(surface[iy - 1, ix], peak, surface[(iy + 1) % h, ix])
    dx = ix + refine(surface[iy, ix - 1], peak, surface[iy, (ix + 1) % w])
    dy = dy - h if dy > h / 2 else dy
    dx = dx - w if dx > w / 2 else dx
    return float(dx), float(dy), peak


class _OneEuro:
    """The one-euro filter on a 2-D point (cut-off rises with speed: little lag, little jitter)."""

    def __init__(self, rate: float, min_cutoff: float, beta: float) -> None:
        self.rate, self.min_cutoff, self.beta = rate, min_cutoff, beta
        self.value: NDArray[np.float64] | None = None
        self.speed = np.zeros(2)

    def _alpha(self, cutoff: float) -> float:
        tau = 1.0 / (2.0 * math.pi * cutoff)
        return 1.0 / (1.0 + tau * self.rate)

    def __call__(self, point: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.value is None:
            self.value = point.copy()
            return self.value
        raw_speed = (point - self.value) * self.rate
        self.speed = self.speed + self._alpha(1.0) * (raw_speed - self.speed)
        cutoff = self.min_cutoff + self.beta * float(np.hypot(*self.speed))
        self.value = self.value + self._alpha(cutoff) * (point - self.value)
        return self.value


@dataclass
class _Track:
    """A face being followed: its box (centre and size), last displacement and patch."""

    cx: float
    cy: float
    w: float
    h: float
    vx: float = 0.0
    vy: float = 0.0
    missed: int = 0
    age: int = 0
    patch: NDArray[np.float64] | None = None


class FaceTracker:
    """Follows one face through grey frames; ``update`` per frame gives it or None."""

    def __init__(self, config: VideoConfig, detector: object) -> None:
        self.config = config
        self.detector = detector
        self._track: _Track | None = None
        self._euro = _OneEuro(config.fps, config.track_min_cutoff, config.track_beta)

    def update(self, grey: NDArray[np.uint8]) -> TrackedFace | None:
        """The face in this frame (None when there is none or the track was lost)."""
        image = grey.astype(np.float32)
        track = self._track
        if track is None:
            return self._acquire(grey, image)
        return self._follow(grey, image, track)

    # -- internals -------------------------------------------------------------------------
    def _boxes(self, grey: NDArray[np.uint8], near: _Track | None) -> list[_Box]:
        """Detections, at full resolution around ``near`` when the detector can do that."""
        region = getattr(self.detector, "detect_near", None)
        if near is not None and region is not None:
            hint = (near.cx - 0.5 * near.w, near.cy - 0.5 * near.h, near.w, near.h)
            return list(region(grey, hint, self.config.track_search))
        return list(self.detector.detect(grey))  # type: ignore[attr-defined]

    def _acquire(self, grey: NDArray[np.uint8], image: NDArray[np.float32]) -> TrackedFace | None:
        boxes = self._boxes(grey, None)
        if not boxes:
            return None
        box = max(boxes, key=lambda b: b.w * b.h)
        track = _Track(box.x + 0.5 * box.w, box.y + 0.5 * box.h, box.w, box.h)
        track.patch = self._patch(image, track.cx, track.cy, track)
        self._track = track
        self._euro = _OneEuro(self.config.fps, self.config.track_min_cutoff, self.config.track_beta)
        self._euro(np.array([track.cx, track.cy]))
        return self._face(track, None, measured=True)

    def _consistent(self, boxes: list[_Box], cx: float, cy: float, track: _Track) -> _Box | None:
        """The detection nearest ``(cx, cy)`` that agrees with the track, if any."""
        cfg = self.config
        best: _Box | None = None
        best_d = math.inf
        for b in boxes:
            d = math.hypot(b.x + 0.5 * b.w - cx, b.y + 0.5 * b.h - cy)
            ratio = b.w / track.w
            size_ok = 1 / cfg.track_size_ratio <= ratio <= cfg.track_size_ratio
            if d <= cfg.track_gate * track.w and size_ok and d < best_d:
                best, best_d = b, d
        return best

    def _follow(
        self, grey: NDArray[np.uint8], image: NDArray[np.float32], track: _Track
    ) -> TrackedFace | None:
        cfg = self.config
        px, py = track.cx + track.vx, track.cy + track.vy
        moved = self._register(image, track, px, py)
        track.age += 1
        if moved is not None and track.age % cfg.track_detect_every:
            self._advance(track, moved, None)  # registered: no detection needed this frame
            track.missed = 0
            track.patch = self._patch(image, track.cx, track.cy, track)
            return self._face(track, moved, measured=True)
        boxes = self._boxes(grey, track)
        if moved is not None:
            box = self._consistent(boxes, track.cx + moved[0], track.cy + moved[1], track)
            self._advance(track, moved, box)
            motion: tuple[float, float] | None = moved
        else:
            box = self._consistent(boxes, px, py, track)
            if box is None:
                track.missed += 1
                if track.missed > cfg.track_lost_after:
                    self._track = None
                    return None
                return self._face(track, None, measured=False)
            centre = self._euro(np.array([box.x + 0.5 * box.w, box.y + 0.5 * box.h]))
            motion = (float(centre[0]) - track.cx, float(centre[1]) - track.cy)
            if track.missed:
                motion = None  # a face seen again after a missed frame: no spike
            track.cx, track.cy = float(centre[0]), float(centre[1])
            track.vx, track.vy = motion if motion is not None else (0.0, 0.0)
            track.w += 0.3 * (box.w - track.w)
            track.h += 0.3 * (box.h - track.h)
        track.missed = 0
        track.patch = self._patch(image, track.cx, track.cy, track)
        return self._face(track, motion, measured=True)

    def _advance(self, track: _Track, moved: tuple[float, float], box: _Box | None) -> None:
        """Move the track by a registered displacement; a consistent box anchors it."""
        track.cx += moved[0]
        track.cy += moved[1]
        track.vx, track.vy = moved
        if box is not None:
            a = self.config.track_anchor
            track.cx += a * (box.x + 0.5 * box.w - track.cx)
            track.cy += a * (box.y + 0.5 * box.h - track.cy)
            track.w += 0.3 * (box.w - track.w)
            track.h += 0.3 * (box.h - track.h)
        self._euro(np.array([track.cx, track.cy]))

    def _patch(
        self, image: NDArray[np.float32], cx: float, cy: float, track: _Track
    ) -> NDArray[np.float64] | None:
        """The smoothed grey patch of the face's inner box centred at (cx, cy), or None
        when it leaves the frame or has no texture to register."""
        half_w = max(8, round(0.4 * track.w))
        half_h = max(8, round(0.4 * track.h))
        x0, y0 = round(cx) - half_w, round(cy) - half_h
        if x0 < 0 or y0 < 0 or x0 + 2 * half_w > image.shape[1] or y0 + 2 * half_h > image.shape[0]:
            return None
        patch = image[y0 : y0 + 2 * half_h, x0 : x0 + 2 * half_w]
        if float(patch.std()) < self.config.track_min_texture:
            return None
        return _smooth(patch.astype(np.float64))

    def _register(
        self, image: NDArray[np.float32], track: _Track, px: float, py: float
    ) -> tuple[float, float] | None:
        """The face's displacement since the last frame by registration, or None."""
        if track.patch is None:
            return None
        now = self._patch(image, px, py, track)
        if now is None or now.shape != track.patch.shape:
            return None
        dx, dy, peak = phase_shift(track.patch, now)
        if peak < self.config.track_min_peak:
            return None
        moved = (round(px) - round(track.cx) + dx, round(py) - round(track.cy) + dy)
        if math.hypot(*moved) > self.config.track_max_jump * track.w:
            return None  # implausible for one frame
        return moved

    def _face(
        self, track: _Track, motion: tuple[float, float] | None, *, measured: bool
    ) -> TrackedFace:
        return TrackedFace(
            track.cx - 0.5 * track.w, track.cy - 0.5 * track.h, track.w, track.h, motion, measured
        )
