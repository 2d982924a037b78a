"""The live turn driver: text, touch events and raw pressure samples fed into a Conversation
on a clock; the turn closes when the policy's modalities are in or the window ends."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.dialogue import AnswerWindow, Conversation, LiveConversation, Touch, TouchStream
from empathy_rules.errors import InputError

KB = er.load_default()
HEAD = "REQUEST/TOUCH/HEAD"
PROFILE = KB.section("device-profiles")["default"]


class Clock:
    """A clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def live(policy: str = "combined", **kw: object) -> tuple[LiveConversation, Clock]:
    clock = Clock()
    conversation = Conversation(KB, policy=policy, clock=clock, seed=1)
    return LiveConversation(conversation, **kw), clock  # type: ignore[arg-type]


def test_a_plain_question_is_answered_when_the_text_arrives() -> None:
    driver, clock = live()
    turn = driver.ask("QUESTION/HUNGRY")
    clock.now += 2.0
    response = driver.hear("yes I am hungry")
    assert response is not None and response.turn is turn
    assert response.answer is not None and not response.trace.late
    assert driver.poll() is None  # nothing pending any more


def test_a_touch_request_waits_for_the_touch_then_answers() -> None:
    driver, clock = live()
    driver.ask(HEAD)
    clock.now += 1.0
    assert driver.hear("OK, I will do it") is None  # combined: the touch is still to come
    clock.now += 1.0
    response = driver.touch("head")
    assert response is not None
    assert response.touch is er.TouchAttribute.TOUCHED


def test_the_window_closes_on_the_clock_as_non_touched_silence() -> None:
    driver, clock = live()
    turn = driver.ask(HEAD)
    clock.now = turn.window[1] - 0.1
    assert driver.poll() is None
    clock.now = turn.window[1] + driver.grace
    response = driver.poll()
    assert response is not None
    assert response.touch is er.TouchAttribute.NON_TOUCHED
    assert response.trace.utterance is None


def test_a_late_answer_is_silence_and_the_record_says_so() -> None:
    driver, clock = live(grace=2.0)
    turn = driver.ask("QUESTION/HUNGRY")
    clock.now = turn.window[1] + 1.0  # after the window, within the grace
    response = driver.hear("yes")
    assert response is not None
    assert response.trace.late is True
    assert response.trace.utterance == "yes"  # recorded, but heard as silence
    assert response.to_json()["trace"]["late"] is True


def test_tbc_answers_on_the_touch_alone_and_dbc_on_the_text_alone() -> None:
    touch_only, clock = live("tbc")
    touch_only.ask(HEAD)
    clock.now += 1.0
    assert touch_only.touch("left-hand") is not None
    speech_only, clock = live("dbc")
    speech_only.ask(HEAD)
    clock.now += 1.0
    assert speech_only.hear("OK") is not None


def test_raw_samples_become_a_touch_through_the_tracker() -> None:
    stream = TouchStream.of(PROFILE)
    driver, clock = live(touch=stream)
    rate = PROFILE.touch.sample_rate
    rows = len(stream.sensors)
    quiet = np.zeros((rows, 10))
    driver.touch_samples(quiet)  # before any question: the baseline
    turn = driver.ask(HEAD)
    driver.hear("OK I will")
    head = stream.sensors.index("head")
    for k in range(6):  # 0.6 s: 0.2 s quiet, then pressure on the head sensor
        chunk = np.zeros((rows, 10))
        if k >= 2:
            chunk[head] = 1.0
        clock.now += 10 / rate
        response = driver.touch_samples(chunk)
        if response is not None:
            break
    assert response is not None
    assert response.touch is er.TouchAttribute.TOUCHED
    reading = response.trace.touch
    assert reading is not None
    (felt,) = reading.considered
    assert felt.onset is not None and turn.window[0] <= felt.onset <= turn.window[1]
    assert felt.position == "HEAD"


def test_inputs_without_a_question_and_bad_times_are_refused() -> None:
    driver, _clock = live()
    with pytest.raises(InputError, match="ask first"):
        driver.hear("hello")
    driver.ask("QUESTION/HUNGRY")
    with pytest.raises(InputError, match="finite"):
        driver.hear("hello", at=float("nan"))
    with pytest.raises(InputError, match="no touch array"):
        driver.touch_samples(np.zeros((6, 1)))


def test_asking_again_answers_the_pending_turn_first() -> None:
    driver, _clock = live()
    first = driver.ask("QUESTION/HUNGRY")
    second = driver.ask("QUESTION/PAIN")
    assert second.component == first.component + 1
    assert driver.turn is second


@settings(max_examples=60, deadline=None)
@given(
    speech=st.booleans(),
    touch=st.booleans(),
    said=st.none() | st.floats(0, 20),
    felt=st.none() | st.floats(0, 20),
    now=st.floats(0, 30),
)
def test_a_window_is_complete_by_its_deadline_and_never_before_its_inputs(
    speech: bool, touch: bool, said: float | None, felt: float | None, now: float
) -> None:
    window = AnswerWindow.for_question(0.0, 10.0, speech or not touch, touch, 1.0)
    if said is not None and said <= now:
        window.hear("yes", said)
    if felt is not None and felt <= now:
        window.feel(Touch("HEAD", felt))
    if now >= window.deadline:
        assert window.complete(now)
    heard = window.utterance is not None
    has_touch = any(0 <= t.onset <= 10 for t in window.touches if t.onset is not None)
    if window.complete(now) and now < window.deadline:
        late = window.said_at is not None and window.said_at > window.end
        assert late or ((heard or not window.speech) and (has_touch or not window.touch))


@pytest.mark.parametrize(
    ("value", "fine"),
    [(float("nan"), False), (float("inf"), False), (-float("inf"), False), (1e200, True),
     (-1e300, True), (0.0, True)],
)  # fmt: skip
def test_a_touch_stream_refuses_samples_that_are_not_finite(value: float, fine: bool) -> None:
    import numpy as np

    from empathy_rules import load_default
    from empathy_rules.dialogue import TouchStream

    profile = next(p for p in load_default().section("device-profiles").values() if p.touch)
    stream = TouchStream.of(profile, block=2.0)
    chunk = np.zeros((25, len(stream.sensors)))
    chunk[7, 1] = value
    if fine:
        stream.feed(chunk.T, 1.0, now=False)  # a transposed view, as the server feeds
    else:
        with pytest.raises(InputError, match="finite"):
            stream.feed(chunk.T, 1.0, now=False)


@pytest.mark.parametrize("chunk", [7, 25, 33, 100])
def test_a_buffered_touch_stream_finds_the_contacts_of_one_fed_at_once(chunk: int) -> None:
    import numpy as np

    from empathy_rules import load_default
    from empathy_rules.dialogue import TouchStream

    profile = next(p for p in load_default().section("device-profiles").values() if p.touch)
    rng = np.random.default_rng(chunk)
    signal = rng.normal(0.0, 0.002, (len(profile.touch.sensor_ids), 1200))
    for start, sensor in ((150, 0), (420, 2), (700, 0), (980, 4)):  # presses of 0.6 s
        signal[sensor, start : start + 60] += 0.8
    buffered, direct = TouchStream.of(profile, block=2.0), TouchStream.of(profile, block=2.0)
    rate = buffered.tracker.config.sample_rate
    for at in range(0, signal.shape[1], chunk):
        piece = signal[:, at : at + chunk]
        end = (at + piece.shape[1]) / rate
        buffered.feed(piece, end, now=False)
        direct.feed(piece, end, now=True)
    found = buffered.between(0.0, 100.0)
    assert found == direct.between(0.0, 100.0)
    assert len(found) == 4
