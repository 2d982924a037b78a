"""The vectorised emotion model gives the scalar model's results, bit for bit."""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from empathy_rules import KnowledgeBase
from empathy_rules.emotion import (
    AbsorbedCycle,
    EmotionBatch,
    EmotionModel,
    EmotionModelSpec,
    LevelRow,
    WhileAbsorbed,
)
from empathy_rules.emotion._batch import SCALAR_BELOW
from empathy_rules.emotion._trees import COUNT_FROM
from empathy_rules.errors import InputError
from tests import emotion_support

kb = emotion_support.kb  # the shared fixture
spec = emotion_support.spec  # the shared fixture


def _with_thresholds(
    spec: EmotionModelSpec, friend: list[float], foe: list[float]
) -> EmotionModelSpec:
    rows = []
    for row in spec.levels:
        above = None if row.level == 0 else (friend if row.level > 0 else foe)[abs(row.level) - 1]
        rows.append(LevelRow(row.level, row.face, row.motion, row.steps, row.score, above))
    return spec.with_options(levels=tuple(rows))


def _features(rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    return {
        "facing": rng.random(n) < 0.9,
        "pitch_variance": np.exp(rng.normal(np.log(500.0), 2.0, n)),
        "face_motion_variance": np.exp(rng.normal(np.log(1.5), 1.0, n)),
    }


def _compare(specs: list[EmotionModelSpec], steps: int, seed: int) -> None:
    batch = EmotionBatch.from_specs(specs)
    robots = [EmotionModel(s) for s in specs]
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        features = _features(rng, len(specs))
        out = batch.step(features)
        for i, robot in enumerate(robots):
            e = robot.step({k: v[i].item() for k, v in features.items()})
            assert (e.friend, e.foe, e.absorbed) == (out.friend[i], out.foe[i], out.absorbed[i])
            assert (e.target, e.level, e.steps, e.score, e.self_absorbed) == (
                out.target[i],
                out.level[i],
                out.steps[i],
                out.score[i],
                out.self_absorbed[i],
            )
            assert e.t == out.t and e.step == out.step


def test_a_sweep_equals_scalar_runs(kb: KnowledgeBase, spec: EmotionModelSpec) -> None:
    trees = list(kb.section("decision-trees").values())
    specs = []
    for i, w in enumerate([0.02, 0.05, 0.1, 0.3, 0.5, 0.9]):
        for j, tree in enumerate(trees):
            s = spec.with_tree(tree).with_options(w=w, dwell=1 + (i + j) % 4, rate_limit=1 + j % 3)
            if j % 2:
                s = _with_thresholds(s, [0.5, 0.6, 0.95], [0.52, 0.7, 0.75])
            specs.append(s)
    _compare(specs, steps=400, seed=1)  # vectorised
    _compare(specs[5:12], steps=400, seed=2)  # a small batch: the scalar path


@settings(max_examples=20, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 2 * SCALAR_BELOW),  # both paths
    w=st.floats(0.01, 0.99),
    dwell=st.integers(1, 4),
    phase=st.floats(0.0, 0.99),
    while_absorbed=st.sampled_from(WhileAbsorbed),
)
def test_batch_equals_scalar_property(
    spec: EmotionModelSpec,
    seed: int,
    n: int,
    w: float,
    dwell: int,
    phase: float,
    while_absorbed: WhileAbsorbed,
) -> None:
    # a fast cycle (3 s) so that a 60-step trial goes in and out of absorption
    cycle = AbsorbedCycle(period=3.0, rise_time=1.0, rise=1.0, fall=2.0, phase=phase)
    model = spec.with_options(w=w, dwell=dwell, absorbed=cycle, while_absorbed=while_absorbed)
    _compare([model] * n, steps=60, seed=seed)


