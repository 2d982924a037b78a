"""The vectorised emotion model gives the scalar model's results, bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from empathy_rules.emotion import EmotionBatch, EmotionModel, EmotionModelSpec, LevelRow
from empathy_rules.errors import InputError
from empathy_rules.knowledge import KnowledgeBase, load
from tests.emotion_support import emotion_rules


@pytest.fixture(scope="module")
def kb(tmp_path_factory: pytest.TempPathFactory) -> KnowledgeBase:
    return load(emotion_rules(tmp_path_factory.mktemp("emotion") / "rules"))


@pytest.fixture(scope="module")
def spec(kb: KnowledgeBase) -> EmotionModelSpec:
    value: EmotionModelSpec = kb.section("emotion-models")["default"]
    return value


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
    _compare(specs, steps=400, seed=1)


@settings(max_examples=20, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 12),
    w=st.floats(0.01, 0.99),
    dwell=st.integers(1, 4),
)
def test_batch_equals_scalar_property(
    spec: EmotionModelSpec, seed: int, n: int, w: float, dwell: int
) -> None:
    _compare([spec.with_options(w=w, dwell=dwell)] * n, steps=60, seed=seed)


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
