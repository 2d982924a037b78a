"""What a real player meets: turning away costs, and the robot's self-absorbed periods matter."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import pytest

from empathy_rules import KnowledgeBase
from empathy_rules.emotion import (
    EmotionModel,
    EmotionModelSpec,
    Expression,
    FallShape,
    ScriptedParticipant,
    SharedAbsorbed,
    TugOfWarRules,
    play_tug_of_war,
)
from tests import emotion_support

LIKED = {"facing": True, "pitch_variance": 30.0, "face_motion_variance": 0.5}
AWAY = {"facing": False, "pitch_variance": 30.0, "face_motion_variance": 0.5}
RATE = 10  # steps per second, the bundled model's


kb = emotion_support.kb  # the shared fixture
spec = emotion_support.spec  # the shared fixture


def run(spec: EmotionModelSpec, liked: Callable[[int], bool], steps: int) -> list[Expression]:
    robot = EmotionModel(spec)
    return [robot.step(LIKED if liked(i) else AWAY) for i in range(steps)]


def points(run: list[Expression], start: int, stop: int) -> int:
    return sum(e.score for e in run[start:stop])


# -- turning away --------------------------------------------------------------------------------
def test_turning_away_from_a_beaming_robot_costs_the_player(spec: EmotionModelSpec) -> None:
    """The issue's case: liked for 20 s, then turned away for 10 s."""
    start, stop = 20 * RATE, 30 * RATE
    away = run(spec, lambda i: i < start, stop)
    liked = run(spec, lambda i: True, stop)
    assert away[start - 1].level == 3 and away[start - 1].face == "beaming"
    left = next(i for i in range(start, stop) if away[i].level <= 0)
    assert left - start < 10 * RATE  # leaves the friendly levels within 10 s (here 0.7 s)
    assert points(away, start, stop) <= 0.05 * points(liked, start, stop)  # 11 of 300 points
    assert away[-1].level < 0  # and, still turned away, it comes to dislike the player


def test_turning_away_at_any_beaming_moment(spec: EmotionModelSpec) -> None:
    """From every moment the robot beams, turning away leaves the friendly levels within
    about a second and earns only the descent the dwell and the rate limit allow."""
    liked = run(spec, lambda i: True, 60 * RATE)
    beaming = [t for t in range(10 * RATE, 50 * RATE, 5) if liked[t - 1].level == 3]
    assert len(beaming) > 20
    for start in beaming:
        away = run(spec, start.__gt__, start + 10 * RATE)
        left = next(i for i in range(start, len(away)) if away[i].level <= 0)
        assert left - start <= 12  # 1.2 s
        assert points(away, start, start + 10 * RATE) <= 24  # 8% of a beaming robot's 300


def test_the_earlier_no_input_reading_kept_the_points(spec: EmotionModelSpec) -> None:
    """Not facing as no input ({friend: 0, foe: 0}) froze the state: the issue's bug."""
    from tests.test_emotion_model import _no_input_when_away

    frozen = _no_input_when_away(spec)
    away = run(frozen, lambda i: i < 20 * RATE, 30 * RATE)
    assert points(away, 20 * RATE, 30 * RATE) > 100


# -- the self-absorbed periods -------------------------------------------------------------------
def test_the_cycle_rises_slowly_for_a_third_and_falls_fast_for_two_thirds(
    spec: EmotionModelSpec,
) -> None:
    cycle = spec.absorbed
    assert cycle.fall_shape is FallShape.EXPONENTIAL
    third = cycle.period / 3
    assert cycle.rise_time == pytest.approx(third)
    rising = [cycle.value(t / 10) for t in range(int(third * 10))]
    falling = [cycle.value(third + t / 10) for t in range(int(2 * third * 10))]
    assert rising == sorted(rising) and falling == sorted(falling, reverse=True)
    assert falling[-1] > 0  # still falling at the end of the period: no rest at 0
    slope_up = cycle.rise
    slope_down = (falling[0] - falling[1]) * 10
    assert slope_down > slope_up  # "slow" rise, "fast" fall


def test_a_constantly_liked_player_still_meets_a_self_absorbed_robot(
    spec: EmotionModelSpec,
) -> None:
    """Every period the robot's own needs win for a while: ~17% of it (docs/emotion.md)."""
    out = run(spec, lambda i: True, 4 * 30 * RATE)
    for k in range(4):
        period = out[k * 300 : (k + 1) * 300]
        share = sum(e.self_absorbed for e in period) / len(period)
        assert 0.10 <= share <= 0.30
        assert all(e.level == 0 and e.face == "neutral" for e in period if e.self_absorbed)
        if k:  # (the first period starts from the initial state)
            assert share == pytest.approx(0.173, abs=0.005)


def test_a_player_who_keeps_engaging_pulls_the_robot_back_sooner(spec: EmotionModelSpec) -> None:
    """After the absorbed peak, the player who keeps engaging sees friendliness again sooner
    than one who stops while the robot is absorbed and comes back 5 s later."""
    liked = run(spec, lambda i: True, 60 * RATE)
    begins = next(i for i in range(30 * RATE, 60 * RATE) if liked[i].self_absorbed)
    stopped = run(spec, lambda i: not begins <= i < begins + 5 * RATE, 60 * RATE)

    def back(out: list[Expression]) -> int:
        return next(i for i in range(begins, len(out)) if out[i].level > 0)

    assert back(liked) < back(stopped)
    assert points(liked, begins, begins + 15 * RATE) > points(stopped, begins, begins + 15 * RATE)


def test_tug_of_war_has_one_absorbed_value(kb: KnowledgeBase, spec: EmotionModelSpec) -> None:
    rules = kb.section("emotion-games")["tug-of-war"]
    assert isinstance(rules, TugOfWarRules) and rules.absorbed is SharedAbsorbed.SHARED
    a = ScriptedParticipant([LIKED], loop=True)
    b = ScriptedParticipant([LIKED, AWAY], loop=True)
    trial = play_tug_of_war(spec, rules, (a, b))
    assert all(s.a.self_absorbed == s.b.self_absorbed for s in trial.steps)
    assert any(s.a.self_absorbed for s in trial.steps)
    # one robot: both views hold the same absorbed value relative to the robot's whole state
    apart = dataclasses.replace(rules, absorbed=SharedAbsorbed.PER_PLAYER)
    per_player = play_tug_of_war(spec, apart, (a, b))
    assert any(s.a.self_absorbed != s.b.self_absorbed for s in per_player.steps) or any(
        s.a.absorbed != s.b.absorbed for s in per_player.steps
    )


def test_the_texts_one_half_is_a_threshold_option(spec: EmotionModelSpec) -> None:
    """The text's "above ½" as the first degree instead of Figure 1's 0.55."""
    from empathy_rules.emotion import LevelRow

    rows = tuple(
        LevelRow(r.level, r.face, r.motion, r.steps, r.score, 0.5 if abs(r.level) == 1 else r.above)
        for r in spec.levels
    )
    half = spec.with_options(levels=rows)
    assert half.friend_thresholds == (0.5, 0.65, 0.80)
    assert (half.target_level(0.52, 0.1), spec.target_level(0.52, 0.1)) == (1, 0)
    assert (half.target_level(0.1, 0.52), spec.target_level(0.1, 0.52)) == (-1, 0)
    assert half.target_level(0.5, 0.5) == 0  # exactly ½ is not above it
