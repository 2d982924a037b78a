"""Relevance is data: the vocabulary's ``relevance:`` weights and rules change what MATCH does.

An extending rule set that names one setting changes behaviour through the public API, and
every other bundled setting stays (the sections merge).
"""

from __future__ import annotations

from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules import KnowledgeBase
from empathy_rules.language import answer, language

EXTENDS = "kind: rule-set\nversion: 1\nname: mine\nextends: default\n"
HEAD = "kind: vocabulary\nversion: 1\nlanguage: en\ngrammar: en.lark\nwords: {}\n"


def _extending(tmp_path: Path, relevance: str) -> KnowledgeBase:
    (tmp_path / "ruleset.yaml").write_text(EXTENDS, encoding="utf-8")
    (tmp_path / "vocabulary.yaml").write_text(HEAD + relevance, encoding="utf-8")
    return er.load(tmp_path)


def _answer(kb: KnowledgeBase, question: str, text: str) -> str:
    relevance = language(kb).vocabulary.relevance
    return answer(kb.concepts, kb.question(question), kb.meaning(text), relevance).attribute.value


@pytest.fixture(scope="module")
def kb() -> KnowledgeBase:
    return er.load_default()


def test_the_bundled_scoring_is_the_documented_default(kb: KnowledgeBase) -> None:
    scoring = language(kb).vocabulary.relevance.scoring
    expected = {"key": 100, "subject": 105, "object": 60, "shape": 50, "negation": 5}
    assert scoring._asdict() == expected


def test_scoring_weights_in_an_extending_rule_set_change_the_intention(
    kb: KnowledgeBase, tmp_path: Path
) -> None:
    # fewer points for naming a shape: the hobby rule (a shape list) loses to the song rule
    text = "Yes, I used to sing in a choir."
    assert kb.meaning(text).intention == "TOPIC-HOBBY"
    mine = _extending(tmp_path, "relevance:\n  scoring:\n    shape: 40\n")
    assert mine.meaning(text).intention == "REQUEST-SONG"
    scoring = language(mine).vocabulary.relevance.scoring
    assert (scoring.key, scoring.subject, scoring.shape) == (100, 105, 40)  # the rest stay
    # the bundled relevance data is kept: someone else's answer still does not answer
    assert _answer(mine, "QUESTION/LIKE/CHOCOLATE", "my grandson loves chocolate") == "OTHERS"


@pytest.mark.parametrize(
    ("question", "text", "echoed", "not_echoed"),
    [
        ("QUESTION/TEMPERATURE/COLD", "cold. no", "NEGATIVE", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "tired, nope", "NEGATIVE", "AFFIRMATIVE"),
    ],
)
def test_the_echo_rule_is_a_setting(
    kb: KnowledgeBase, tmp_path: Path, question: str, text: str, echoed: str, not_echoed: str
) -> None:
    assert _answer(kb, question, text) == echoed
    mine = _extending(tmp_path, "relevance:\n  echo: 0\n")
    assert _answer(mine, question, text) == not_echoed
    assert _answer(mine, "QUESTION/TEMPERATURE/COLD", "no, I'm fine") == "NEGATIVE"


def test_questions_back_can_be_allowed_to_answer(kb: KnowledgeBase, tmp_path: Path) -> None:
    assert _answer(kb, "QUESTION/TEMPERATURE/COLD", "are you cold?") == "OTHERS"
    mine = _extending(tmp_path, "relevance:\n  asking: {shapes: [], concepts: [], marks: []}\n")
    assert _answer(mine, "QUESTION/TEMPERATURE/COLD", "are you cold?") == "AFFIRMATIVE"


def test_one_setting_of_one_question_keeps_the_rest_of_that_question(
    kb: KnowledgeBase, tmp_path: Path
) -> None:
    # naming a question's threshold must not drop its relations, nor the bundled default ones
    mine = _extending(
        tmp_path,
        "relevance:\n  questions:\n"
        "    QUESTION/PAIN: {clarify: 0.7}\n"
        "    QUESTION/LIKE/CHOCOLATE: {echo: 0}\n"
        "    QUESTION/TIRED: {past_answers: true}\n",
    )
    relevance = language(mine).vocabulary.relevance
    bundled = language(kb).vocabulary.relevance
    assert relevance.of("QUESTION/PAIN").clarify == 0.7
    assert relevance.of("QUESTION/PAIN").relations == bundled.of("QUESTION/PAIN").relations
    assert relevance.of("QUESTION/LIKE/CHOCOLATE").things == frozenset({"THEY"})
    assert relevance.of("QUESTION/TIRED").relations == bundled.default.relations
    for question, text, expected in [
        ("QUESTION/PAIN", "I'm fine", "NEGATIVE"),
        ("QUESTION/PAIN", "i feel poorly", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "they are delicious", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "I'm fine", "NEGATIVE"),
    ]:
        assert _answer(mine, question, text) == _answer(kb, question, text) == expected