@pytest.mark.parametrize("while_absorbed", list(WhileAbsorbed))
@pytest.mark.parametrize("rate_limit", [2, 3])
def test_one_shared_rate_limit_above_one(
    spec: EmotionModelSpec, rate_limit: int, while_absorbed: WhileAbsorbed
) -> None:
    cycle = AbsorbedCycle(period=3.0, rise_time=1.0, rise=1.0, fall=2.0, phase=0.3)
    model = spec.with_options(
        w=0.3, dwell=2, rate_limit=rate_limit, absorbed=cycle, while_absorbed=while_absorbed
    )
    _compare([model] * (2 * SCALAR_BELOW + 8), steps=80, seed=rate_limit)


def test_from_specs_needs_one_reading_of_absorption(spec: EmotionModelSpec) -> None:
    with pytest.raises(InputError, match="while_absorbed"):
        EmotionBatch.from_specs([spec, spec.with_options(while_absorbed="rate-limited")])


def test_keyword_sweep(spec: EmotionModelSpec) -> None:
    n = 5
    ws = np.linspace(0.05, 0.45, n)
    batch = EmotionBatch(spec, n, w=ws, friend_thresholds=[0.55, 0.7, 0.9])
    robots = [
        EmotionModel(
            _with_thresholds(
                spec.with_options(w=float(w)), [0.55, 0.7, 0.9], list(spec.foe_thresholds)
            )
        )
        for w in ws
    ]
    rng = np.random.default_rng(3)
    for _ in range(100):
        features = _features(rng, n)
        out = batch.step(features)
        levels = [
            r.step({k: v[i].item() for k, v in features.items()}).level
            for i, r in enumerate(robots)
        ]
        assert out.level.tolist() == levels
    assert batch.faces(out.level) == [spec.rows[k].face for k in levels]
    batch.reset()
    assert batch.level.tolist() == [0] * n


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"w": 1.2}, "w"),
        ({"w": [0.1, 0.2]}, "w"),
        ({"w": math.nan}, "w"),
        ({"dwell": 0}, "dwell"),
        ({"friend_thresholds": [0.6, 0.55, 0.9]}, "rise"),
        ({"foe_thresholds": [0.4, 0.55, 0.9]}, "0.5"),
        ({"initial": [0.0, 0.0, 0.0]}, "all zero"),
        ({"tree_index": 3}, "tree_index"),
    ],
)
def test_bad_batch_parameters(
    spec: EmotionModelSpec, kwargs: dict[str, object], words: str
) -> None:
    with pytest.raises(InputError, match=words):
        EmotionBatch(spec, 3, **kwargs)  # type: ignore[arg-type]


def test_bad_batch_features(spec: EmotionModelSpec) -> None:
    batch = EmotionBatch(spec, 3)
    with pytest.raises(InputError, match="agent 2"):
        batch.step(
            {
                "facing": np.ones(3),
                "pitch_variance": np.array([1.0, 2.0, np.inf]),
                "face_motion_variance": np.ones(3),
            }
        )
    assert batch.friend.tolist() == [spec.initial[0]] * 3  # nothing propagated
    with pytest.raises(InputError, match="mapping"):
        batch.step([1, 2, 3])  # type: ignore[arg-type]
    with pytest.raises(InputError):
        EmotionBatch(spec, 0)


# -- the batch checks each agent's features as the scalar model checks a record -----------------
FEATURE_VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.sampled_from([-1.0, 0.0, 0.3, 1.0, 2.0, 30.0, 500.0, math.nan, math.inf]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-2, 3),
    st.sampled_from(["", "loud", 1 + 2j]),
)


