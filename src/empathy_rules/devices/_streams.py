"""Streams and clocks: run sources at the engines' step rate and align modalities by time.

Alignment rules (each repair is counted in :class:`StreamStats`, never silent):

* audio chunks must be contiguous: a chunk starting after the expected time is preceded by
  zeros for the gap (``audio_gap_samples``); the part of a chunk that overlaps audio already
  taken is dropped (``audio_overlap_samples``); a chunk entirely in the past is dropped
  (``late_chunks``);
* step ``i`` covers ``[i/rate, (i+1)/rate)`` and is stamped ``t = (i+1)/rate``; it takes the
  newest video frame stamped in that span — older frames of the span are ``skipped_frames``;
  a span without a frame gives ``None`` visual features (``missing_frames``); a frame
  stamped at or before the previous frame is dropped (``out_of_order_frames``);
* touch chunks follow the audio rule; each step lists the positions in contact during it;
  a touch source at another sample rate than the profile's is analysed at its own rate,
  with the profile's sample counts kept as durations (:meth:`TouchConfig.at_rate`) — said
  in ``repairs``;
* audio samples at or beyond the profile's ``clip_level`` are kept as they are and counted
  (``audio_clipped_samples``); what a source repaired while decoding (a WAV file cut short)
  is copied from its ``repairs`` and ``truncated_frames`` (a :class:`RepairedAudioSource`).

:meth:`StreamStats.warnings` says every repair in one line each.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from empathy_rules.devices._audio import AudioFeatures, AudioStats
from empathy_rules.devices._config import (
    AUDIO_FEATURES,
    VISUAL_FEATURES,
    DeviceProfile,
    TouchConfig,
)
from empathy_rules.devices._kinds import KINDS
from empathy_rules.devices._profile import SECTION
from empathy_rules.devices._repairs import counted, not_said, said
from empathy_rules.devices._sources import (
    AudioSource,
    FrameSource,
    RepairedAudioSource,
    VideoSource,
    WavFileSource,
)
from empathy_rules.devices._touch import TouchEvent, TouchTracker
from empathy_rules.devices._validate import MAX_STEP_RATE, MIN_STEP_RATE, check_rate
from empathy_rules.devices._video import FaceDetector, HaarFaceDetector, VideoFeatures
from empathy_rules.errors import InputError
from empathy_rules.knowledge import KINDS as KNOWLEDGE_KINDS
from empathy_rules.knowledge import KindRegistry, load_rule_set

__all__ = [
    "FeatureStep",
    "StepConsumer",
    "StreamStats",
    "TouchSource",
    "default_profile",
    "drive",
    "feature_steps",
    "recorded_feature_steps",
]


class TouchSource(Protocol):
    """Yields ``(t, samples[sensors, n])`` chunks at ``rate`` Hz."""

    rate: float

    def chunks(self) -> Iterator[tuple[float, NDArray[np.float64]]]:
        """Chunks in time order."""
        ...


class StepConsumer(Protocol):
    """Anything with a ``step(features)`` method, such as an emotion model."""

    def step(self, features: Mapping[str, Any]) -> Any:
        """Consume one step's features."""
        ...


