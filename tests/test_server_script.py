"""The session-script kind: paper 000 §4.1 as a file, and its diagnostics."""

from __future__ import annotations

from pathlib import Path

import empathy_rules as er
from empathy_rules import compile_rule_set
from tests.conftest import WriteRuleSet

EXTENDS_DEFAULT = "kind: rule-set\nversion: 1\nname: mine\nextends: default\n"

SCRIPT = """\
kind: session-script
version: 1
scripts:
  mine:
    policy: {policy}
    profile: {profile}
    steps:
      - ask: QUESTION/TEMPERATURE/COLD
        pause: 2
      - ask: {question}
        repeat: 2
"""


def _script(**names: str) -> str:
    values = {"policy": "dbc", "profile": "default", "question": "REQUEST/TOUCH/HEAD", **names}
    return SCRIPT.format(**values)


def test_the_bundled_paper_000_procedure_asks_the_touch_request_13_times() -> None:
    script = er.load_default().section("session-scripts")["paper-000"]
    assert [s.question for s in script.steps] == ["REQUEST/TOUCH/HEAD"] * 13
    assert script.policy == "combined" and script.profile == "default"
    assert "4.1" in (script.location.file if script.location else "") or script.description


def test_a_user_script_compiles_with_its_order_and_pauses(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "s.yaml": _script()})
    script = er.load(root).section("session-scripts")["mine"]
    assert [(s.question, s.pause) for s in script.steps] == [
        ("QUESTION/TEMPERATURE/COLD", 2.0),
        ("REQUEST/TOUCH/HEAD", 0.0),
        ("REQUEST/TOUCH/HEAD", 0.0),
    ]
    assert script.policy == "dbc"


def _errors(root: Path) -> list[er.Diagnostic]:
    kb, found = compile_rule_set(root)
    assert kb is None
    return [d for d in found if d.is_error]


def test_an_unknown_question_is_e650_at_its_step(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {"ruleset.yaml": EXTENDS_DEFAULT, "s.yaml": _script(question="REQUEST/TOUCH/HAED")}
    )
    [error] = _errors(root)
    assert error.code == "E650"
    assert (Path(error.location.file).name, error.location.line) == ("s.yaml", 10)
    assert "REQUEST/TOUCH/HEAD" in (error.hint or "")


def test_an_unknown_policy_or_profile_is_e651_or_e652(write_rule_set: WriteRuleSet) -> None:
    policy = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "s.yaml": _script(policy="tcb")})
    assert [e.code for e in _errors(policy)] == ["E651"]
    profile = write_rule_set(
        {"ruleset.yaml": EXTENDS_DEFAULT, "s.yaml": _script(profile="defualt")}
    )
    assert [e.code for e in _errors(profile)] == ["E652"]


def test_a_misspelt_field_is_a_schema_error(write_rule_set: WriteRuleSet) -> None:
    bad = _script().replace("pause: 2", "pasue: 2")
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "s.yaml": bad})
    [error] = _errors(root)
    assert error.code.startswith("E1") and Path(error.location.file).name == "s.yaml"