@settings(max_examples=300, deadline=None)
@given(
    st.lists(
        st.fixed_dictionaries(
            {
                "facing": FEATURE_VALUES,
                "pitch_variance": FEATURE_VALUES,
                "face_motion_variance": FEATURE_VALUES,
            }
        ),
        min_size=1,
        max_size=6,
    )
)
def test_batch_and_scalar_accept_the_same_records(
    spec: EmotionModelSpec, records: list[dict[str, object]]
) -> None:
    """None takes the tree's default (or is an error) in both; bools, ranges, types likewise."""
    scalar: list[tuple[float, float] | None] = []
    for record in records:
        robot = EmotionModel(spec)
        try:
            e = robot.step(record)
        except InputError:
            scalar.append(None)
        else:
            scalar.append((e.friend, e.foe))
    n = len(records)
    columns = {}
    for key in records[0]:
        column = np.empty(n, dtype=object)
        column[:] = [r[key] for r in records]
        columns[key] = column
    batch = EmotionBatch(spec, n)
    try:
        out = batch.step(columns)
    except InputError as exc:
        named = re.search(r"agent (\d+)", str(exc))
        assert named is not None and scalar[int(named[1])] is None  # a record the model refuses
        assert batch.friend.tolist() == [spec.initial[0]] * n  # nothing propagated
    else:
        assert None not in scalar
        assert list(zip(out.friend.tolist(), out.foe.tolist(), strict=True)) == scalar


@pytest.mark.parametrize("n", [3, 24])  # the scalar path for small batches, the vectorised one
def test_batch_features_of_the_wrong_type(spec: EmotionModelSpec, n: int) -> None:
    def tiled(values: list[object], dtype: Any = None) -> np.ndarray:
        out: np.ndarray = np.array(values + values[-1:] * (n - len(values)), dtype=dtype)
        return out

    good: dict[str, object] = {
        "facing": tiled([True, False, True]),  # a flag: bools are fine
        "pitch_variance": tiled([30.0, 30.0, 30.0]),
        "face_motion_variance": tiled([0.5, 0.5, 0.5]),
    }
    EmotionBatch(spec, n).step(good)
    cases: list[tuple[dict[str, object], str]] = [
        ({"pitch_variance": tiled([True, False, True])}, "got bool"),
        ({"face_motion_variance": np.ones(n, dtype=bool)}, "got bool"),
        ({"facing": tiled([0.0, 1.0, 2.0])}, r"agent 2: .*`facing`.* outside its range"),
        ({"pitch_variance": tiled([30.0, -1.0, 30.0])}, r"agent 1: .* is -1, outside"),
        ({"pitch_variance": tiled([30, 30, -1])}, r"agent 2: .* is -1, outside"),  # ints
        ({"pitch_variance": tiled([30.0, np.inf, 30.0])}, r"agent 1\b.* is inf: .* finite"),
        ({"face_motion_variance": tiled([-1.0, -np.inf, 1.0])}, r"agent [01]\b.* is -(1|inf)"),
        ({"pitch_variance": tiled([-1.0, 30.0, np.nan])}, r"agent (2 is nan|0: .* is -1)"),
        (
            {"facing": tiled([1.0, None, 1.0], dtype=object)},
            r"missing from the (batch for agent 1|step record)",
        ),
        ({"pitch_variance": tiled([1 + 2j, 1, 1])}, "must be (numbers|a number)"),
        ({"pitch_variance": "loud"}, "must be (numbers|a number)"),
    ]
    for change, words in cases:
        batch = EmotionBatch(spec, n)
        with pytest.raises(InputError, match=words):
            batch.step(good | change)
        assert batch.friend.tolist() == [spec.initial[0]] * n
    # None where the tree declares a default: the default, as in the scalar model
    defaulted = good | {"pitch_variance": tiled([None, 30.0, None], dtype=object)}
    out = EmotionBatch(spec, n).step(defaulted)
    for i in range(3):
        record = {k: np.asarray(v)[i] for k, v in defaulted.items()}
        assert EmotionModel(spec).step(record).friend == out.friend[i]


def test_errors_name_the_agent_in_a_mixed_batch(kb: KnowledgeBase, spec: EmotionModelSpec) -> None:
    trees = list(kb.section("decision-trees").values())
    batch = EmotionBatch(spec, 4, trees=trees[:2], tree_index=[0, 1, 0, 1])
    features = {
        "facing": np.ones(4),
        "pitch_variance": np.array([30.0, 30.0, 30.0, -5.0]),
        "face_motion_variance": np.ones(4),
    }
    with pytest.raises(InputError, match="agent 3"):
        batch.step(features)


