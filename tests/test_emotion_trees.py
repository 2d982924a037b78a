"""Decision trees as data (paper 001, Figures 2 and 3) and the emotion kinds' diagnostics."""

from __future__ import annotations

import shutil
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from empathy_rules import KnowledgeBase, compile_rule_set, load
from empathy_rules.diagnostics import Diagnostic
from empathy_rules.emotion import Band, DecisionTree
from empathy_rules.errors import InputError
from empathy_rules.knowledge.resources import bundled
from tests import emotion_support
from tests.emotion_support import emotion_rules

kb = emotion_support.kb  # the shared fixture


def compiled(
    tmp_path: Path, extra: str, *, replace: dict[str, str] | None = None, devices: bool = True
) -> tuple[KnowledgeBase | None, list[Diagnostic]]:
    root = emotion_rules(tmp_path / "rules")
    if not devices:
        shutil.rmtree(root / "devices")
    for name, text in (replace or {}).items():
        (root / name).write_text(textwrap.dedent(text), encoding="utf-8")
    if extra:
        (root / "extra.yaml").write_text(textwrap.dedent(extra), encoding="utf-8")
    return compile_rule_set(root)


def codes(diagnostics: list[Diagnostic]) -> list[str]:
    return [d.code for d in diagnostics]


# -- the bundled trees ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("tree", "facing", "p", "m", "expected"),
    [
        ("low-variance", True, 500.0, 1.0, (1.0, 0.0)),
        ("low-variance", True, 500.0, 2.0, (0.0, 1.0)),
        ("low-variance", True, 5000.0, 1.0, (0.0, 1.0)),
        ("low-variance", True, 0.5, 1.0, (0.0, 1.0)),  # silent
        ("low-variance", False, 500.0, 1.0, (0.0, 1.0)),  # turned away
        ("low-variance", True, 1000.0, 1.5, (1.0, 0.0)),  # closed upper ends
        ("medium-variance", True, 5000.0, 2.0, (1.0, 0.0)),
        (
            "medium-variance",
            True,
            20000.0,
            2.0,
            (1.0, 0.0),
        ),  # the overlap goes to the desired class
        ("medium-variance", True, 5000.0, 4.0, (0.0, 1.0)),
        ("high-variance", True, 20000.0, 5.0, (1.0, 0.0)),
        ("high-variance", True, 5000.0, 5.0, (0.0, 1.0)),  # medium pitch: not high as printed
        ("high-variance", True, 20000.0, 2.0, (0.0, 1.0)),
        ("either", True, 30.0, 0.0, (1.0, 0.0)),  # pitch only
        ("either", True, 0.0, 3.0, (1.0, 0.0)),  # motion only
        ("either", True, 0.0, 0.1, (0.0, 1.0)),  # neither
        ("either", 0.2, 30.0, 3.0, (0.0, 1.0)),  # facing as a 0-1 value
    ],
)
def test_figures_2_and_3(
    kb: KnowledgeBase, tree: str, facing: Any, p: float, m: float, expected: tuple[float, float]
) -> None:
    record = {"facing": facing, "pitch_variance": p, "face_motion_variance": m}
    decision_tree = kb.section("decision-trees")[tree]
    assert decision_tree.evaluate(record) == expected
    friend, foe = decision_tree.evaluate_batch({k: np.array([v]) for k, v in record.items()}, 1)
    assert (float(friend[0]), float(foe[0])) == expected


def test_the_four_behaviours_are_bundled(kb: KnowledgeBase) -> None:
    behaviours = kb.section("emotion-behaviours")
    assert sorted(behaviours) == ["either", "high", "low", "medium"]
    trees = kb.section("decision-trees")
    for behaviour in behaviours.values():
        assert trees[behaviour.tree].features == {
            "facing",
            "pitch_variance",
            "face_motion_variance",
        }


def without_overlap_flags() -> dict[str, str]:
    """The bundled trees without their ``overlap: first-wins`` (the paper's overlap unmarked)."""
    text = (bundled("rules/default") / "emotion" / "trees.yaml").read_text(encoding="utf-8")
    lines = [
        x for x in text.splitlines() if x.strip().split("#")[0].strip() != "overlap: first-wins"
    ]
    return {"emotion/trees.yaml": "\n".join(lines) + "\n"}