@dataclass
class StreamStats:
    """Counts of every repair the stream made, and one line for each that is not a count.

    ``audio`` is what the audio extractor counted (:class:`AudioStats`, which it writes
    into): the samples analysed, gap zeros included, and those clipped, also read as
    ``audio_samples`` and ``audio_clipped_samples``. ``repairs`` holds ``(modality,
    message)`` pairs such as ``("audio", "the file is cut short: ...")`` or a touch
    recording analysed at its own sample rate. Each counter is declared with its warning;
    :meth:`warnings` says them all.
    """

    steps: int = not_said("the steps made, not a repair")
    audio: AudioStats = field(default_factory=AudioStats)
    audio_truncated_frames: int = not_said("said in `repairs`, in the source's words")
    audio_gap_samples: int = counted("audio", "silent samples filled into gaps between chunks")
    audio_overlap_samples: int = counted("audio", "overlapping samples dropped")
    late_chunks: int = counted("", "chunks entirely in the past dropped")
    skipped_frames: int = counted("video", "frames skipped for a newer frame of the same step")
    missing_frames: int = counted("video", "steps without a frame (visual features None)")
    out_of_order_frames: int = counted(
        "video", "frames stamped at or before the previous one dropped"
    )
    touch_gap_samples: int = counted("touch", "samples filled into gaps between chunks")
    touch_overlap_samples: int = counted("touch", "overlapping samples dropped")
    repairs: list[tuple[str, str]] = field(default_factory=list)

    @property
    def audio_samples(self) -> int:
        """Audio samples analysed, gap zeros included (``audio.samples``)."""
        return self.audio.samples

    @property
    def audio_clipped_samples(self) -> int:
        """Audio samples at or beyond the profile's ``clip_level`` (``audio.clipped_samples``)."""
        return self.audio.clipped_samples

    def warnings(self, files: Mapping[str, str | os.PathLike[str]] | None = None) -> list[str]:
        """One line per repair: the sources' own, then each counter that is not 0.

        A line starts with the recording of its modality when ``files`` (modality →
        path, such as ``{"audio": "a.wav"}``) names one.
        """
        named = files or {}
        found = [*self.repairs, *said(self.audio), *said(self)]
        return [
            f"{os.fspath(named[kind])}: {text}" if kind in named else text for kind, text in found
        ]


@dataclass(frozen=True)
class FeatureStep:
    """One engine step: its time, the feature record, and contacts that started in it."""

    t: float
    features: Mapping[str, Any]
    touches: tuple[TouchEvent, ...] = field(default=())


def _contiguous(
    chunks: Iterable[tuple[float, NDArray[np.float64]]], rate: float, stats: StreamStats, kind: str
) -> Iterator[NDArray[np.float64]]:
    """Chunks made contiguous by the module's rule; yields arrays with time on the last axis."""
    expected = 0  # next sample index
    for t, data in chunks:
        if not math.isfinite(t):
            raise InputError(f"{kind} chunk has a non-finite timestamp {t}")
        start = round(t * rate)
        n = data.shape[-1]
        if start + n <= expected:
            stats.late_chunks += 1
            continue
        if start > expected:
            gap = start - expected
            setattr(stats, f"{kind}_gap_samples", getattr(stats, f"{kind}_gap_samples") + gap)
            yield np.zeros((*data.shape[:-1], gap))
            expected = start
        if start < expected:
            cut = expected - start
            setattr(
                stats, f"{kind}_overlap_samples", getattr(stats, f"{kind}_overlap_samples") + cut
            )
            yield data[..., cut:]
        else:
            yield data
        expected = start + n


def _rate_note(profile: DeviceProfile, used: TouchConfig) -> str:
    """What analysing a touch recording at its own sample rate changed, in one line."""
    given = profile.touch
    assert given is not None  # only called for a profile with a touch array

    def ms(samples: int, rate: float) -> str:
        return f"{1000.0 * samples / rate:.3g} ms"

    return (
        f"recorded at {used.sample_rate:g} Hz, profile `{profile.name}` expects "
        f"{given.sample_rate:g} Hz; analysed at {used.sample_rate:g} Hz with the profile's "
        f"sample counts kept as durations: debounce {given.debounce} → {used.debounce} "
        f"samples ({ms(given.debounce, given.sample_rate)} → "
        f"{ms(used.debounce, used.sample_rate)}), baseline update every "
        f"{given.baseline_block} → {used.baseline_block} samples, initial baseline "
        f"{given.baseline_init} → {used.baseline_init} samples"
    )