def test_defaults_are_shared_read_only_arrays_safe_across_threads(spec: EmotionModelSpec) -> None:
    """A feature a batch lacks takes the tree's default: read-only arrays a batch builds once
    (the frozen tree keeps no cache), giving what explicit values give, in any thread."""
    from concurrent.futures import ThreadPoolExecutor

    assert spec.tree is not None
    tree = spec.tree.with_domains(spec.tree.domains)  # a fresh tree: nothing cached yet
    shared = spec.with_tree(tree)
    default = float(tree.defaults["pitch_variance"])
    facing = np.ones(7, dtype=bool)
    defaults = tree.default_arrays(7)
    first = tree.arrays({"facing": facing}, 7, defaults=defaults)
    again = tree.arrays({"facing": facing}, 7, defaults=defaults)
    assert first["pitch_variance"] is again["pitch_variance"] is defaults["pitch_variance"]
    assert not hasattr(tree, "_default_arrays") and "dict" not in {
        type(getattr(tree, f)).__name__ for f in tree.__dataclass_fields__
    }
    assert first["pitch_variance"].tolist() == [default] * 7
    with pytest.raises(ValueError, match="read-only"):
        first["pitch_variance"][0] = 1.0

    def run(n: int, explicit: bool) -> tuple[list[float], list[int]]:
        batch = EmotionBatch(spec if explicit else shared, n)
        rng = np.random.default_rng(n)
        friend: list[float] = []
        levels: list[int] = []
        for _ in range(40):
            features: dict[str, object] = {
                "facing": rng.random(n) < 0.9,
                "face_motion_variance": np.exp(rng.normal(0.4, 1.0, n)),
            }
            if explicit:
                features["pitch_variance"] = np.full(n, default)
            out = batch.step(features)
            friend += out.friend.tolist()
            levels += out.level.tolist()
        return friend, levels

    sizes = list(range(1, 100))
    with ThreadPoolExecutor(max_workers=8) as pool:
        threaded = list(pool.map(lambda n: run(n, explicit=False), sizes))
    assert threaded == [run(n, explicit=True) for n in sizes]


def test_the_region_table_equals_routing(kb: KnowledgeBase) -> None:
    """Two implementations of batch trees: the precomputed region table and mask routing,
    on random values and on every band edge exactly."""
    from empathy_rules.emotion._trees import _evaluate_node

    rng = np.random.default_rng(5)
    edges = [0.0, 0.2, 0.5, 1.0, 1.5, 3.5, 10.0, 1000.0, 10000.0, 40000.0]
    for tree in kb.section("decision-trees").values():
        assert tree._table is not None
        n = 4000
        features = {
            "facing": rng.random(n),
            "pitch_variance": np.concatenate(
                [np.exp(rng.normal(6, 4, n - 40)), np.repeat(edges, 4)]
            ),
            "face_motion_variance": np.concatenate(
                [np.exp(rng.normal(0.5, 1.5, n - 40)), np.tile(edges, 4)]
            ),
        }
        arrays = tree.arrays(features, n)
        table = tree._table.evaluate(arrays)
        routed = _evaluate_node(tree.root, arrays, n)
        assert table[0].tolist() == routed[0].tolist() and table[1].tolist() == routed[1].tolist()


def test_a_batch_of_one(spec: EmotionModelSpec) -> None:
    """N = 1 has its own path: the scalar model's results and its checks, naming agent 0."""
    _compare([spec], steps=400, seed=11)
    _compare([spec.with_options(w=0.3, dwell=2)], steps=200, seed=12)
    good: dict[str, object] = {
        "facing": np.array([True]),
        "pitch_variance": np.array([30.0]),
        "face_motion_variance": np.array([0.5]),
    }
    cases: list[tuple[dict[str, object], str]] = [
        ({"pitch_variance": np.array([np.nan])}, r"agent 0: .* is nan"),
        ({"pitch_variance": np.array([-1.0])}, r"agent 0: .* outside its range"),
        ({"facing": np.array([None], dtype=object)}, "missing from the batch for agent 0"),
        ({"facing": None}, "missing from the batch for agent 0"),
        ({"pitch_variance": np.array([True])}, "got bool"),
        ({"pitch_variance": np.array([1.0, 2.0])}, r"shape \(1,\)"),
    ]
    for change, words in cases:
        batch = EmotionBatch(spec, 1)
        with pytest.raises(InputError, match=words):
            batch.step(good | change)
        assert batch.friend.tolist() == [spec.initial[0]]
    out = EmotionBatch(spec, 1).step(good | {"pitch_variance": None})  # the tree's default
    assert out.friend.shape == (1,) and out.level.dtype == np.int64
    alone = EmotionModel(spec).step({"facing": True, "face_motion_variance": 0.5})
    assert out.friend[0] == alone.friend


