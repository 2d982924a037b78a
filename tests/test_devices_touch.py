"""Touch array: threshold processing, hysteresis, debounce, drift, gestures, the simulator."""

from __future__ import annotations

import dataclasses
import functools
import itertools
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.devices import (
    DeviceProfile,
    TouchConfig,
    TouchEvent,
    TouchTracker,
    classify_gestures,
    detect_touches,
    touches_between,
)
from empathy_rules.errors import InputError
from empathy_rules.knowledge.resources import bundled
from empathy_rules.testing._touch_sim import SimulatedTouchStream, simulate_touch_stream


@functools.cache
def rules_root() -> Path:
    """A rule set of the core concepts plus the bundled devices folder only (made once)."""
    root = Path(tempfile.mkdtemp(prefix="empathy-rules-devices-"))
    shutil.copy(bundled("rules/default/concepts.yaml"), root / "concepts.yaml")
    shutil.copytree(bundled("rules/default/devices"), root / "devices")
    return root


@functools.cache
def _profile() -> DeviceProfile:
    """The bundled device profile, compiled without the other areas' knowledge."""
    profile = er.load(rules_root()).section("device-profiles")["default"]
    assert isinstance(profile, DeviceProfile)
    return profile


def _config() -> TouchConfig:
    touch = _profile().touch
    assert touch is not None
    return touch


def _score(
    stream: SimulatedTouchStream, events: tuple[TouchEvent, ...], cfg: TouchConfig
) -> dict[str, float]:
    """Frame accuracy, false onsets per true touch, worst onset latency in samples."""
    rows = {s.id: k for k, s in enumerate(cfg.sensors)}
    rate = stream.rate
    detected = np.zeros_like(stream.contact)
    end = stream.samples.shape[1]
    for e in events:
        stop = end if e.release is None else round(e.release * rate)
        detected[rows[e.sensor], round(e.onset * rate) : stop] = True
    used: set[int] = set()
    false, latency = 0, 0.0
    for e in events:
        k = rows[e.sensor]
        match = [
            i
            for i, t in enumerate(stream.truth)
            if t.sensor == k and i not in used and t.start - 1 <= e.onset * rate < t.stop
        ]
        if not match:
            false += 1
            continue
        used.add(match[0])
        latency = max(latency, e.onset * rate - stream.truth[match[0]].start)
    return {
        "accuracy": float((detected == stream.contact).mean()),
        "false_rate": false / max(1, len(stream.truth)),
        "latency": latency,
        "missed": len(stream.truth) - len(used),
    }


def test_bundled_profile_is_paper_000_robot() -> None:
    profile = _profile()
    assert dict(profile.sensors) == {
        "head": "HEAD",
        "left-hand": "LEFT-HAND",
        "right-hand": "RIGHT-HAND",
        "left-foot": "LEFT-FOOT",
        "right-foot": "RIGHT-FOOT",
        "abdomen": "ABDOMEN",
    }
    assert profile.microphone is not None and profile.microphone.sample_rate == 44_100
    assert profile.camera is not None and (profile.camera.width, profile.camera.height) == (
        640,
        480,
    )
    assert profile.camera.fps == 10 and profile.camera.motion_window == 7
    assert {"facing", "face_motion_variance", "pitch_variance", "bpm"} <= profile.features


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_simulated_stream_meets_the_issue_targets(seed: int) -> None:
    cfg = _config()
    stream = simulate_touch_stream(seed, rate=cfg.sample_rate)
    events = detect_touches(stream.samples, cfg)
    score = _score(stream, events, cfg)
    assert score["accuracy"] >= 0.97
    assert score["false_rate"] <= 0.10
    assert score["latency"] <= cfg.debounce + 1
    assert score["missed"] == 0


def test_harsher_stream_still_meets_targets() -> None:
    cfg = _config()
    stream = simulate_touch_stream(7, rate=cfg.sample_rate, noise=0.03, drift=0.3, chatter=1.0)
    score = _score(stream, detect_touches(stream.samples, cfg), cfg)
    assert score["accuracy"] >= 0.97 and score["false_rate"] <= 0.10
    assert score["latency"] <= cfg.debounce + 1