def test_the_papers_overlap_is_marked_meant(tmp_path: Path) -> None:
    """The bundled default's own W701 leaked into every check; it is marked meant."""
    kb, diagnostics = compiled(tmp_path, "")
    assert kb is not None and codes(diagnostics) == []


def test_the_check_reports_the_papers_overlap(tmp_path: Path) -> None:
    kb, diagnostics = compiled(tmp_path, "", replace=without_overlap_flags())
    assert kb is not None
    overlaps = [d for d in diagnostics if d.code == "W701"]
    assert len(overlaps) == 3  # one per variance tree: medium (1000, 40000] vs high (10000, 40000]
    for d in overlaps:
        assert "(10000, 40000]" in d.message and "(1000, 40000]" in d.message
        assert d.location.file.endswith("trees.yaml")
        assert "trees.yaml:" in d.message  # the other sibling's location
        assert d.location.line > 1
    assert codes(diagnostics) == ["W701"] * 3


def test_compiling_twice_gives_equal_values(tmp_path: Path) -> None:
    first = load(emotion_rules(tmp_path / "a"))
    second = load(emotion_rules(tmp_path / "b"))
    for section in ("decision-trees", "emotion-models", "emotion-games", "emotion-behaviours"):
        assert dict(first.section(section)) == dict(second.section(section))


# -- diagnostics ---------------------------------------------------------------------------------
TREE = """\
kind: decision-trees
version: 1
trees:
  mine:
    root:
      feature: {feature}
      branches:
        - when: {first}
          then: {{friend: 1.0, foe: 0.0}}
        - when: {second}
          then: {{friend: 0.5, foe: 0.0}}
      else: {{friend: 0.0, foe: 1.0}}
"""


def tree(
    feature: str = "pitch_variance",
    first: str = "{gt: 1.0, le: 10.0}",
    second: str = "{gt: 10.0, le: 20.0}",
) -> str:
    return TREE.format(feature=feature, first=first, second=second)


def test_a_clean_tree_has_no_diagnostic(tmp_path: Path) -> None:
    kb, diagnostics = compiled(tmp_path, tree())
    assert kb is not None and "mine" in kb.section("decision-trees")
    assert codes(diagnostics) == []


def test_band_bounds_out_of_order(tmp_path: Path) -> None:
    kb, diagnostics = compiled(tmp_path, tree(first="{gt: 1000.0, le: 1.0}"))
    assert kb is None
    [error] = [d for d in diagnostics if d.code == "E701"]
    assert (Path(error.location.file).name, error.location.line, error.location.column) == (
        "extra.yaml",
        8,
        17,
    )
    assert "out of order" in error.message


def test_overlapping_siblings(tmp_path: Path) -> None:
    _, diagnostics = compiled(tmp_path, tree(second="{gt: 5.0, le: 20.0}"))
    [warning] = [d for d in diagnostics if d.code == "W701" and "extra" in d.location.file]
    assert warning.location.line == 10
    assert "extra.yaml:8:17" in warning.message  # the first sibling's location
    assert "(5, 10]" in warning.message


def test_gapped_siblings(tmp_path: Path) -> None:
    _, diagnostics = compiled(
        tmp_path, tree(first="{gt: 1.0, lt: 10.0}", second="{gt: 10.0, le: 20.0}")
    )
    [warning] = [d for d in diagnostics if d.code == "W702"]
    assert "[10, 10]" in warning.message and "extra.yaml:8:17" in warning.message
    assert warning.location.line == 10
    _, diagnostics = compiled(tmp_path / "b", tree(second="{gt: 15.0, le: 20.0}"))
    [warning] = [d for d in diagnostics if d.code == "W702"]
    assert "(10, 15]" in warning.message


def test_unknown_feature_is_an_error(tmp_path: Path) -> None:
    kb, diagnostics = compiled(tmp_path, tree(feature="pitch_varience"))
    assert kb is None
    [error] = [d for d in diagnostics if d.code == "E704"]
    assert (error.location.line, error.location.column) == (6, 16)
    assert error.hint is not None and "pitch_variance" in error.hint


def test_without_a_device_profile_every_feature_is_an_error(tmp_path: Path) -> None:
    kb, diagnostics = compiled(tmp_path, "", devices=False)
    assert kb is None
    errors = [d for d in diagnostics if d.code == "E704"]
    assert errors and all("no device profile" in d.message for d in errors)


