"""Live emotion drivers: a generator that works on an endless source, and a step clock that
keeps the model's rate whatever rate records are pushed at."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.emotion import EmotionModel, LiveEmotion, StepClock, drive_live
from empathy_rules.errors import InputError

KB = er.load_default()
SPEC = KB.section("emotion-models")["default"]
LIKED = {"facing": True, "pitch_variance": 6325.0, "face_motion_variance": 2.29}


def test_drive_live_yields_on_an_endless_source() -> None:
    endless = itertools.repeat(LIKED)
    got = list(itertools.islice(drive_live(endless, EmotionModel(SPEC)), 25))
    assert [e.step for e in got] == list(range(25))
    batch = EmotionModel(SPEC)
    assert got[-1] == [batch.step(LIKED) for _ in range(25)][-1]


def test_drive_live_reads_feature_steps_too() -> None:
    from empathy_rules.devices import FeatureStep

    steps = (FeatureStep(i / 10, LIKED) for i in range(3))
    assert len(list(drive_live(steps, EmotionModel(SPEC)))) == 3
    with pytest.raises(InputError, match="mapping"):
        next(drive_live([42], EmotionModel(SPEC)))


@pytest.mark.parametrize("push_rate", [3.0, 10.0, 30.0, 100.0])
def test_the_model_steps_at_its_rate_whatever_the_push_rate(push_rate: float) -> None:
    live = LiveEmotion(EmotionModel(SPEC))
    out = []
    for i in range(int(push_rate * 4) + 1):  # four seconds of stream time
        out += live.push(LIKED, i / push_rate)
    assert len(out) == pytest.approx(4 * SPEC.rate, abs=1)
    assert [e.step for e in out] == list(range(len(out)))


def test_a_pause_holds_then_idles_and_a_long_one_is_bounded() -> None:
    clock = StepClock(10.0, hold=0.3, max_catchup=20)
    clock.push(LIKED, 0.0)
    steps = clock.push(LIKED, 1.0)  # one second without records: 10 steps are due
    assert len(steps) == 4  # the record holds for 0.3 s (+ its own step), the rest idle
    assert clock.idle_steps == 6
    clock.push(LIKED, 100.0)
    assert clock.skipped_steps > 0 and clock.steps == 1000
    idle = StepClock(10.0, hold=0.0, idle={"facing": False})
    idle.push(LIKED, 0.0)
    assert [r for _, r in idle.push(LIKED, 0.5)][-1] == {"facing": False}


def test_records_out_of_time_order_and_bad_times_are_refused() -> None:
    clock = StepClock(10.0)
    clock.push(LIKED, 5.0)
    with pytest.raises(InputError, match="before the previous"):
        clock.push(LIKED, 4.0)
    with pytest.raises(InputError, match="finite"):
        clock.push(LIKED, math.nan)
    with pytest.raises(InputError, match="positive"):
        StepClock(0.0)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.0, 0.5), min_size=1, max_size=60))
def test_steps_end_in_order_and_never_after_the_push_that_ran_them(gaps: list[float]) -> None:
    clock = StepClock(10.0, hold=10.0)
    t = 0.0
    ends: list[float] = []
    for gap in gaps:
        t += gap
        done = clock.push(LIKED, t)
        assert all(end <= t + 1e-9 for end, _ in done)
        ends += [end for end, _ in done]
    assert ends == sorted(ends)
    assert len(ends) == clock.steps - clock.skipped_steps - clock.idle_steps