@pytest.mark.parametrize("n", [COUNT_FROM - 1, COUNT_FROM + 3])  # region searches, counts
@pytest.mark.parametrize("per_agent", [False, True])
def test_large_batches_equal_scalar_runs(spec: EmotionModelSpec, n: int, per_agent: bool) -> None:
    """Around the size where regions are counted instead of searched, with one ``w`` for
    all or one per agent (and per-agent dwell and rate limits), the batch is the scalar
    model bit for bit."""
    cycle = AbsorbedCycle(period=3.0, rise_time=1.0, rise=1.0, fall=2.0, phase=0.3)
    base = spec.with_options(absorbed=cycle)
    if per_agent:
        specs = [
            base.with_options(w=0.05 + 0.9 * (i % 7) / 7, dwell=1 + i % 3, rate_limit=1 + i % 2)
            for i in range(n)
        ]
    else:
        specs = [base] * n
    _compare(specs, steps=40, seed=n)


@pytest.mark.parametrize("n", [24, COUNT_FROM + 3])
@pytest.mark.parametrize(
    ("value", "words"),
    [(math.nan, "finite"), (math.inf, "finite"), (-1.0, "outside its range")],
)
def test_a_refused_value_leaves_a_batch_as_it_was(
    spec: EmotionModelSpec, n: int, value: float, words: str
) -> None:
    batch = EmotionBatch(spec, n)
    rng = np.random.default_rng(4)
    for _ in range(5):
        batch.step(_features(rng, n))
    before = (batch.friend, batch.level, batch.held)
    features = _features(rng, n)
    features["pitch_variance"][n // 2] = value
    with pytest.raises(InputError, match=words):
        batch.step(features)
    after = (batch.friend, batch.level, batch.held)
    assert all(np.array_equal(a, b) for a, b in zip(before, after, strict=True))


@pytest.mark.parametrize("n", [40, COUNT_FROM + 3])
def test_shared_thresholds_unlike_on_each_side(spec: EmotionModelSpec, n: int) -> None:
    """One set of friend thresholds and another of foe thresholds for every agent."""
    friend, foe = [0.5, 0.6, 0.95], [0.52, 0.7, 0.75]
    batch = EmotionBatch(spec, n, friend_thresholds=friend, foe_thresholds=foe)
    robots = [EmotionModel(_with_thresholds(spec, friend, foe)) for _ in range(n)]
    rng = np.random.default_rng(n)
    for _ in range(60):
        features = _features(rng, n)
        out = batch.step(features)
        records = [{k: v[i].item() for k, v in features.items()} for i in range(n)]
        expected = [robot.step(record) for robot, record in zip(robots, records, strict=True)]
        assert out.target.tolist() == [e.target for e in expected]
        assert out.level.tolist() == [e.level for e in expected]
        assert out.friend.tolist() == [e.friend for e in expected]


def _plain_or_not(features: dict[str, np.ndarray], kind: int) -> dict[str, object]:
    """The same values as plain arrays (kind 0), as lists, or with ints for one number."""
    if kind == 1:
        return {k: v.tolist() for k, v in features.items()}
    if kind == 2:  # whole numbers: the caller rounded them
        return features | {"pitch_variance": features["pitch_variance"].astype(int)}
    return dict(features)


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(SCALAR_BELOW, 3 * SCALAR_BELOW),
    w=st.floats(0.01, 0.99),
    dwell=st.integers(1, 6),
    rate_limit=st.integers(1, 3),
    phase=st.floats(0.0, 0.99),
    while_absorbed=st.sampled_from(WhileAbsorbed),
    kinds=st.lists(st.sampled_from([0, 0, 0, 1, 2]), min_size=150, max_size=150),
)
def test_levels_and_steps_held_equal_scalar_runs(
    spec: EmotionModelSpec,
    seed: int,
    n: int,
    w: float,
    dwell: int,
    rate_limit: int,
    phase: float,
    while_absorbed: WhileAbsorbed,
    kinds: list[int],
) -> None:
    """Level, target, self-absorbed and the steps each level has been held stay the scalar
    model's over long runs (levels held far beyond the dwell), whichever way each step's
    features come (plain float arrays, lists, ints), under both readings of absorption."""
    cycle = AbsorbedCycle(period=3.0, rise_time=1.0, rise=1.0, fall=2.0, phase=phase)
    model = spec.with_options(
        w=w, dwell=dwell, rate_limit=rate_limit, absorbed=cycle, while_absorbed=while_absorbed
    )
    batch = EmotionBatch(model, n)
    robots = [EmotionModel(model) for _ in range(n)]
    rng = np.random.default_rng(seed)
    for step, kind in enumerate(kinds):
        features = _features(rng, n)
        if step % 40 >= 20:  # a calm stretch: levels stay put for many steps
            features["pitch_variance"][:] = 30.0
        if kind == 2:
            features["pitch_variance"] = np.rint(features["pitch_variance"])
        out = batch.step(_plain_or_not(features, kind))
        expected = [
            robot.step({k: v[i].item() for k, v in features.items()})
            for i, robot in enumerate(robots)
        ]
        assert out.level.tolist() == [e.level for e in expected]
        assert out.target.tolist() == [e.target for e in expected]
        assert out.self_absorbed.tolist() == [e.self_absorbed for e in expected]
        assert out.steps.tolist() == [e.steps for e in expected]
        assert out.friend.tolist() == [e.friend for e in expected]
        if step % 7 == 0 or step > 140:
            assert batch.held.tolist() == [r.snapshot()["held"] for r in robots]
            assert batch.level.tolist() == [r.level for r in robots]