def feature_steps(
    profile: DeviceProfile,
    *,
    audio: AudioSource | None = None,
    video: VideoSource | None = None,
    touch: TouchSource | None = None,
    rate: float | None = None,
    detector: FaceDetector | None = None,
    stats: StreamStats | None = None,
    until: Literal["shortest", "longest"] = "shortest",
) -> Iterator[FeatureStep]:
    """Steps at ``rate`` (the profile's step rate by default) while the sources have data.

    ``until="shortest"`` stops at the first step a source has nothing for (the modalities
    stay aligned); ``"longest"`` goes on until every source is exhausted, with None
    features for the ended ones. Every record holds ``"t"``, the audio and visual keys
    (None for a modality without data) and, with a touch source, ``touch_positions``.
    """
    if until not in ("shortest", "longest"):
        raise InputError(f"until must be 'shortest' or 'longest', not {until!r}")
    step_rate = check_rate(
        rate if rate is not None else profile.step_rate,
        "step rate",
        MAX_STEP_RATE,
        low=MIN_STEP_RATE,
    )
    counts = stats if stats is not None else StreamStats()
    lanes: list[_AudioLane | _VideoLane | _TouchLane] = []
    if audio is not None:
        lanes.append(_AudioLane(profile, audio, step_rate, counts))
    if video is not None:
        lanes.append(_VideoLane(profile, video, detector, counts))
    if touch is not None:
        lanes.append(_TouchLane(profile, touch, step_rate, counts))
    i = 0
    while True:
        t = (i + 1) / step_rate
        record: dict[str, Any] = {"t": round(t, 9)}
        record.update(dict.fromkeys(AUDIO_FEATURES))
        record.update(dict.fromkeys(VISUAL_FEATURES))
        started: list[TouchEvent] = []
        ended = [lane.step(t, record, started) for lane in lanes]
        if not ended or (any(ended) if until == "shortest" else all(ended)):
            return
        counts.steps += 1
        yield FeatureStep(record["t"], record, tuple(started))
        i += 1


class _AudioLane:
    """The audio records of a source, one per step (gaps and overlaps repaired, counted)."""

    def __init__(
        self, profile: DeviceProfile, audio: AudioSource, step_rate: float, counts: StreamStats
    ) -> None:
        if profile.microphone is None:
            raise InputError(f"device profile `{profile.name}` has no microphone")
        self.extractor = AudioFeatures(
            profile.microphone, audio.sample_rate, rate=step_rate, stats=counts.audio
        )
        if isinstance(audio, RepairedAudioSource):
            counts.audio_truncated_frames += audio.truncated_frames
            counts.repairs.extend(("audio", repair) for repair in audio.repairs)
        self.audio, self.counts = audio, counts
        self.records = self._run()
        self.done = False

    def _run(self) -> Iterator[dict[str, Any]]:
        chunks = ((t, np.asarray(x, dtype=np.float64)) for t, x in self.audio.chunks())
        for block in _contiguous(chunks, self.audio.sample_rate, self.counts, "audio"):
            yield from self.extractor.feed(block)  # which counts into counts.audio
        yield from self.extractor.finish()

    def step(self, t: float, record: dict[str, Any], started: list[TouchEvent]) -> bool:
        """Fill the audio keys of the step ending at ``t``; True once the audio has ended."""
        if not self.done:
            got = next(self.records, None)
            if got is None:
                self.done = True
            else:
                record.update({k: v for k, v in got.items() if k != "t"})
        return self.done


class _VideoLane:
    """The newest frame of each step's span (older, late and missing frames counted)."""

    def __init__(
        self,
        profile: DeviceProfile,
        video: VideoSource,
        detector: FaceDetector | None,
        counts: StreamStats,
    ) -> None:
        if profile.camera is None:
            raise InputError(f"device profile `{profile.name}` has no camera")
        self.visual = VideoFeatures(profile.camera, detector=detector)
        self.frames = iter(video.frames())
        self.counts = counts
        self.pending: tuple[float, NDArray[np.uint8]] | None = None
        self.last_t = -math.inf
        self.done = False

    def _newest_before(self, t: float) -> tuple[float, NDArray[np.uint8]] | None:
        chosen = None
        while True:
            if self.pending is None:
                self.pending = next(self.frames, None)
                if self.pending is None:
                    self.done = True
                    return chosen
            ft = self.pending[0]
            if ft <= self.last_t:
                self.counts.out_of_order_frames += 1
                self.pending = None
                continue
            if ft >= t:
                return chosen
            if chosen is not None:
                self.counts.skipped_frames += 1
            chosen, self.last_t, self.pending = self.pending, ft, None

    def step(self, t: float, record: dict[str, Any], started: list[TouchEvent]) -> bool:
        """Fill the visual keys of the step ending at ``t``; True once the frames ended."""
        if self.done:
            return True
        chosen = self._newest_before(t)
        if chosen is not None:
            record.update(self.visual.feed(chosen[1]))
        elif not self.done:
            self.counts.missing_frames += 1
        return self.done and chosen is None


