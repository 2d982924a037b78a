"""The one-player game, Tug of War and the simulated participants (paper 001 §1, §4)."""

from __future__ import annotations

import dataclasses
import itertools
import statistics
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from empathy_rules import KnowledgeBase
from empathy_rules.emotion import (
    FEATURE_KEYS,
    AtTimeout,
    EmotionModelSpec,
    Ending,
    OnePlayerRules,
    ParticipantProfile,
    Pull,
    ScriptedParticipant,
    StochasticParticipant,
    TugOfWarRules,
    Winner,
    play_one_player,
    play_tug_of_war,
)
from empathy_rules.errors import InputError
from tests import emotion_support

kb = emotion_support.kb  # the shared fixture
spec = emotion_support.spec  # the shared fixture


def behaviour_spec(kb: KnowledgeBase, name: str) -> tuple[EmotionModelSpec, ParticipantProfile]:
    behaviour = kb.section("emotion-behaviours")[name]
    model = kb.section("emotion-models")["default"].with_tree(
        kb.section("decision-trees")[behaviour.tree]
    )
    return model, behaviour.participant


def test_one_player_trial_lasts_a_minute_at_ten_steps(
    kb: KnowledgeBase, spec: EmotionModelSpec
) -> None:
    rules = kb.section("emotion-games")["one-player"]
    assert isinstance(rules, OnePlayerRules) and rules.seconds == 60
    model, profile = behaviour_spec(kb, "low")
    trial = play_one_player(model, rules, StochasticParticipant(profile, seed=4))
    assert len(trial.steps) == 600 and trial.ending is Ending.TIMEOUT
    assert trial.steps[-1].expression.t == pytest.approx(59.9)
    assert trial.score == sum(s.expression.score for s in trial.steps) > 0
    distance = rules.start
    for s in trial.steps:  # the robot moves by its motion output, within [0, far]
        distance = min(rules.far, max(0, distance - s.expression.steps))
        assert s.distance == distance
    assert trial.reached_at is not None  # a friendly robot comes to the player


def test_a_short_stream_ends_the_trial(kb: KnowledgeBase, spec: EmotionModelSpec) -> None:
    rules = kb.section("emotion-games")["one-player"]
    player = ScriptedParticipant.pattern(
        pitch_variance=30.0, motion_variance=0.5, facing="1", loop=False
    )
    trial = play_one_player(spec, rules, player)
    assert len(trial.steps) == 1 and trial.ending is Ending.STREAM_END


def test_medium_variance_is_the_hardest(kb: KnowledgeBase) -> None:
    """§4.3: the claim, checked with the bundled participants (equal skill, band centres)."""
    rules = kb.section("emotion-games")["one-player"]
    means = {}
    for name in ("low", "medium", "high", "either"):
        model, profile = behaviour_spec(kb, name)
        scores = [
            play_one_player(model, rules, StochasticParticipant(profile, seed=s)).score
            for s in range(8)
        ]
        means[name] = statistics.mean(scores)
    assert min(means, key=lambda k: means[k]) == "medium", means
    assert means["low"] > means["medium"] and means["either"] > means["medium"]


def test_tug_of_war_the_liked_player_wins(kb: KnowledgeBase) -> None:
    rules = kb.section("emotion-games")["tug-of-war"]
    model, good = behaviour_spec(kb, "low")
    _, bad = behaviour_spec(kb, "high")  # aims at the wrong bands for a low-variance robot
    trial = play_tug_of_war(
        model, rules, (StochasticParticipant(good, seed=1), StochasticParticipant(bad, seed=2))
    )
    assert trial.winner is Winner.A and trial.ending is Ending.REACHED
    assert trial.steps[-1].offset == rules.reach
    assert trial.steps[-1].score_a > trial.steps[-1].score_b == 0


def test_tug_of_war_timeout_rules(spec: EmotionModelSpec) -> None:
    same = ScriptedParticipant.pattern(pitch_variance=30.0, motion_variance=0.5)
    rules = TugOfWarRules("t", "default", seconds=2.0, reach=1000)
    trial = play_tug_of_war(spec, rules, (same, same))
    assert trial.ending is Ending.TIMEOUT and trial.winner is Winner.DRAW
    assert len(trial.steps) == 20 and all(s.offset == 0 for s in trial.steps)
    ignored = ScriptedParticipant.pattern(pitch_variance=30.0, motion_variance=0.5, facing="0")
    closer = play_tug_of_war(spec, rules, (same, ignored))
    assert closer.winner is Winner.A and closer.steps[-1].offset > 0
    draw_rules = dataclasses.replace(rules, at_timeout=AtTimeout.DRAW)
    assert play_tug_of_war(spec, draw_rules, (same, ignored)).winner is Winner.DRAW


records = st.lists(
    st.fixed_dictionaries(
        {
            "facing": st.booleans(),
            "pitch_variance": st.sampled_from([0.5, 30.0, 5000.0, 20000.0]),
            "face_motion_variance": st.sampled_from([0.1, 0.5, 2.0, 5.0]),
        }
    ),
    min_size=1,
    max_size=12,
)


