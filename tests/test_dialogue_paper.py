"""The paper's tables through the whole engine: utterance + touch → MATCH → PRIORITY → reply."""

from __future__ import annotations

import dataclasses
import itertools

import pytest

import empathy_rules as er
from empathy_rules.dialogue import Conversation, Response, Touch, tick_clock

from .test_knowledge_questions import TABLE_1, TABLE_2, TABLE_4

KB = er.load_default()
SAY = {
    "AFFIRMATIVE": "O.K. I will do it",
    "NOTHING": None,
    "NEGATIVE": "I don't want to touch.",
    "OTHERS": "I am tired.",
}
TOUCH = {"TOUCHED": [Touch("head")], "MIS-TOUCHED": [Touch("left-hand")], "NON-TOUCHED": []}


def turn(
    question: str, utterance: str | None, touches: list[Touch], policy: str = "combined"
) -> Response:
    conversation = Conversation(KB, policy=policy, clock=tick_clock(), seed=0)
    return conversation.respond(conversation.ask(question), utterance, touches)


@pytest.mark.parametrize("cell", sorted(TABLE_2))
def test_table_2_every_cell(cell: tuple[str, str]) -> None:
    answer, touch = cell
    response = turn("REQUEST/TOUCH/HEAD", SAY[answer], TOUCH[touch])
    assert (response.answer.value, response.touch.value) == cell  # type: ignore[union-attr]
    assert response.text == TABLE_2[cell]


@pytest.mark.parametrize("cell", sorted(TABLE_4))
def test_table_4_pairs_appear_in_the_trace(cell: tuple[str, str]) -> None:
    answer, touch = cell
    trace = turn("REQUEST/TOUCH/HEAD", SAY[answer], TOUCH[touch]).trace
    assert (trace.action_reply, trace.utterance_reply) == TABLE_4[cell]
    assert trace.cell is not None and trace.cell.table == "PAPER-TABLE-2"
    assert trace.to_json()["replies"] == {"action": TABLE_4[cell][0], "utterance": TABLE_4[cell][1]}


def test_table_4_reading_is_one_switch_away() -> None:
    response = turn("REQUEST/TOUCH/HEAD", SAY["AFFIRMATIVE"], TOUCH["MIS-TOUCHED"])
    assert response.trace.chosen == "utterance"
    action = response.trace.action_reply
    assert action == "It is my left hand, but I'm happy."


@pytest.mark.parametrize("answer", sorted(TABLE_1))
def test_table_1_speech_only(answer: str) -> None:
    response = turn("REQUEST/TOUCH/HEAD", SAY[answer], [Touch("head")], policy="dbc")
    assert response.touch is None and response.answer.value == answer  # type: ignore[union-attr]
    assert response.text == TABLE_1[answer]


@pytest.mark.parametrize(
    ("utterance", "answer", "concepts", "reply"),
    [
        ("yes", "AFFIRMATIVE", ("AFFIRMATIVE", None), "Thanks, how nice of you."),
        ("sure", "AFFIRMATIVE", ("AFFIRMATIVE", None), "Thanks, how nice of you."),
        (None, "NOTHING", ("NOTHING", None), "Oh, you might not hear."),
        ("I feel hot", "NEGATIVE", ("FEEL", "HOT"), "I think you are exciting now."),
        ("no", "NEGATIVE", ("NEGATIVE", None), "I think you are exciting now."),
        ("it is hot", "NEGATIVE", None, "I think you are exciting now."),
        ("I don't feel cold", "NEGATIVE", ("FEEL", "COLD"), "I think you are exciting now."),
        ("I'm tired now", "OTHERS", ("TIRED", None), "Sleeping and eating is very important"),
        ("Hungry", "OTHERS", None, "Sleeping and eating is very important"),
        ("I have no money", "OTHERS", None, "Sleeping and eating is very important"),
        ("I feel cold", "AFFIRMATIVE", ("FEEL", "COLD"), "It is better to turn on heating."),
    ],
)
def test_table_3_and_example_3_1(
    utterance: str | None, answer: str, concepts: tuple[str | None, ...] | None, reply: str
) -> None:
    response = turn("QUESTION/TEMPERATURE/COLD", utterance, [])
    assert response.answer is not None and response.answer.value == answer
    assert response.touch is None and response.action is None
    if concepts is not None:
        assert response.meaning is not None and response.meaning.concepts == concepts
    assert response.text == reply