class _TouchLane:
    """Touch chunks up to each step's end: positions in contact, contacts started."""

    def __init__(
        self, profile: DeviceProfile, touch: TouchSource, step_rate: float, counts: StreamStats
    ) -> None:
        if profile.touch is None:
            raise InputError(f"device profile `{profile.name}` has no touch array")
        self.tracker = TouchTracker(profile.touch, sample_rate=touch.rate)
        if self.tracker.config is not profile.touch:
            counts.repairs.append(("touch", _rate_note(profile, self.tracker.config)))
        self.blocks = _contiguous(touch.chunks(), touch.rate, counts, "touch")
        self.step_s = 1.0 / step_rate
        self.active: dict[str, TouchEvent] = {}
        self.time = 0.0
        self.done = False

    def step(self, t: float, record: dict[str, Any], started: list[TouchEvent]) -> bool:
        """``touch_positions`` of the step ending at ``t``; True once the touch data ended."""
        positions = {e.position for e in self.active.values()}
        while not self.done and self.time < t:
            block = next(self.blocks, None)
            if block is None:
                self.done = True
                break
            changes = self.tracker.feed(block)
            self.time = self.tracker.time
            for event in changes.started:
                self.active[event.sensor] = event
                started.append(event)
                positions.add(event.position)
            for event in changes.finished:
                self.active.pop(event.sensor, None)
                positions.add(event.position)
        record["touch_positions"] = sorted(positions)
        return self.done and self.time <= t - self.step_s + 1e-9


def recorded_feature_steps(
    audio: str | os.PathLike[str] | AudioSource | None = None,
    video: str | os.PathLike[str] | VideoSource | None = None,
    rate: float = 10.0,
    *,
    profile: DeviceProfile | None = None,
    detect_faces: bool | None = None,
    stats: StreamStats | None = None,
) -> Iterator[dict[str, Any]]:
    """Feature records of recordings, one dict per step with ``"t"`` and every feature key.

    ``audio`` is a WAV path or an audio source, ``video`` a frame source path (``.npy``,
    image folder, video file) or a video source. Faces are detected when OpenCV is
    installed (``detect_faces=None``), always (``True``: error without it) or never.
    ``stats``, when given, receives the counts and repairs of :func:`feature_steps` (a
    truncated WAV file, clipped samples, ...).
    """
    if audio is None and video is None:
        raise InputError("give at least one recording: audio, video or both")
    if profile is None:
        profile = default_profile()
    audio_source: AudioSource | None = None
    if isinstance(audio, str | os.PathLike):
        audio_source = WavFileSource(os.fspath(audio))  # streamed, not decoded whole
    elif audio is not None:
        audio_source = audio
    video_source: VideoSource | None = None
    if isinstance(video, str | os.PathLike):
        fps = profile.camera.fps if profile.camera is not None else rate
        video_source = FrameSource(os.fspath(video), fps=fps)
    elif video is not None:
        video_source = video
    detector: FaceDetector | None = None
    if video_source is not None and detect_faces is not False and profile.camera is not None:
        try:
            detector = HaarFaceDetector(profile.camera)
        except InputError:
            if detect_faces:
                raise
    for step in feature_steps(
        profile, audio=audio_source, video=video_source, rate=rate, detector=detector, stats=stats
    ):
        yield dict(step.features)


def default_profile(name: str = "default") -> DeviceProfile:
    """A device profile of the bundled default rule set (reads only its device profiles)."""
    kinds = KindRegistry([*KNOWLEDGE_KINDS, *KINDS], partial=True)
    profiles = load_rule_set(None, kinds).section(SECTION)
    found = profiles.get(name)
    if not isinstance(found, DeviceProfile):
        have = ", ".join(profiles) or "none"
        raise InputError(f"no device profile `{name}`; the default rule set has: {have}")
    return found


def drive(steps: Iterable[FeatureStep], consumer: StepConsumer) -> list[Any]:
    """Hand each step's features to ``consumer.step`` and collect what it returns."""
    return [consumer.step(step.features) for step in steps]
