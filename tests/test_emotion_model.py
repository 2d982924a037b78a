"""The emotion model of paper 001 §3.1: state, Figure 1, dwell, rate limit, absorbed cycle."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from empathy_rules import emotion
from empathy_rules.emotion import (
    AbsorbedCycle,
    EmotionModel,
    EmotionModelSpec,
    Expression,
    Leaf,
    Split,
    WhileAbsorbed,
)
from empathy_rules.errors import InputError
from tests import emotion_support

kb = emotion_support.kb  # the shared fixture
spec = emotion_support.spec  # the shared fixture

LIKED = {"facing": True, "pitch_variance": 30.0, "face_motion_variance": 0.5}
DISLIKED = {"facing": True, "pitch_variance": 30.0, "face_motion_variance": 5.0}
IGNORED = {"facing": False, "pitch_variance": 30.0, "face_motion_variance": 0.5}


def test_public_api_is_pinned() -> None:
    assert sorted(emotion.__all__) == sorted(
        [
            "AbsorbedCycle",
            "FEATURE_KEYS",
            "ScriptedParticipant",
            "StochasticParticipant",
            "KINDS",
            "AtTimeout",
            "Channel",
            "ChannelNoise",
            "LearnerProfile",
            "LearningParticipant",
            "Prior",
            "Band",
            "BatchExpression",
            "Behaviour",
            "Branch",
            "Categories",
            "DecisionTree",
            "EmotionBatch",
            "EmotionModel",
            "EmotionModelSpec",
            "Ending",
            "FallShape",
            "Expression",
            "FeatureDomain",
            "Leaf",
            "LevelRow",
            "LiveEmotion",
            "OnePlayerRules",
            "OnePlayerStep",
            "OnePlayerTrial",
            "ParticipantProfile",
            "Pull",
            "SharedAbsorbed",
            "Split",
            "StateComponent",
            "StepClock",
            "TugOfWarRobot",
            "TugOfWarRules",
            "TugOfWarStep",
            "TugOfWarTrial",
            "WhileAbsorbed",
            "Winner",
            "play_one_player",
            "play_tug_of_war",
            "drive_live",
            "plot_trial",
            "PitchBands",
            "feature_record",
        ]
    )


def test_the_yaml_holds_the_papers_numbers(spec: EmotionModelSpec) -> None:
    assert spec.friend_thresholds == (0.55, 0.65, 0.80)
    assert spec.foe_thresholds == (0.55, 0.65, 0.80)
    assert (spec.dwell, spec.rate_limit, spec.rate) == (3, 1, 10.0)
    assert spec.while_absorbed is WhileAbsorbed.NEUTRAL  # "takes on the neutral expression"
    assert 0 < spec.w < 1
    assert len({row.face for row in spec.levels}) == 7
    assert len({row.motion for row in spec.levels}) == 7
    assert spec.absorbed.rise_time == pytest.approx(spec.absorbed.period / 3)


# Figure 1: state value -> (level, steps towards person, change in score)
FIGURE_1 = [
    (0.81, 0.10, 3, 3, 3),
    (0.80, 0.10, 2, 2, 2),  # "friend > 0.80": exactly 0.80 is not above it
    (0.66, 0.10, 2, 2, 2),
    (0.65, 0.10, 1, 1, 1),
    (0.56, 0.10, 1, 1, 1),
    (0.55, 0.10, 0, 0, 0),  # "friend & foe <= 0.55": neutral
    (0.30, 0.30, 0, 0, 0),
    (0.10, 0.56, -1, -1, 0),
    (0.10, 0.66, -2, -2, 0),
    (0.05, 0.81, -3, -3, 0),
]


@pytest.mark.parametrize(("friend", "foe", "level", "steps", "score"), FIGURE_1)
def test_figure_1(
    spec: EmotionModelSpec, friend: float, foe: float, level: int, steps: int, score: int
) -> None:
    assert spec.target_level(friend, foe) == level
    row = spec.rows[level]
    assert (row.steps, row.score) == (steps, score)


def test_absorbed_cycle_rises_for_a_third_then_falls_fast() -> None:
    cycle = AbsorbedCycle(period=30.0, rise_time=10.0, rise=0.06, fall=0.6)
    assert cycle.value(0.0) == 0.0
    assert cycle.value(5.0) == pytest.approx(0.3)
    assert cycle.value(9.99) == pytest.approx(0.5994)
    assert cycle.value(10.5) == pytest.approx(0.3)
    assert cycle.value(11.0) == pytest.approx(0.0)
    assert cycle.value(20.0) == 0.0
    assert cycle.value(35.0) == pytest.approx(0.3)  # periodic
    shifted = AbsorbedCycle(period=30.0, rise_time=10.0, rise=0.06, fall=0.6, phase=0.5)
    assert shifted.value(0.0) == cycle.value(15.0)


@pytest.mark.parametrize(
    "changes",
    [
        {"rise_time": 30.0},
        {"rise_time": 0.0},
        {"fall": 0.01},
        {"phase": 1.0},
        {"rise": -1.0},
        {"period": math.nan},
    ],
)
def test_impossible_cycles_are_refused(changes: dict[str, float]) -> None:
    base: dict[str, Any] = {"period": 30.0, "rise_time": 10.0, "rise": 0.06, "fall": 0.6}
    with pytest.raises(InputError):
        AbsorbedCycle(**(base | changes))


def test_the_papers_interaction(spec: EmotionModelSpec) -> None:
    """§3.4: facing and rocking slowly makes it smile and approach; moving faster displeases it."""
    robot = EmotionModel(spec)
    out = [robot.step(LIKED) for _ in range(250)]  # past the absorbed cycle's first peak
    assert out[-1].level == 3 and out[-1].face == "beaming" and out[-1].steps > 0
    assert out[20].level > 0 and out[20].motion.startswith("approach")
    faster = [robot.step(DISLIKED) for _ in range(30)]
    assert faster[-1].level < 0 and faster[-1].steps < 0
    assert all(b.level <= a.level for a, b in itertools.pairwise(faster))


def test_turning_away_counts_against_the_player(spec: EmotionModelSpec) -> None:
    robot = EmotionModel(spec)
    first = robot.step(IGNORED)
    assert first.foe > spec.initial[1] and first.friend < spec.initial[0]


def test_no_input_when_turned_away_is_the_earlier_reading(spec: EmotionModelSpec) -> None:
    """The leaf `{friend: 0, foe: 0}` (the reading before) leaves friend : foe unchanged."""
    robot = EmotionModel(_no_input_when_away(spec))
    first = robot.step(IGNORED)
    assert first.friend / first.foe == pytest.approx(spec.initial[0] / spec.initial[1])


def test_the_absorbed_cycle_makes_friendliness_harder(spec: EmotionModelSpec) -> None:
    robot = EmotionModel(spec)
    out = [robot.step(LIKED) for _ in range(300)]
    # near the drive's peak (8-12 s) the friend share is lower than late in the period
    assert max(e.friend for e in out[80:120]) < min(e.friend for e in out[220:300])


def _no_input_when_away(spec: EmotionModelSpec) -> EmotionModelSpec:
    """``spec`` whose tree gives no input at all to a player who does not face the robot."""
    assert spec.tree is not None and isinstance(spec.tree.root, Split)
    tree = replace(spec.tree, root=replace(spec.tree.root, otherwise=Leaf(0.0, 0.0)))
    return spec.with_tree(tree)


def _needy(spec: EmotionModelSpec, **changes: Any) -> EmotionModelSpec:
    """A robot whose absorbed input rises steeply from t = 15 s (the audit's example); a player
    who turns away gives it no input (the reading these tests were written for)."""
    cycle = AbsorbedCycle(period=30.0, rise_time=10.0, rise=5.0, fall=0.1, phase=0.5)
    return _no_input_when_away(spec).with_options(w=0.5, absorbed=cycle, **changes)


def test_self_absorbed_shows_the_neutral_face_at_once(spec: EmotionModelSpec) -> None:
    """The paper: "in this self-absorbed state, it takes on the neutral expression"."""
    robot = EmotionModel(_needy(spec))
    out = [robot.step(LIKED) for _ in range(150)] + [robot.step(IGNORED) for _ in range(10)]
    before = [(e.level, e.self_absorbed) for e in out[150:153]]
    assert before == [(3, False), (2, False), (2, False)]  # 2 held for two steps only ...
    first = out[153]
    assert first.self_absorbed  # ... and it shows neutral on that very step: no 1 in between
    assert (first.level, first.face, first.motion, first.steps, first.score) == (
        0,
        "neutral",
        "none",
        0,
        0,
    )
    assert all(e.self_absorbed and e.face == "neutral" for e in out[153:])
    # once absorption ends, the dwell and the rate limit hold again, starting from neutral
    out += [robot.step(LIKED) for _ in range(300)]
    last = max(i for i, e in enumerate(out) if e.self_absorbed)
    runs = [(k, len(list(g))) for k, g in itertools.groupby(e.level for e in out[last + 1 :])]
    assert [k for k, _ in runs[:4]] == [0, 1, 2, 3]
    assert all(length >= spec.dwell for _, length in runs[1:3])
    robot.reset((0.05, 0.05, 0.9))
    assert robot.level == 0 and robot.state == (0.05, 0.05, 0.9)


def test_the_rate_limited_reading_is_a_parameter(spec: EmotionModelSpec) -> None:
    """``while_absorbed: rate-limited``: towards neutral one degree a step, dwell waived."""
    robot = EmotionModel(_needy(spec, while_absorbed="rate-limited"))
    assert robot.spec.while_absorbed is WhileAbsorbed.RATE_LIMITED
    out = [robot.step(LIKED) for _ in range(150)] + [robot.step(IGNORED) for _ in range(10)]
    assert [e.level for e in out[151:156]] == [2, 2, 1, 0, 0]
    assert [e.self_absorbed for e in out[151:156]] == [False, False, True, True, True]
    with pytest.raises(InputError, match="while_absorbed"):
        spec.with_options(while_absorbed="sulking")


# -- property-based ------------------------------------------------------------------------------
feature_records = st.fixed_dictionaries(
    {
        "facing": st.booleans(),
        "pitch_variance": st.one_of(
            st.floats(0.0, 50000.0), st.sampled_from([1.0, 1000.0, 40000.0])
        ),
        "face_motion_variance": st.one_of(st.floats(0.0, 12.0), st.sampled_from([0.2, 1.5, 3.5])),
    }
)


@st.composite
def trials(draw: st.DrawFn) -> list[dict[str, Any]]:
    """Feature streams: random records, or runs of liked, disliked and ignored ones (the runs
    lift the level far enough for absorption to cut it short)."""
    if draw(st.booleans()):
        return draw(st.lists(feature_records, min_size=1, max_size=80))
    runs = draw(
        st.lists(
            st.tuples(st.sampled_from([LIKED, LIKED, DISLIKED, IGNORED]), st.integers(1, 40)),
            min_size=1,
            max_size=8,
        )
    )
    return [record for record, count in runs for _ in range(count)]


@st.composite
def models(draw: st.DrawFn, base: EmotionModelSpec) -> EmotionModelSpec:
    thresholds = sorted(draw(st.lists(st.floats(0.5, 0.99), min_size=3, max_size=3, unique=True)))
    levels = []
    for row in base.levels:
        above = None if row.level == 0 else thresholds[abs(row.level) - 1]
        levels.append(
            emotion.LevelRow(row.level, row.face, row.motion, row.steps, row.score, above)
        )
    return base.with_options(
        w=draw(st.floats(0.01, 0.99)),
        dwell=draw(st.integers(1, 5)),
        rate_limit=draw(st.sampled_from([1, 1, 2, 3])),
        levels=tuple(levels),
        initial=draw(st.tuples(st.floats(0, 1), st.floats(0, 1), st.floats(0.01, 1))),
        absorbed=draw(cycles()),
        while_absorbed=draw(st.sampled_from(WhileAbsorbed)),
    )


@st.composite
def cycles(draw: st.DrawFn) -> AbsorbedCycle:
    """Absorbed cycles short and strong enough that trials of 80 steps are often absorbed."""
    period = draw(st.floats(0.5, 12.0))
    rise_time = period * draw(st.floats(0.1, 0.9))
    rise = draw(st.one_of(st.just(0.0), st.floats(0.01, 5.0)))
    peak = min(1.0, rise * rise_time)
    fall = peak / (period - rise_time) * draw(st.floats(1.01, 20.0))
    return AbsorbedCycle(
        period,
        rise_time,
        rise,
        fall,
        phase=draw(st.floats(0.0, 0.99)),
        active_above=draw(st.floats(0.2, 0.8)),
    )


def _reference_level(spec: EmotionModelSpec, friend: float, foe: float) -> int:
    """Figure 1 written out independently of the model's own code."""
    for k in range(len(spec.friend_thresholds), 0, -1):
        if friend > spec.friend_thresholds[k - 1]:
            return k
    for k in range(len(spec.foe_thresholds), 0, -1):
        if foe > spec.foe_thresholds[k - 1]:
            return -k
    return 0


def _run(spec: EmotionModelSpec, records: list[dict[str, Any]]) -> list[Expression]:
    robot = EmotionModel(spec)
    return [robot.step(r) for r in records]


@settings(max_examples=150, deadline=None)
@given(data=st.data(), records=trials())
def test_state_invariants(
    spec: EmotionModelSpec, data: st.DataObject, records: list[dict[str, Any]]
) -> None:
    model = data.draw(models(spec))
    for e in _run(model, records):
        assert abs(e.friend + e.foe + e.absorbed - 1.0) <= 1e-9
        for part in (e.friend, e.foe, e.absorbed):
            assert 0.0 <= part <= 1.0


def check_expression_rules(model: EmotionModelSpec, run: list[Expression]) -> None:
    """The issue's rules for the expressed level, step by step.

    ``while_absorbed: neutral`` (the paper): every self-absorbed step shows neutral (level 0);
    outside absorption each change is at most ``rate_limit`` degrees, and every expressed level
    is held for at least ``dwell`` steps unless absorption cuts it short. ``rate-limited``:
    the rate limit holds on every step and absorption only waives the dwell.
    """
    neutral = model.while_absorbed is WhileAbsorbed.NEUTRAL
    previous, held = 0, 0  # held: steps the previous level was shown (from step 0 on)
    for e in run:
        row = model.rows[e.level]
        assert (e.face, e.motion, e.steps, e.score) == (row.face, row.motion, row.steps, row.score)
        expected_target = 0 if e.self_absorbed else _reference_level(model, e.friend, e.foe)
        assert e.target == expected_target
        changed = e.level != previous
        if e.self_absorbed and neutral:
            assert e.level == 0 and e.face == model.rows[0].face
        else:
            assert abs(e.level - previous) <= model.rate_limit
            if changed:
                assert abs(e.level - e.target) < abs(previous - e.target)  # towards the target
                # only absorption may cut a level short of the dwell
                assert held >= model.dwell or e.self_absorbed
            if e.level != e.target:
                # the level disagrees with Figure 1 only while the dwell or the rate limit holds it
                blocked_by_dwell = not changed and held < model.dwell and not e.self_absorbed
                blocked_by_rate = changed and abs(e.target - previous) > model.rate_limit
                assert blocked_by_dwell or blocked_by_rate
        held = 1 if changed else held + 1
        previous = e.level


@settings(max_examples=200, deadline=None)
@given(data=st.data(), records=trials())
def test_rate_limit_dwell_and_figure_1(
    spec: EmotionModelSpec, data: st.DataObject, records: list[dict[str, Any]]
) -> None:
    model = data.draw(models(spec))
    check_expression_rules(model, _run(model, records))


def test_the_property_can_fail(spec: EmotionModelSpec) -> None:
    """The audit's counterexample breaks the rules when judged by the paper's reading."""
    robot = EmotionModel(_needy(spec, while_absorbed="rate-limited"))
    run = [robot.step(LIKED) for _ in range(150)] + [robot.step(IGNORED) for _ in range(10)]
    check_expression_rules(robot.spec, run)  # right for its own reading ...
    with pytest.raises(AssertionError):  # ... but a face other than neutral while absorbed
        check_expression_rules(robot.spec.with_options(while_absorbed="neutral"), run)


# -- bad input -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("record", "words"),
    [
        (LIKED | {"pitch_variance": math.nan}, "pitch_variance"),
        (LIKED | {"face_motion_variance": math.inf}, "face_motion_variance"),
        (LIKED | {"pitch_variance": "loud"}, "must be a number"),
        (LIKED | {"facing": [1]}, "facing"),
        ({"pitch_variance": 30.0, "face_motion_variance": 0.5}, "missing"),
        (LIKED | {"facing": None}, "missing"),
        (LIKED | {"pitch_variance": True}, "must be a number, got bool"),
        (LIKED | {"face_motion_variance": np.bool_(False)}, "must be a number, got bool"),
        (LIKED | {"facing": 2.0}, r"`facing` .* is 2, outside its range \[0, 1\]"),
        (LIKED | {"facing": -1}, "outside its range"),
        (LIKED | {"pitch_variance": -1.0}, r"is -1, outside its range \[0, inf\)"),
        (LIKED | {"face_motion_variance": -0.001}, "outside its range"),
        (LIKED | {"pitch_variance": 1 + 2j}, "must be a number"),
    ],
)
def test_bad_features_are_input_errors(
    spec: EmotionModelSpec, record: dict[str, Any], words: str
) -> None:
    robot = EmotionModel(spec)
    robot.step(LIKED)
    before = robot.state
    with pytest.raises(InputError, match=words):
        robot.step(record)
    assert robot.state == before  # nothing propagated into the state
    assert all(math.isfinite(v) for v in robot.state)