def test_mixed_tests_and_types(tmp_path: Path) -> None:
    _, diagnostics = compiled(tmp_path, tree(second="{in: [low]}"))
    assert "E702" in codes(diagnostics)
    text = tree().replace("    root:", "    defaults: {pitch_variance: loud}\n    root:")
    _, diagnostics = compiled(tmp_path / "b", text)
    assert "E703" in codes(diagnostics)
    text = tree().replace("    root:", "    defaults: {bpm: 0}\n    root:")
    kb, diagnostics = compiled(tmp_path / "c", text)
    assert kb is not None and "W703" in codes(diagnostics)


MODEL = (bundled("rules/default/emotion/model.yaml")).read_text(encoding="utf-8")


def model(old: str, new: str) -> str:
    assert old in MODEL
    return MODEL.replace(old, new)


@pytest.mark.parametrize(
    ("old", "new", "code", "line"),
    [
        ("w: 0.05 ", "w: 1.5 ", "E104", 10),
        ("w: 0.05 ", "w: 0 ", "E104", 10),
        # .nan and .inf are refused by the loader (E014) before the emotion checks see them
        ("w: 0.05 ", "w: .nan ", "E014", 10),
        ("rise: 0.1 ", "rise: .inf ", "E014", 20),
        ("phase: 0.0 ", "phase: .nan ", "E014", 23),
        ("{level: 2, above: 0.65,", "{level: 2, above: 0.85,", "E705", 26),
        ("{level: -2, above: 0.65,", "{level: -2, above: 0.45,", "E705", 31),
        (
            "initial: {friend: 0.25, foe: 0.25, absorbed: 0.5}",
            "initial: {friend: 0, foe: 0, absorbed: 0}",
            "E707",
            15,
        ),
        ("rise_time: 10.0", "rise_time: 40.0", "E708", 16),
        ("tree: low-variance", "tree: low-varience", "E709", 9),
        (
            "      - {level: 1, above: 0.55, face: content, motion: approach-1, "
            "steps: 1, score: 1}\n",
            "",
            "E706",
            25,
        ),
        ("{level: 0, face", "{level: 0, above: 0.5, face", "E706", 29),
    ],
)
def test_bad_models_are_located(tmp_path: Path, old: str, new: str, code: str, line: int) -> None:
    kb, diagnostics = compiled(tmp_path, "", replace={"emotion/model.yaml": model(old, new)})
    assert kb is None
    found = [d for d in diagnostics if d.code == code]
    assert found, diagnostics
    assert found[0].location.file.endswith("model.yaml")
    assert found[0].location.line == line
    if code == "E709":
        assert found[0].hint is not None and "low-variance" in found[0].hint


def test_a_linear_fall_must_return_to_zero(tmp_path: Path) -> None:
    """E708 applies to the linear fall; an exponential fall never needs to reach 0."""
    slow = model("fall: 0.2 ", "fall: 0.01 ")
    kb, _ = compiled(tmp_path / "a", "", replace={"emotion/model.yaml": slow})
    assert kb is not None
    linear = slow.replace("fall_shape: exponential", "fall_shape: linear")
    kb, diagnostics = compiled(tmp_path / "b", "", replace={"emotion/model.yaml": linear})
    assert kb is None
    found = [d for d in diagnostics if d.code == "E708"]
    assert found and found[0].location.line == 16


def test_while_absorbed_is_data(tmp_path: Path) -> None:
    from empathy_rules.emotion import WhileAbsorbed

    text = model("while_absorbed: neutral", "while_absorbed: rate-limited")
    kb, _ = compiled(tmp_path, "", replace={"emotion/model.yaml": text})
    assert kb is not None
    assert kb.section("emotion-models")["default"].while_absorbed is WhileAbsorbed.RATE_LIMITED
    text = model("while_absorbed: neutral", "while_absorbed: sulking")
    kb, diagnostics = compiled(tmp_path / "b", "", replace={"emotion/model.yaml": text})
    assert kb is None
    [error] = [d for d in diagnostics if d.code == "E104"]
    assert error.location.line == 14 and "sulking" in error.message


