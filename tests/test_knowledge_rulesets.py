"""Rule sets: folders, manifests, includes, ``extends`` and explicit overrides."""

from __future__ import annotations

from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules import compile_rule_set

from .conftest import EXTENDS_DEFAULT, WriteRuleSet

COLD_AGAIN = """\
kind: conditional-questions
version: 1
questions:
  QUESTION/TEMPERATURE/COLD:
    {override}
    speech: ["Are you cold?"]
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
    reply:
      AFFIRMATIVE: "Let me warm you up."
      NEGATIVE: "Good."
      NOTHING: "Hello?"
      OTHERS: "I see."
"""


def test_default_rule_set_loads() -> None:
    kb = er.load_default()
    assert kb.name == "default"
    assert {"QUESTION/TEMPERATURE/COLD", "REQUEST/TOUCH/HEAD"} <= set(kb.questions)
    assert {"PAPER-TABLE-2", "PAPER-TABLE-4"} <= set(kb.priority_tables)


def test_user_rule_set_extends_default_and_adds(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT,
            "concepts.yaml": "kind: concept-hierarchy\nversion: 1\nconcepts:\n"
            "  HUNGER-CHECK: {is_a: STATE}\n",
        }
    )
    kb = er.load(root)
    assert kb.name == "mine"
    assert "HUNGER-CHECK" in kb.concepts
    assert "REQUEST/TOUCH/HEAD" in kb.questions  # inherited


def test_silent_redefinition_is_an_error(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {"ruleset.yaml": EXTENDS_DEFAULT, "q.yaml": COLD_AGAIN.replace("{override}", "")}
    )
    kb, found = compile_rule_set(root)
    assert kb is None
    [error] = [d for d in found if d.is_error]
    assert error.code == "E303"
    assert (Path(error.location.file).name, error.location.line) == ("q.yaml", 4)
    assert "questions.yaml" in error.message  # names where it was first defined
    assert "override: true" in (error.hint or "")


def test_explicit_override_replaces_the_entry(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT,
            "q.yaml": COLD_AGAIN.replace("{override}", "override: true"),
        }
    )
    kb = er.load(root)
    assert kb.questions["QUESTION/TEMPERATURE/COLD"].speech == ("Are you cold?",)
    assert er.load_default().questions["QUESTION/TEMPERATURE/COLD"].speech[0] == "Is it cold now?"


def test_override_within_one_rule_set_is_still_an_error(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT,
            "a.yaml": COLD_AGAIN.replace("QUESTION/TEMPERATURE/COLD", "QUESTION/DIZZY").replace(
                "{override}", ""
            ),
            "b.yaml": COLD_AGAIN.replace("QUESTION/TEMPERATURE/COLD", "QUESTION/DIZZY").replace(
                "{override}", "override: true"
            ),
        }
    )
    _, found = compile_rule_set(root)
    assert [d.code for d in found if d.is_error] == ["E303"]


def test_override_of_nothing(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT,
            "a.yaml": COLD_AGAIN.replace("QUESTION/TEMPERATURE/COLD", "QUESTION/DIZZY").replace(
                "{override}", "override: true"
            ),
        }
    )
    _, found = compile_rule_set(root)
    assert [d.code for d in found if d.is_error] == ["E304"]


def test_include_selects_files(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT + "include: ['kept/**/*.yaml']\n",
            "kept/deep/c.yaml": "kind: concept-hierarchy\nversion: 1\nconcepts: {KEPT: null}\n",
            "ignored.yaml": "kind: nonsense\n",
        }
    )
    kb = er.load(root)
    assert "KEPT" in kb.concepts


def test_include_of_a_missing_file_suggests_one(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT + "include: [questins.yaml]\n",
            "questions.yaml": "kind: concept-hierarchy\nversion: 1\nconcepts: {A: null}\n",
        }
    )
    _, found = compile_rule_set(root)
    [error] = [d for d in found if d.is_error]
    assert error.code == "E204"
    assert error.hint == "did you mean `questions.yaml`?"


def test_extends_a_folder_inside(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "ruleset.yaml": "kind: rule-set\nversion: 1\nextends: base\ninclude: [top.yaml]\n",
            "top.yaml": "kind: concept-hierarchy\nversion: 1\nconcepts:\n  B: {is_a: A}\n",
            "base/ruleset.yaml": "kind: rule-set\nversion: 1\n",
            "base/c.yaml": "kind: concept-hierarchy\nversion: 1\nconcepts: {A: null}\n",
        }
    )
    kb = er.load(root)
    assert kb.concepts.is_a("B", "A")


def test_single_file_is_checked_on_top_of_the_default(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "q.yaml": COLD_AGAIN.replace("QUESTION/TEMPERATURE/COLD", "QUESTION/DIZZY").replace(
                "{override}", ""
            )
        }
    )
    kb = er.load(root / "q.yaml")
    assert "QUESTION/DIZZY" in kb.questions and "REQUEST/TOUCH/HEAD" in kb.questions


def test_manifest_elsewhere_is_an_error(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {"ruleset.yaml": EXTENDS_DEFAULT, "sub/other.yaml": "kind: rule-set\nversion: 1\n"}
    )
    _, found = compile_rule_set(root)
    assert [d.code for d in found if d.is_error] == ["E206"]


def test_empty_folder(tmp_path: Path) -> None:
    _, found = compile_rule_set(tmp_path)
    assert [d.code for d in found] == ["E205"]


def test_missing_path(tmp_path: Path) -> None:
    _, found = compile_rule_set(tmp_path / "nope")
    assert [d.code for d in found] == ["E001"]


def test_load_raises_rule_set_error_with_every_diagnostic(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"a.yaml": "kind: nope\nversion: 1\n", "b.yaml": "version: 1\n"})
    with pytest.raises(er.RuleSetError) as raised:
        er.load(root)
    assert [d.code for d in raised.value.diagnostics] == ["E102", "E101"]
    assert "(and 1 more error)" in str(raised.value)
    assert isinstance(raised.value, er.EmpathyRulesError)