def test_a_record_must_be_a_mapping(spec: EmotionModelSpec) -> None:
    with pytest.raises(InputError, match="mapping"):
        EmotionModel(spec).step([("facing", True)])  # type: ignore[arg-type]


@pytest.mark.parametrize("w", [0.0, 1.0, 1.5, -0.1, math.nan, math.inf])
def test_w_outside_the_open_unit_interval(spec: EmotionModelSpec, w: float) -> None:
    with pytest.raises(InputError, match="w"):
        spec.with_options(w=w)


def test_zero_state_is_refused(spec: EmotionModelSpec) -> None:
    robot = EmotionModel(spec)
    with pytest.raises(InputError, match="all zero"):
        robot.reset((0.0, 0.0, 0.0))
    with pytest.raises(InputError, match="all zero"):
        spec.with_options(initial=(0.0, 0.0, 0.0))
    with pytest.raises(InputError):
        robot.reset((math.nan, 0.5, 0.5))


def test_thresholds_out_of_order_in_python(spec: EmotionModelSpec) -> None:
    rows = list(spec.levels)
    rows[0] = emotion.LevelRow(3, "beaming", "approach-3", 3, 3, 0.60)  # below level 2's 0.65
    with pytest.raises(InputError, match="rise"):
        spec.with_options(levels=tuple(rows))


