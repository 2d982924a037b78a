"""Partial overrides: one field of a model, a tree or a threshold, without copying the entry."""

from __future__ import annotations

import pytest

import empathy_rules as er
from tests.conftest import EXTENDS_DEFAULT, WriteRuleSet

MODEL = """\
kind: emotion-model
version: 1
models:
  default:
    override: merge
    w: 0.2
    absorbed: {period: 60.0}
"""
TREE = """\
kind: decision-trees
version: 1
trees:
  low-variance:
    override: merge
    patch:
      /root/branches/0/then/branches/0/when/le: 900.0
"""
THRESHOLD = """\
kind: device-profile
version: 1
profiles:
  default:
    override: merge
    touch: {touch_threshold: 0.3}
"""


def _load(write_rule_set: WriteRuleSet, name: str, text: str) -> er.KnowledgeBase:
    return er.load(write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, name: text}))


def test_one_field_of_an_emotion_model(write_rule_set: WriteRuleSet) -> None:
    """The complaint: changing `w` meant copying the whole model."""
    base = er.load_default().emotion.models["default"]
    mine = _load(write_rule_set, "model.yaml", MODEL).emotion.models["default"]
    assert mine.w == 0.2 and mine.absorbed.period == 60.0
    # everything else is the base's: the mapping merged key by key
    assert mine.absorbed.rise == base.absorbed.rise and mine.dwell == base.dwell
    assert mine.levels == base.levels and mine.tree == base.tree


def test_one_threshold_of_a_tree_inside_its_lists(write_rule_set: WriteRuleSet) -> None:
    kb = _load(write_rule_set, "trees.yaml", TREE)
    mine, base = kb.emotion.trees["low-variance"], er.load_default().emotion.trees["low-variance"]
    facing = {"facing": 1.0, "face_motion_variance": 1.0}
    assert base.evaluate({**facing, "pitch_variance": 950.0}) != mine.evaluate(
        {**facing, "pitch_variance": 950.0}
    )
    assert base.evaluate({**facing, "pitch_variance": 500.0}) == mine.evaluate(
        {**facing, "pitch_variance": 500.0}
    )


def test_one_threshold_of_a_device_profile(write_rule_set: WriteRuleSet) -> None:
    base = er.load_default().devices["default"].touch
    mine = _load(write_rule_set, "profile.yaml", THRESHOLD).devices["default"].touch
    assert base is not None and mine is not None
    assert mine.touch_threshold == 0.3 and mine.release_threshold == base.release_threshold
    assert mine.sensors == base.sensors


def test_null_deletes_a_key(write_rule_set: WriteRuleSet) -> None:
    text = MODEL.replace("    w: 0.2\n", "    w: 0.2\n    description: null\n")
    assert _load(write_rule_set, "model.yaml", text).emotion.models["default"].w == 0.2


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        (TREE.replace("/branches/0/when", "/branches/7/when"), 7,
         "`/root/branches/0/then/branches` has 3 items, no index `7`"),
        (TREE.replace("/when/le", "/wehn/le"), 7, "did you mean `when`?"),
        (MODEL.replace("    w: 0.2\n", "    dwel: null\n"), 6, "did you mean `dwell`?"),
        (TREE.replace("/root", "root"), 7, "is not a JSON Pointer"),
    ],
)  # fmt: skip
def test_a_path_the_base_lacks_is_e240_at_the_users_line(
    write_rule_set: WriteRuleSet, text: str, line: int, words: str
) -> None:
    name = "trees.yaml" if "decision-trees" in text else "model.yaml"
    problems = er.check(write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, name: text}))
    errors = [p for p in problems if p.is_error]
    assert [p.code for p in errors] == ["E240"], [p.format() for p in problems]
    found = errors[0]
    assert found.location.file.endswith(name) and found.location.line == line
    assert words in found.message + (found.hint or "")


def test_nothing_to_merge_into_is_e241(write_rule_set: WriteRuleSet) -> None:
    text = MODEL.replace("  default:", "  defualt:")
    problems = er.check(write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "model.yaml": text}))
    assert [p.code for p in problems if p.is_error] == ["E241"]
    assert problems[0].location.line == 4


def test_a_merged_value_is_checked_at_the_users_line(write_rule_set: WriteRuleSet) -> None:
    problems = er.check(
        write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "model.yaml": MODEL.replace("0.2", "7")})
    )
    errors = [p for p in problems if p.is_error]
    assert [p.code for p in errors] == ["E104"] and errors[0].location.line == 6