def test_detection_latency_of_the_stream_is_debounce() -> None:
    """A streaming caller learns of an onset within debounce + 1 samples of the truth."""
    cfg = _config()
    stream = simulate_touch_stream(3, rate=cfg.sample_rate, duration=20.0, chatter=0.0)
    tracker = TouchTracker(cfg)
    worst = 0
    for i in range(stream.samples.shape[1]):
        for event in tracker.feed(stream.samples[:, i : i + 1]).started:
            truth = min(
                (t for t in stream.truth if cfg.sensors[t.sensor].id == event.sensor),
                key=lambda t: abs(t.start - event.onset * cfg.sample_rate),
            )
            worst = max(worst, i - truth.start)
    assert cfg.debounce - 1 <= worst <= cfg.debounce + 1


@settings(max_examples=25, deadline=None)
@given(st.lists(st.integers(1, 700), min_size=1, max_size=30), st.integers(0, 5))
def test_any_chunking_gives_the_same_events(sizes: list[int], seed: int) -> None:
    cfg = _config()
    stream = simulate_touch_stream(seed, rate=cfg.sample_rate, duration=15.0)
    whole = detect_touches(stream.samples, cfg)
    tracker = TouchTracker(cfg)
    finished: list[TouchEvent] = []
    at, i = 0, 0
    n = stream.samples.shape[1]
    while at < n:
        size = sizes[i % len(sizes)]
        finished += tracker.feed(stream.samples[:, at : at + size]).finished
        at, i = at + size, i + 1
    pieces = sorted([*finished, *tracker.finish()], key=lambda e: (e.onset, e.sensor))
    assert [(e.sensor, e.onset, e.release) for e in pieces] == [
        (e.sensor, e.onset, e.release) for e in whole
    ]
    assert [e.peak for e in pieces] == pytest.approx([e.peak for e in whole])


def _fed(
    cfg: TouchConfig, x: np.ndarray, sizes: list[int], *, reuse: bool = False
) -> list[TouchEvent]:
    """Every event of ``x`` fed in chunks of ``sizes`` (cycled), started and finished in the
    order the tracker reported them; ``reuse``: through one buffer the caller overwrites."""
    tracker = TouchTracker(cfg)
    events: list[TouchEvent] = []
    at, i = 0, 0
    buffer = np.empty((x.shape[0], max(sizes)))
    while at < x.shape[1]:
        chunk = x[:, at : at + sizes[i % len(sizes)]]
        if reuse:
            view = buffer[:, : chunk.shape[1]]
            view[:] = chunk
            chunk = view
        changes = tracker.feed(chunk)
        events += [*changes.started, *changes.finished]
        at, i = at + chunk.shape[1], i + 1
        if reuse:
            buffer[:] = np.nan  # the tracker must have kept its own copy
    return [*events, *tracker.finish()]


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.integers(1, 250), min_size=1, max_size=12),
    st.integers(0, 50),
    st.sampled_from(["clean", "drift", "step-up", "step-down"]),
)
def test_feeding_any_chunking_equals_the_whole_recording(
    sizes: list[int], seed: int, change: str
) -> None:
    """Live chunks of any sizes give the one-shot events exactly (peaks included), also
    while the baseline follows a drift or a step, and when the caller reuses its buffer."""
    cfg = _config()
    stream = simulate_touch_stream(seed, rate=cfg.sample_rate, duration=20.0)
    x = stream.samples.copy()
    n = x.shape[1]
    if change == "drift":
        x += 0.03 * np.arange(n) / cfg.sample_rate
    elif change != "clean":
        x[:, n // 3 :] += 0.3 if change == "step-up" else -0.3
    whole = _fed(cfg, x, [n])
    key = functools.partial(sorted, key=lambda e: (e.onset, e.sensor, e.release is None))
    assert key(_fed(cfg, x, sizes)) == key(whole)
    assert key(_fed(cfg, x, sizes, reuse=True)) == key(whole)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 2e12, -2e12])
