"""One diagnostic per mistake: a schema slip in one entry keeps the file's other entries."""

from __future__ import annotations

import empathy_rules as er
from tests.conftest import EXTENDS_DEFAULT, RunCli, WriteRuleSet

QUESTIONS = """\
kind: conditional-questions
version: 1
questions:
  QUESTION/FEELING/BORED:
    {speech}: ["Are you bored?"]
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
    reply: {{AFFIRMATIVE: "Let us play.", NEGATIVE: "Good.", NOTHING: "Hello?", OTHERS: "Oh."}}
  QUESTION/FEELING/SAD:
    speech: ["Are you sad?"]
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
    reply: {{AFFIRMATIVE: "I am here, {{nam}}.", NEGATIVE: "Good.", NOTHING: "Hi?", OTHERS: "Oh."}}
"""
TESTS = """\
kind: dialogue-tests
version: 1
tests:
- name: bored
  question: QUESTION/FEELING/BORED
  utterance: yes
  expect: {answer: AFFIRMATIVE}
- {name: bored again, question: QUESTION/FEELING/BORED, expect: {answer: NOTHING}}
- name: cold
  question: QUESTION/TEMPERATURE/COLD
  UTTERANCE_KEY: "no"
  expect: {answer: NEGATIVE}
- name: sad
  question: QUESTION/FEELING/SAD
  utterance: "no"
  expect: {answer: NEGATIVE, reply: "Good."}
"""


def _codes(problems: list[er.Diagnostic]) -> list[str]:
    return sorted(p.code for p in problems)


def test_a_schema_typo_drops_only_its_entry(cli: RunCli, write_rule_set: WriteRuleSet) -> None:
    """The complaint: `speach:` in one question dropped every question of the file."""
    root = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT,
            "questions.yaml": QUESTIONS.format(speech="speach"),
            "tests.yaml": TESTS.replace("UTTERANCE_KEY", "utterance"),
        }
    )
    problems = er.check(root)
    # one E104 for the typo (not also "'speech' is a required property"), the valid
    # question's own later-stage error (E405 in SAD) in the same run, and one W230 note for
    # the two tests that ask the dropped question; the test of SAD resolves
    assert _codes(problems) == ["E104", "E405", "W230"], [p.format() for p in problems]
    typo = next(p for p in problems if p.code == "E104")
    assert "unknown key `speach`" in typo.message and typo.hint == "did you mean `speech`?"
    assert (typo.location.line, typo.location.column) == (5, 5)
    note = next(p for p in problems if p.code == "W230")
    assert "2 unknown-name errors" in note.message and "SAD" not in note.message
    code, out, _ = cli("check", str(root))
    assert code == 1 and out.count("error[") == 2 and "required property" not in out


def test_a_typo_in_one_rule_test_keeps_the_others(write_rule_set: WriteRuleSet) -> None:
    fixed_questions = QUESTIONS.format(speech="speech").replace("{nam}", "dear")
    tests = TESTS.replace("UTTERANCE_KEY", "utterence").replace(
        '  utterance: "no"\n', '  utterance: "no"\n  touches: [tial]\n'
    )
    root = write_rule_set(
        {"ruleset.yaml": EXTENDS_DEFAULT, "questions.yaml": fixed_questions, "tests.yaml": tests}
    )
    problems = [p for p in er.check(root) if p.is_error]
    typo = [p for p in problems if p.code == "E104"]
    assert len(typo) == 1 and "unknown key `utterence`" in typo[0].message
    assert typo[0].location.line == 11
    # the test after the dropped one still compiles, its error at its own line (the list is
    # renumbered, so positions do not shift)
    touch = [p for p in problems if p.code == "E301"]
    assert len(touch) == 1 and "`tial`" in touch[0].message, [p.format() for p in problems]
    assert touch[0].location.line == 16 and touch[0].source_line == "  touches: [tial]"


def test_an_error_outside_every_entry_still_drops_the_file(write_rule_set: WriteRuleSet) -> None:
    text = QUESTIONS.format(speech="speech").replace("questions:", "questoins:")
    problems = er.check(write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "q.yaml": text}))
    assert {p.code for p in problems if p.is_error} == {"E104"}
