"""The decision trace shows the why: every step in order, the is-a chain, the variant that
fired, touches a turn ignores, and the span of the part of the utterance that answered."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules.dialogue import tick_clock
from tests.conftest import EXTENDS_DEFAULT, RunCli, WriteRuleSet

COLD = "QUESTION/TEMPERATURE/COLD"
HEAD = "REQUEST/TOUCH/HEAD"
SONG = "QUESTION/LIKE/SONG"

KARAOKE = {
    "ruleset.yaml": EXTENDS_DEFAULT,
    "concepts.yaml": "kind: concept-hierarchy\nversion: 1\nconcepts:\n  KARAOKE: {is_a: SONG}\n",
    "vocabulary.yaml": (
        "kind: vocabulary\nversion: 1\nlanguage: en\ngrammar: en.lark\n"
        "words:\n  NOUN:\n    KARAOKE: [karaoke]\n"
    ),
    "questions.yaml": f"""\
kind: conditional-questions
version: 1
questions:
  {SONG}:
    speech: ["Do you like songs?"]
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
    reply:
      AFFIRMATIVE:
        - {{text: "Let us sing together!", when: ["*", SONG]}}
        - "Lovely."
      NEGATIVE: "Oh, never mind."
      NOTHING: "Are you there?"
      OTHERS: "I see."
""",
}


def _steps(text: str) -> list[int]:
    return [int(m.group(1)) for m in re.finditer(r"^(\d)\. ", text, re.MULTILINE)]


def _turn(kb: er.KnowledgeBase, question: str, utterance: str | None, *touches: str,
          policy: str = "combined") -> er.Response:  # fmt: skip
    robot = er.Conversation(kb, policy=policy, seed=1, clock=tick_clock())
    return robot.respond(robot.ask(question), utterance, [er.Touch(t) for t in touches])


@pytest.mark.parametrize(
    ("question", "utterance", "touches", "policy"),
    [
        (COLD, "I feel cold", (), "combined"),  # DBC: used to jump from step 5 to 8
        (HEAD, "I am tired.", ("left-hand",), "combined"),
        (HEAD, "I am tired.", ("left-hand",), "tbc"),
        (HEAD, "yes", ("head",), "dbc"),
        (COLD, None, (), "combined"),
    ],
)
def test_explain_shows_every_step_in_order(
    question: str, utterance: str | None, touches: tuple[str, ...], policy: str
) -> None:
    text = _turn(er.load_default(), question, utterance, *touches, policy=policy).trace.explain()
    assert _steps(text) == [1, 2, 3, 4, 5, 6, 7, 8], text


def test_the_is_a_chain_and_the_when_variant_are_shown(write_rule_set: WriteRuleSet) -> None:
    kb = er.load(write_rule_set(KARAOKE))
    response = _turn(kb, SONG, "I love karaoke")
    assert response.text == "Let us sing together!"
    text = response.trace.explain()
    match_line = next(line for line in text.splitlines() if line.startswith("5. MATCH"))
    assert "KARAOKE is-a SONG (the question's focus)" in match_line
    assert "'Let us sing together!' (variant 1 of 2, when: [*, SONG]: KARAOKE is-a SONG)" in text
    # the fallback variant says it is the default
    assert "'Lovely.' (variant 2 of 2, the default)" in _turn(kb, SONG, "yes").trace.explain()


def test_a_contrast_is_shown_as_the_reason() -> None:
    text = _turn(er.load_default(), COLD, "I feel hot").trace.explain()
    assert "HOT contrasts COLD (the question's focus)" in text


def test_the_span_is_that_of_the_part_that_answered() -> None:
    """The complaint: "yes. I am hungry" showed the span of "I am hungry", not of "yes"."""
    response = _turn(er.load_default(), COLD, "yes. I am hungry")
    assert response.answer is er.AnswerAttribute.AFFIRMATIVE
    text = response.trace.explain()
    assert "answered by 'yes' at span (0, 3)" in text
    assert "span (5, 16) 'I am hungry'" in text  # the grammar's clause is labelled as such


def test_a_touch_on_a_question_that_requests_none_is_shown_as_ignored(cli: RunCli) -> None:
    response = _turn(er.load_default(), COLD, "yes", "head")
    assert [t.position for t in response.trace.unheeded] == ["HEAD"]
    assert response.trace.to_json()["unheeded"][0]["position"] == "HEAD"
    text = response.trace.explain()
    assert f"`{COLD}` is no touch request (Step 2 → Step 3); touch ignored: HEAD" in text
    code, out, _ = cli("respond", "--question", COLD, "--utterance", "yes", "--touch", "head",
                       "--explain")  # fmt: skip
    assert code == 0 and "touch ignored: HEAD" in out
    # a speech-only policy ignores touches on a touch request, and says so
    dbc = _turn(er.load_default(), HEAD, "yes", "left-hand", policy="dbc").trace.explain()
    assert "policy dbc does not use touch; touch ignored: LEFT-HAND" in dbc


def test_respond_json_and_chat_explain_carry_the_same_trace(tmp_path: Path, cli: RunCli) -> None:
    code, out, _ = cli("respond", "--question", COLD, "--utterance", "yes", "--touch", "head",
                       "--json")  # fmt: skip
    assert code == 0 and json.loads(out)["trace"]["unheeded"][0]["position"] == "HEAD"
    import io

    from empathy_rules.cli import run

    stdout = io.StringIO()
    run(["chat", "--question", COLD], stdout=stdout, stderr=io.StringIO(),
        stdin=io.StringIO("I feel cold\n:explain\n:quit\n"))  # fmt: skip
    assert _steps(stdout.getvalue()) == [1, 2, 3, 4, 5, 6, 7, 8]


def test_a_wizard_turn_says_what_the_experimenter_observed() -> None:
    robot = er.Conversation(er.load_default(), wizard=True, clock=tick_clock())
    turn = robot.ask(HEAD)
    text = robot.respond_attributes(
        turn, answer="OTHERS", touch="MIS-TOUCHED", touched="left-hand"
    ).trace.explain()
    assert _steps(text) == [1, 2, 3, 4, 5, 6, 7, 8]
    assert "5. MATCH: observed C_u1 = [OTHERS, REQUEST/TOUCH/HEAD]" in text
    assert "6. MEANING(a) = [TOUCH, LEFT-HAND] observed by the experimenter" in text