def test_a_bad_value_in_a_live_chunk_is_refused_and_changes_nothing(bad: float) -> None:
    cfg = _config()
    stream = simulate_touch_stream(2, rate=cfg.sample_rate, duration=10.0)
    x = stream.samples
    tracker = TouchTracker(cfg)
    for at in range(0, 500, 10):
        tracker.feed(x[:, at : at + 10])
    chunk = x[:, 500:510].copy()
    chunk[3, 4] = bad
    with pytest.raises(InputError, match=r"non-finite|beyond"):
        tracker.feed(chunk)
    reference = TouchTracker(cfg)
    reference.feed(x[:, :500])
    rest = [tracker.feed(x[:, at : at + 10]) for at in range(500, x.shape[1], 10)]
    assert rest == [reference.feed(x[:, at : at + 10]) for at in range(500, x.shape[1], 10)]


def test_hysteresis_and_debounce_on_a_hand_made_signal() -> None:
    cfg = dataclasses.replace(_config(), baseline_init=1)
    x = np.zeros((6, 60))
    x[0, 10:12] = 1.0  # two samples: shorter than the debounce, no touch
    x[0, 20:40] = 0.5  # a touch ...
    x[0, 30:32] = 0.15  # ... dipping between the thresholds: it goes on
    x[0, 34:36] = 0.0  # ... a 2-sample dropout (chatter): it goes on
    events = detect_touches(x, cfg, t0=100.0)
    assert len(events) == 1
    e = events[0]
    assert (e.sensor, e.position) == ("head", "HEAD")
    assert e.onset == pytest.approx(100.2) and e.release == pytest.approx(100.4)
    assert e.duration == pytest.approx(0.2) and e.peak == pytest.approx(0.5)


def test_baseline_follows_drift_but_not_a_hold() -> None:
    cfg = _config()
    n = 6000  # one minute
    x = np.zeros((6, n))
    x[1] = np.linspace(0.0, 0.5, n)  # slow drift twice the touch threshold: no touch
    x[2, 1000:5000] = 0.6  # a 40 s hold: one touch, never absorbed into the baseline
    events = detect_touches(x, cfg)
    assert [e.sensor for e in events] == ["right-hand"]
    assert events[0].duration == pytest.approx(40.0)


def test_contact_at_the_end_has_no_release() -> None:
    cfg = _config()
    x = np.zeros((6, 100))
    x[5, 80:] = 1.0
    (event,) = detect_touches(x, cfg)
    assert event.release is None and event.position == "ABDOMEN"
    assert event.duration == pytest.approx(0.2)


def test_answer_window() -> None:
    events = tuple(TouchEvent("head", "HEAD", t, t + 0.1, 0.1, 1.0) for t in (0.5, 1.0, 2.0))
    assert [e.onset for e in touches_between(events, 1.0, 2.0)] == [1.0]


def _taps(*spec: tuple[str, float, float]) -> list[TouchEvent]:
    pos = dict(_profile().sensors)
    return [TouchEvent(s, pos[s], on, on + d, d, 1.0) for s, on, d in spec]


def test_gesture_rules_from_the_profile() -> None:
    cfg = _config()

    def names(events: list[TouchEvent]) -> list[str]:
        return [g.gesture for g in classify_gestures(events, cfg)]

    assert names(_taps(("head", 0.0, 0.2))) == ["TAP"]
    assert names(_taps(("head", 0.0, 0.2), ("head", 0.4, 0.2), ("head", 0.8, 0.2))) == ["PAT"]
    assert names(_taps(("head", 0.0, 3.0))) == ["HOLD"]
    assert names(_taps(("head", 0.0, 0.9))) == ["STROKE"]
    assert names(_taps(("head", 0.0, 0.4), ("abdomen", 0.3, 0.4))) == ["STROKE"]
    # far apart in time, or on sensors that are not neighbours: separate gestures
    assert names(_taps(("head", 0.0, 0.2), ("head", 5.0, 0.2))) == ["TAP", "TAP"]
    assert names(_taps(("left-foot", 0.0, 0.2), ("right-foot", 0.1, 0.2))) == ["TAP", "TAP"]