# -- the feature vocabulary ----------------------------------------------------------------------
def test_the_vocabulary_covers_the_devices_numbers(kb: KnowledgeBase) -> None:
    """Every numeric or true/false feature the device layer reports has a domain."""
    from empathy_rules.devices import AUDIO_FEATURES, VISUAL_FEATURES

    domains = kb.section("emotion-features")
    assert set(domains) == set(VISUAL_FEATURES + AUDIO_FEATURES) - {"pitch_band"}
    flags = {name for name, d in domains.items() if d.flag}
    assert flags == {"facing", "face_jitter", "face_continuous_motion", "face_no_motion"}
    for name in ("pitch_variance", "face_motion_variance", "pitch_variance_cents"):
        assert (domains[name].lower, domains[name].upper) == (0.0, float("inf"))  # variances
    for tree in kb.section("decision-trees").values():  # every tree carries it
        assert dict(tree.domains) == {k: domains[k] for k in tree.features}


def test_bundled_trees_check_the_vocabulary(kb: KnowledgeBase) -> None:
    t = kb.section("decision-trees")["either"]
    liked: dict[str, object] = {"facing": True, "pitch_variance": 30.0, "face_motion_variance": 0.5}
    assert t.evaluate(liked) == (1.0, 0.0)
    assert t.evaluate(liked | {"facing": 1}) == t.evaluate(liked | {"facing": np.bool_(True)})
    changes: list[tuple[dict[str, object], str]] = [
        ({"pitch_variance": True}, "got bool"),
        ({"facing": 1.5}, r"outside its range \[0, 1\]"),
        ({"face_motion_variance": -0.5}, r"outside its range \[0, inf\)"),
    ]
    for change, words in changes:
        with pytest.raises(InputError, match=words):
            t.evaluate(liked | change)
        with pytest.raises(InputError, match=words.replace("got bool", "got booleans")):
            t.evaluate_batch({k: np.array([v]) for k, v in (liked | change).items()}, 1)


def test_a_tree_without_vocabulary_reads_bools_as_numbers(kb: KnowledgeBase) -> None:
    from empathy_rules.emotion import FeatureDomain

    bare = DecisionTree("bare", kb.section("decision-trees")["low-variance"].root)
    record = {"facing": True, "pitch_variance": True, "face_motion_variance": 0.5}
    assert bare.evaluate(record) == (0.0, 1.0)  # the tree alone cannot know what they mean
    assert bare.evaluate(record | {"face_motion_variance": -1.0}) == (0.0, 1.0)
    strict = bare.with_domains(kb.section("emotion-features"))
    with pytest.raises(InputError, match=r"`pitch_variance` .* got bool"):
        strict.evaluate(record)
    with pytest.raises(InputError, match="outside its range"):
        strict.evaluate(record | {"pitch_variance": 30.0, "face_motion_variance": -1.0})
    assert set(strict.domains) == strict.features  # only the features it reads
    with pytest.raises(InputError, match="no `min` or `max`"):
        FeatureDomain("flag", 0.0, 2.0)
    with pytest.raises(InputError, match="empty"):
        FeatureDomain("number", 5.0, 1.0)
    with pytest.raises(InputError, match="outside its range"):
        DecisionTree(
            "neg",
            bare.root,
            {"pitch_variance": -1.0},
            domains={"pitch_variance": FeatureDomain(lower=0.0)},
        )


VOCABULARY = """\
kind: emotion-model
version: 1
features:
  %s
"""


@pytest.mark.parametrize(
    ("feature", "code", "words"),
    [
        ("loudness: {type: number, min: 5.0, max: 1.0}", "E713", "empty"),
        ("loudness: {type: flag, max: 2.0}", "E104", "should not be valid"),  # no min/max
        ("loudness: {type: count}", "E104", "'count' is not one of ['number', 'flag']"),
        ("loudness: {min: 0.0}", "E104", "'type' is a required property"),
        ("facing: {type: flag}", "E303", "defined again"),
        ("loudness: {type: number, min: .nan}", "E014", "`.nan` is not finite"),
    ],
)
def test_bad_vocabulary_is_located(tmp_path: Path, feature: str, code: str, words: str) -> None:
    kb, diagnostics = compiled(tmp_path, VOCABULARY % feature)
    assert kb is None
    [error] = [d for d in diagnostics if d.code == code]
    assert words in error.message
    if code == "E303":  # reported at whichever of the two definitions is read second
        assert "model.yaml" in error.message + error.location.file
    else:
        assert error.location.file.endswith("extra.yaml") and error.location.line == 4