@pytest.mark.parametrize(
    ("touches", "reply"),
    [
        ([Touch("head")], "Thank you for touching me"),
        ([Touch("right-foot")], "That is not the place I want"),
        ([], "Don't you want to touch me? I'm sad."),
    ],
)
def test_robot_b_touch_only(touches: list[Touch], reply: str) -> None:
    response = turn("REQUEST/TOUCH/HEAD", "I don't want to touch.", touches, policy="tbc")
    assert response.answer is None and response.meaning is None
    assert response.text == reply


def test_table_10_example_communication() -> None:
    conversation = Conversation(KB, clock=tick_clock(), speech_order="cycle")
    first = conversation.ask("REQUEST/SHAKE-HANDS/ARM")
    assert first.speech == "Hey, touch my arm and let's shake hands."
    assert conversation.respond(first, None, [Touch("right-hand")]).text == (
        "Thank you! Let's be good friends!"
    )
    second = conversation.ask("QUESTION/LIKE/CHOCOLATE")
    assert second.speech == "Do you like chocolates?"
    assert conversation.respond(second, "Yes, I like chocolates.").text == (
        "Chocolates are delicious."
    )


def test_bundled_rule_tests_pass() -> None:
    outcomes = er.run_tests(KB).outcomes
    assert len(outcomes) >= 30
    assert [o.test.name for o in outcomes if not o.passed] == []


PAPER_SPEECH = {
    "REQUEST/TOUCH/HEAD": "I have a headache. Please stroke my head.",
    "QUESTION/TEMPERATURE/COLD": "Is it cold now?",
}


@pytest.mark.parametrize(("question", "paper"), sorted(PAPER_SPEECH.items()))
def test_the_papers_questions_have_several_phrasings_the_papers_first(
    question: str, paper: str
) -> None:
    speech = KB.question(question).speech
    assert speech[0] == paper and len(speech) >= 2 and len(set(speech)) == len(speech)
    cycled = Conversation(KB, clock=tick_clock(), speech_order="cycle")
    said = [cycled.ask(question).speech for _ in range(2 * len(speech))]
    assert said == [*speech, *speech]  # cycle starts with the paper's phrasing
    seeded = Conversation(KB, clock=tick_clock(), seed=3)
    drawn = [seeded.ask(question).speech for _ in range(40)]
    assert set(drawn) == set(speech) and all(a != b for a, b in itertools.pairwise(drawn))


@pytest.mark.parametrize("question", sorted(PAPER_SPEECH))
def test_replies_do_not_depend_on_the_phrasing(question: str) -> None:
    conversation = Conversation(KB, clock=tick_clock(), speech_order="cycle")
    replies = set()
    for _ in KB.question(question).speech:
        turn = conversation.ask(question)
        replies.add(conversation.respond(turn, "yes", [Touch("head")]).text)
    assert len(replies) == 1


def test_every_bundled_question_has_several_phrasings() -> None:
    assert all(len(q.speech) >= 2 for q in KB.questions.values())


def test_run_tests_is_the_library_side_of_the_test_verb() -> None:
    run = er.run_tests(KB)
    assert run.passed and run.rule_set == KB.name and len(run.outcomes) == len(KB.tests)
    assert 0.0 < run.coverage.percent <= 100.0
    report = run.to_json(with_coverage=True)
    assert report["failed"] == 0 and report["coverage"]["percent"] == run.coverage.percent
    first = next(iter(KB.tests.values()))
    wrong = dataclasses.replace(first, expect={"reply": "not what the robot says"})
    failed = er.run_tests(KB, [wrong])
    assert not failed.passed and failed.failures[0].test is wrong
    assert failed.to_json()["failures"][0]["problems"][0].startswith("reply: expected")