@pytest.mark.parametrize(
    ("samples", "message"),
    [
        (np.zeros((5, 10)), "6 sensors"),
        (np.zeros(10), "2-D"),
        (np.full((6, 10), np.nan), "non-finite"),
        (np.array([["a"] * 10] * 6), "real numbers"),
        ([[0.0, 1.0], [0.0]], "rectangular"),
    ],
)
def test_bad_samples_are_input_errors(samples: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        detect_touches(samples, _config())  # type: ignore[arg-type]


def test_simulator_is_reproducible() -> None:
    a, b = simulate_touch_stream(5, duration=5.0), simulate_touch_stream(5, duration=5.0)
    assert np.array_equal(a.samples, b.samples) and a.truth == b.truth
    assert not np.array_equal(a.samples, simulate_touch_stream(6, duration=5.0).samples)


@settings(max_examples=30, deadline=None)
@given(
    st.integers(0, 10_000),
    st.floats(0.0, 0.04),
    st.floats(0.0, 0.3),
    st.floats(0.0, 1.0),
)
def test_event_invariants_on_any_stream(
    seed: int, noise: float, drift: float, chatter: float
) -> None:
    """Per sensor, contacts never overlap, last at least the debounce and peak above threshold."""
    cfg = _config()
    stream = simulate_touch_stream(
        seed, rate=cfg.sample_rate, duration=8.0, noise=noise, drift=drift, chatter=chatter
    )
    events = detect_touches(stream.samples, cfg)
    for sensor in cfg.sensor_ids:
        mine = [e for e in events if e.sensor == sensor]
        for a, b in itertools.pairwise(mine):
            assert a.release is not None and a.release <= b.onset
        for e in mine:
            assert e.duration >= (cfg.debounce - 1) / cfg.sample_rate
            assert e.peak > cfg.touch_threshold
            assert e.position == cfg.positions[sensor]
            assert all(np.isfinite([e.onset, e.duration, e.peak]))


def test_absurd_pressures_are_refused() -> None:
    with pytest.raises(InputError, match="beyond"):
        detect_touches(np.full((6, 10), 1e300), _config())


def _precision_recall(
    stream: SimulatedTouchStream, events: tuple[TouchEvent, ...]
) -> tuple[float, float]:
    rows = {s: i for i, s in enumerate(_config().sensor_ids)}
    used: set[int] = set()
    for e in events:
        k = rows[e.sensor]
        match = [
            i
            for i, t in enumerate(stream.truth)
            if t.sensor == k and i not in used and t.start - 1 <= e.onset * stream.rate < t.stop
        ]
        if match:
            used.add(match[0])
    return len(used) / max(1, len(events)), len(used) / max(1, len(stream.truth))


@pytest.mark.parametrize("change", ["drift", "step-down", "step-up"])
def test_the_baseline_keeps_learning_under_drift_and_steps(change: str) -> None:
    """A rest level drifting 0.03 units/s, or stepping by ±0.3, is followed."""
    cfg = _config()
    stream = simulate_touch_stream(1, rate=cfg.sample_rate, duration=300.0)
    x = stream.samples.copy()
    n = x.shape[1]
    if change == "drift":
        x += 0.03 * np.arange(n) / cfg.sample_rate
    else:
        x[:, n // 3 :] += 0.3 if change == "step-up" else -0.3
    precision, recall = _precision_recall(stream, detect_touches(x, cfg))
    assert precision >= 0.9 and recall >= 0.9


def test_touch_config_defaults_equal_the_bundled_profile() -> None:
    bundled = _config()
    assert TouchConfig(sensors=bundled.sensors, gestures=bundled.gestures) == bundled
    for f in dataclasses.fields(TouchConfig):
        assert getattr(TouchConfig(), f.name) == getattr(bundled, f.name) or f.name in (
            "sensors",
            "gestures",
        ), f.name