def test_a_misspelt_vocabulary_name_is_an_error(tmp_path: Path) -> None:
    """A name no device provides would check nothing: E713 at the key, with a suggestion."""
    kb, diagnostics = compiled(tmp_path, VOCABULARY % "pitch_varianse: {type: number, min: 0.0}")
    assert kb is None
    [error] = [d for d in diagnostics if d.code == "E713"]
    assert (Path(error.location.file).name, error.location.line, error.location.column) == (
        "extra.yaml",
        4,
        3,
    )
    assert "`pitch_varianse`, which no device provides" in error.message
    assert error.hint == "did you mean `pitch_variance`?"
    _, diagnostics = compiled(tmp_path / "b", VOCABULARY % "loudness: {type: number}")
    [error] = [d for d in diagnostics if d.code == "E713"]
    assert error.hint is not None and error.hint.startswith("device features: bpm, ")


def test_the_vocabulary_stands_alone(tmp_path: Path, kb: KnowledgeBase) -> None:
    """A document of the `emotion-model` kind may hold only the feature vocabulary."""
    models, features = MODEL.split("\nfeatures:\n")
    alone = "kind: emotion-model\nversion: 1\nfeatures:\n" + features
    split, diagnostics = compiled(tmp_path, alone, replace={"emotion/model.yaml": models + "\n"})
    assert split is not None, diagnostics
    assert dict(split.section("emotion-features")) == dict(kb.section("emotion-features"))
    trees = split.section("decision-trees")
    assert {k: dict(t.domains) for k, t in trees.items()} == {
        k: dict(t.domains) for k, t in kb.section("decision-trees").items()
    }
    _, diagnostics = compiled(tmp_path / "b", "kind: emotion-model\nversion: 1\n")
    assert "E104" in codes(diagnostics)  # neither models nor features


def test_a_default_outside_the_vocabulary(tmp_path: Path) -> None:
    text = tree().replace("    root:", "    defaults: {pitch_variance: -1.0}\n    root:")
    kb, diagnostics = compiled(tmp_path, text)
    assert kb is None
    [error] = [d for d in diagnostics if d.code == "E713"]
    assert (error.location.file.endswith("extra.yaml"), error.location.line) == (True, 5)
    assert "pitch_variance" in error.message and "[0, inf)" in error.message


def test_a_flag_compared_as_a_category(tmp_path: Path) -> None:
    text = tree(feature="facing", first="{in: [true]}", second="{in: [false]}")
    kb, diagnostics = compiled(tmp_path, text)
    assert kb is None
    [error] = [d for d in diagnostics if d.code == "E713"]
    assert error.location.line == 6 and "declares it a flag" in error.message


def test_bad_games_are_located(tmp_path: Path) -> None:
    games = bundled("rules/default/emotion/games.yaml").read_text(encoding="utf-8")
    bad = games.replace(
        "    model: default\n    seconds: 60\n    start",
        "    model: defualt\n    seconds: 60\n    start",
        1,
    ).replace("start: 150", "start: 500")
    kb, diagnostics = compiled(tmp_path, "", replace={"emotion/games.yaml": bad})
    assert kb is None
    assert "E711" in codes(diagnostics)
    bad = games.replace("model: default", "model: defualt", 1)
    kb, diagnostics = compiled(tmp_path / "b", "", replace={"emotion/games.yaml": bad})
    [error] = [d for d in diagnostics if d.code == "E710"]
    assert error.location.line == 11 and error.hint is not None and "default" in error.hint
    bad = games.replace("tree: either", "tree: neither")
    _, diagnostics = compiled(tmp_path / "c", "", replace={"emotion/games.yaml": bad})
    assert "E709" in codes(diagnostics)


# -- the compiled forms agree --------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(0, 1), st.floats(0, 50000), st.floats(0, 12)), min_size=1, max_size=40
    )
)
def test_closures_and_numpy_arrays_agree(
    kb: KnowledgeBase, rows: list[tuple[float, float, float]]
) -> None:
    n = len(rows)
    arrays = {
        "facing": np.array([r[0] for r in rows]),
        "pitch_variance": np.array([r[1] for r in rows]),
        "face_motion_variance": np.array([r[2] for r in rows]),
    }
    for decision_tree in kb.section("decision-trees").values():
        friend, foe = decision_tree.evaluate_batch(arrays, n)
        for i, (facing, p, m) in enumerate(rows):
            record = {"facing": facing, "pitch_variance": p, "face_motion_variance": m}
            assert decision_tree.evaluate(record) == (friend[i], foe[i])