@settings(max_examples=40, deadline=None)
@given(
    a=records,
    b=records,
    pull=st.sampled_from(list(Pull)),
    timeout=st.sampled_from(list(AtTimeout)),
    reach=st.integers(1, 60),
)
def test_tug_of_war_is_symmetric(
    spec: EmotionModelSpec,
    a: list[dict[str, Any]],
    b: list[dict[str, Any]],
    pull: Pull,
    timeout: AtTimeout,
    reach: int,
) -> None:
    rules = TugOfWarRules("t", "default", seconds=8.0, reach=reach, pull=pull, at_timeout=timeout)
    pa, pb = ScriptedParticipant(a, loop=True), ScriptedParticipant(b, loop=True)
    forward = play_tug_of_war(spec, rules, (pa, pb))
    swapped = play_tug_of_war(spec, rules, (pb, pa))
    assert len(forward.steps) == len(swapped.steps)
    assert forward.ending is swapped.ending
    mirror = {Winner.A: Winner.B, Winner.B: Winner.A, Winner.DRAW: Winner.DRAW}
    assert swapped.winner is mirror[forward.winner]
    for f, s in zip(forward.steps, swapped.steps, strict=True):
        assert (f.a, f.b, f.score_a, f.score_b) == (s.b, s.a, s.score_b, s.score_a)
        assert f.offset == -s.offset


def test_bad_game_inputs(kb: KnowledgeBase, spec: EmotionModelSpec) -> None:
    rules = kb.section("emotion-games")["tug-of-war"]
    player = ScriptedParticipant.pattern(pitch_variance=30.0, motion_variance=0.5)
    with pytest.raises(InputError, match="two players"):
        play_tug_of_war(spec, rules, (player,))  # type: ignore[arg-type]
    with pytest.raises(InputError, match="iterable"):
        play_one_player(spec, kb.section("emotion-games")["one-player"], 42)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="EmotionModelSpec"):
        play_one_player("default", kb.section("emotion-games")["one-player"], player)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="above 0 seconds"):
        OnePlayerRules("x", "default", seconds=0.0, start=1, far=2)
    for seconds in (float("inf"), float("nan"), True, "60"):
        with pytest.raises(InputError, match="`seconds` must be a finite number"):
            TugOfWarRules("x", "default", seconds=seconds, reach=1)  # type: ignore[arg-type]
    with pytest.raises(InputError):
        OnePlayerRules("x", "default", seconds=1.0, start=3, far=2)
    with pytest.raises(InputError):
        TugOfWarRules("x", "default", seconds=1.0, reach=0)


# -- participants --------------------------------------------------------------------------------
def _take(participant: Any, n: int) -> list[dict[str, Any]]:
    it = iter(participant)
    return [next(it) for _ in range(n)]


def test_stochastic_participants_are_deterministic() -> None:
    profile = ParticipantProfile(pitch_variance=500.0, motion_variance=1.0, facing=0.7)
    first = _take(StochasticParticipant(profile, seed=7), 200)
    again = _take(StochasticParticipant(profile, seed=7), 200)
    other = _take(StochasticParticipant(profile, seed=8), 200)
    assert repr(first) == repr(again)
    assert first != other
    assert all(tuple(r) == FEATURE_KEYS for r in first)
    facing = sum(r["facing"] for r in _take(StochasticParticipant(profile, seed=1), 4000))
    assert 0.6 < facing / 4000 < 0.8


def test_participant_statistics_follow_the_profile() -> None:
    profile = ParticipantProfile(pitch_variance=6325.0, motion_variance=2.29, spread=0.35)
    rows = _take(StochasticParticipant(profile, seed=3), 5000)
    import math

    logs = [math.log(r["pitch_variance"]) for r in rows]
    assert statistics.mean(logs) == pytest.approx(math.log(6325.0), abs=0.05)
    assert statistics.stdev(logs) == pytest.approx(0.35, rel=0.1)


def test_scripted_participants() -> None:
    p = ScriptedParticipant.pattern(pitch_variance=30.0, motion_variance=0.5, facing="110")
    assert [r["facing"] for r in _take(p, 6)] == [True, True, False] * 2
    replay = ScriptedParticipant([{"pitch_variance": 3.0}])
    [only] = list(replay)
    assert only["pitch_variance"] == 3.0 and set(only) == set(FEATURE_KEYS)
    with pytest.raises(InputError):
        ScriptedParticipant.pattern(pitch_variance=1.0, motion_variance=1.0, facing="1x")
    with pytest.raises(InputError):
        ScriptedParticipant([])
    with pytest.raises(InputError):
        StochasticParticipant(ParticipantProfile(1.0, 1.0), seed=-1)
    with pytest.raises(InputError):
        ParticipantProfile(pitch_variance=0.0, motion_variance=1.0)


def test_participants_use_the_device_profiles_pitch_bands(kb: KnowledgeBase) -> None:
    """One pitch-band definition: the device profile's (150/300 Hz bundled), not 150/250."""
    from empathy_rules.devices import AudioConfig, PitchBand

    _, profile = behaviour_spec(kb, "low")
    records = list(itertools.islice(StochasticParticipant(profile, seed=3), 400))
    bundled = AudioConfig()
    assert all(r["pitch_band"] == bundled.band_of(r["pitch_mean"]) for r in records)
    assert bundled.band_of(260.0) == "medium"  # (150/250 Hz would call it high)
    two = dataclasses.replace(bundled, bands=(PitchBand("low", 0.0, 200.0),
                                              PitchBand("high", 200.0, float("inf"))))  # fmt: skip
    mine = list(itertools.islice(StochasticParticipant(profile, seed=3, audio=two), 400))
    assert {r["pitch_band"] for r in mine} == {"low", "high"}