@pytest.mark.parametrize(
    ("text", "bundled"),
    [
        ("can you sing", "OTHERS"),  # what the robot can do: a question back
        ("can you play the piano", "OTHERS"),
        ("can you sing for me", "AFFIRMATIVE"),  # a request for music: yes to the invitation
        ("could you sing", "AFFIRMATIVE"),
        ("can you play some jazz", "AFFIRMATIVE"),
    ],
)
def test_an_ability_question_is_a_question_back_and_the_modals_are_data(
    kb: KnowledgeBase, tmp_path: Path, text: str, bundled: str
) -> None:
    assert _answer(kb, "QUESTION/LIKE/MUSIC", text) == bundled
    mine = _extending(tmp_path, "relevance:\n  abilities: []\n")
    assert _answer(mine, "QUESTION/LIKE/MUSIC", text) == "AFFIRMATIVE"  # every request answers


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("QUESTION/SLEEPY", "no i'll sleep later"),
        ("QUESTION/HUNGRY", "no i'll eat later"),
        ("QUESTION/SLEEPY", "i'll have a nap later"),
    ],
)
def test_a_topic_clause_put_off_till_later_does_not_answer_now(
    kb: KnowledgeBase, tmp_path: Path, question: str, text: str
) -> None:
    assert _answer(kb, question, text) == "NEGATIVE"
    mine = _extending(tmp_path, "relevance:\n  later: []\n")
    assert _answer(mine, question, text) == "AFFIRMATIVE"  # the topic clause answers again


@pytest.mark.parametrize(
    ("text", "bundled"),
    [("my children never visit", "AFFIRMATIVE"), ("my daughter visits every day", "NEGATIVE")],
)
def test_someone_elses_visit_is_about_the_person_and_the_acts_are_data(
    kb: KnowledgeBase, tmp_path: Path, text: str, bundled: str
) -> None:
    assert _answer(kb, "QUESTION/FEELING/LONELY", text) == bundled
    mine = _extending(tmp_path, "relevance:\n  visits: []\n")
    assert _answer(mine, "QUESTION/FEELING/LONELY", text) == "OTHERS"  # someone else again


def test_a_duty_after_a_yes_only_qualifies_it(kb: KnowledgeBase, tmp_path: Path) -> None:
    text = "yes, but i shouldn't eat too many"
    assert _answer(kb, "QUESTION/LIKE/CHOCOLATE", text) == "AFFIRMATIVE"
    assert _answer(kb, "QUESTION/LIKE/CHOCOLATE", "i never eat it") == "NEGATIVE"
    mine = _extending(tmp_path, "relevance:\n  concession: [CONCESSION]\n")
    assert _answer(mine, "QUESTION/LIKE/CHOCOLATE", text) == "NEGATIVE"  # "never eat" decides


@pytest.mark.parametrize(
    ("question", "text", "bundled", "as_english"),
    [
        ("QUESTION/LIKE/CHOCOLATE", "me gusta el chocolate", "OTHERS", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "no me duele nada", "OTHERS", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "ja ja i'm freezing", "AFFIRMATIVE", "AFFIRMATIVE"),
    ],
)
def test_an_answer_mostly_in_another_language_is_not_understood(
    kb: KnowledgeBase, tmp_path: Path, question: str, text: str, bundled: str, as_english: str
) -> None:
    assert _answer(kb, question, text) == bundled
    mine = _extending(tmp_path, "relevance:\n  foreign: []\n")  # its English words decide
    assert _answer(mine, question, text) == as_english
    (tmp_path / "share").mkdir()  # a setting: with 0.9, three foreign words of four answer
    tolerant = _extending(tmp_path / "share", "relevance:\n  foreign_share: 0.9\n")
    assert _answer(tolerant, question, text) == as_english


def test_later_after_a_clause_that_cannot_answer_is_that_clause_s_time(
    kb: KnowledgeBase, tmp_path: Path
) -> None:
    text = "my daughter is bringing fish and chips later"  # someone else's, then when
    assert _answer(kb, "QUESTION/HUNGRY", text) == "OTHERS"
    assert _answer(kb, "QUESTION/HUNGRY", "no, maybe later") == "NEGATIVE"
    mine = _extending(tmp_path, "relevance:\n  later: []\n")
    assert _answer(mine, "QUESTION/HUNGRY", text) == "NEGATIVE"  # "later" alone answers