def test_model_without_tree(spec: EmotionModelSpec) -> None:
    bare = spec.with_options(tree=None)
    with pytest.raises(InputError, match="no decision tree"):
        EmotionModel(bare)
    assert EmotionModel(bare, tree=spec.tree).step(LIKED).step == 0


def test_flags_take_bools_and_numbers_in_the_unit_interval(spec: EmotionModelSpec) -> None:
    """`facing` is a flag in the vocabulary: True/False read as 1/0, or a number in [0, 1]."""
    for facing, same in ((True, 1.0), (False, 0.0), (np.bool_(True), 1), (0.7, 0.7)):
        robot, twin = EmotionModel(spec), EmotionModel(spec)
        assert robot.step(LIKED | {"facing": facing}) == twin.step(LIKED | {"facing": same})
    assert spec.tree is not None
    assert spec.tree.domains["facing"].flag
    assert not spec.tree.domains["pitch_variance"].flag


def test_numpy_scalars_are_accepted(spec: EmotionModelSpec) -> None:
    robot, twin = EmotionModel(spec), EmotionModel(spec)
    record = {"facing": np.bool_(True), "pitch_variance": np.float32(30.0),
              "face_motion_variance": np.int64(1)}  # fmt: skip
    plain = {"facing": True, "pitch_variance": 30.0, "face_motion_variance": 1.0}
    assert robot.step(record) == twin.step(plain)