@pytest.mark.parametrize("n", [SCALAR_BELOW, 100])
def test_a_refused_value_midway_changes_nothing(spec: EmotionModelSpec, n: int) -> None:
    """After a refused value (NaN, infinite, negative) the batch goes on as if the step had
    not been taken: the same outputs and steps held as robots that never saw it."""
    model = spec.with_options(dwell=2, rate_limit=2)
    batch = EmotionBatch(model, n)
    robots = [EmotionModel(model) for _ in range(n)]
    rng = np.random.default_rng(n)
    for step in range(90):
        features = _features(rng, n)
        if step % 9 == 4:
            bad = {k: v.copy() for k, v in features.items()}
            bad["face_motion_variance"][step % n] = [math.nan, -math.inf, -2.0][step % 3]
            with pytest.raises(InputError, match=f"agent {step % n}"):
                batch.step(bad)
        out = batch.step(features)
        levels = [r.step({k: v[i].item() for k, v in features.items()}).level
                  for i, r in enumerate(robots)]  # fmt: skip
        assert out.level.tolist() == levels
        assert batch.held.tolist() == [r.snapshot()["held"] for r in robots]


@pytest.mark.parametrize(("dwell", "rate_limit"), [(1, 7), (3000, 1)])
def test_level_tables_too_large_or_unusual_limits(
    spec: EmotionModelSpec, dwell: int, rate_limit: int
) -> None:
    """A dwell too long for the level table steps the general way; a rate limit above the
    levels' span moves straight to the target; both as the scalar model."""
    _compare([spec.with_options(w=0.4, dwell=dwell, rate_limit=rate_limit)] * 40, steps=60, seed=9)