def test_categories_and_defaults(kb: KnowledgeBase) -> None:
    from empathy_rules.emotion import Branch, Categories, Leaf, Split

    root = Split(
        "pitch_band", (Branch(Categories(("low", "medium")), Leaf(1.0, 0.0)),), Leaf(0.0, 1.0)
    )
    t = DecisionTree("bands", root, {"pitch_band": "high"})
    assert t.evaluate({"pitch_band": "low"}) == (1.0, 0.0)
    assert t.evaluate({}) == (0.0, 1.0)  # the default
    assert t.evaluate({"pitch_band": None}) == (0.0, 1.0)  # bpm-style None: the default
    friend, _ = t.evaluate_batch({"pitch_band": np.array(["low", "high", "medium"])}, 3)
    assert friend.tolist() == [1.0, 0.0, 1.0]
    with pytest.raises(InputError, match="category"):
        t.evaluate({"pitch_band": 2.5})
    with pytest.raises(InputError):
        Band(2.0, 1.0)


def test_batch_bad_inputs(kb: KnowledgeBase) -> None:
    t = kb.section("decision-trees")["low-variance"]
    good = {
        "facing": np.ones(3),
        "pitch_variance": np.ones(3) * 30,
        "face_motion_variance": np.ones(3),
    }
    with pytest.raises(InputError, match="agent 1"):
        t.evaluate_batch(good | {"pitch_variance": np.array([30.0, np.nan, 3.0])}, 3)
    with pytest.raises(InputError, match="shape"):
        t.evaluate_batch(good | {"pitch_variance": np.ones(4)}, 3)
    with pytest.raises(InputError, match="numbers"):
        t.evaluate_batch(good | {"pitch_variance": np.array(["a", "b", "c"])}, 3)
    with pytest.raises(InputError, match="missing"):
        t.evaluate_batch({"pitch_variance": np.ones(3)}, 3)
    bare = DecisionTree("bare", t.root)  # no vocabulary: any finite number
    huge = np.array([-np.finfo(np.float64).max, 30.0, np.finfo(np.float64).max])
    bare.evaluate_batch(good | {"pitch_variance": huge}, 3)
    for bad in (-np.inf, np.inf, np.nan):
        with pytest.raises(InputError, match=f"of agent 1 is {bad}: features must be finite"):
            bare.evaluate_batch(good | {"pitch_variance": np.array([30.0, bad, 3.0])}, 3)


def test_bundled_default_emotion_part() -> None:
    """The bundled default adds no emotion diagnostic (the paper's overlap is marked meant)."""
    kb, diagnostics = compile_rule_set()
    assert [d.code for d in diagnostics if d.code[1] == "7"] == []
    if kb is not None:  # the whole default compiles once every area is in place
        assert "default" in kb.section("emotion-models")
        assert kb.section("emotion-models")["default"].tree is not None


def test_compiled_values_are_hashable(kb: KnowledgeBase) -> None:
    spec = kb.section("emotion-models")["default"]
    assert hash(spec) == hash(spec.with_options())
    assert len(set(kb.section("decision-trees").values())) == 4


@pytest.mark.parametrize(
    ("old", "new", "line"),
    [
        ("spread: 0.35, persistence: 0.8}", "spread: 1e300, persistence: 0.8}", 34),
        ("seconds: 60\n    start", "seconds: 1e300\n    start", 12),
        ("reach: 150", "reach: 100000000000", 25),
    ],
)
def test_game_numbers_have_finite_ranges(tmp_path: Path, old: str, new: str, line: int) -> None:
    """`spread: 1e300` and friends are schema errors at their line, never a run-time hang."""
    games = (bundled("rules/default") / "emotion" / "games.yaml").read_text(encoding="utf-8")
    assert old in games
    kb, diagnostics = compiled(
        tmp_path, "", replace={"emotion/games.yaml": games.replace(old, new, 1)}
    )
    assert kb is None
    found = [d for d in diagnostics if d.code == "E104"]
    at = [(d.location.file.rsplit("/", 1)[-1], d.location.line) for d in found if d.location]
    assert ("games.yaml", line) in at, at
