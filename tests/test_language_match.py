"""MATCH (Section 3): is-a, contrast and negation decide the CONDITION attribute of an answer."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules import KnowledgeBase
from empathy_rules.attributes import AnswerAttribute
from empathy_rules.dialogue._match import match_answer, relation
from empathy_rules.knowledge import ConditionalQuestion
from empathy_rules.language import Meaning

A = AnswerAttribute.AFFIRMATIVE
N = AnswerAttribute.NEGATIVE
Z = AnswerAttribute.NOTHING
R = AnswerAttribute.OTHERS
FOUR = frozenset({"AFFIRMATIVE", "NEGATIVE", "NOTHING", "OTHERS"})


@pytest.fixture(scope="module")
def kb() -> KnowledgeBase:
    return er.load_default()


def _question(qid: str, focus: str) -> ConditionalQuestion:
    return ConditionalQuestion(id=qid, path=tuple(qid.split("/")), focus=focus, speech=("?",),
                               condition=FOUR, replies={})  # fmt: skip


def _match(kb: KnowledgeBase, qid: str, text: str) -> AnswerAttribute:
    return match_answer(kb.concepts, kb.question(qid), kb.meaning(text))


COLD = "QUESTION/TEMPERATURE/COLD"
HEAD = "REQUEST/TOUCH/HEAD"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("yes", A), ("sure", A), ("I feel cold", A), ("it's freezing", A),
        ("", Z),
        ("I feel hot", N), ("no", N), ("it is hot", N), ("I don't feel cold", N),
        ("I'm tired now", R), ("Hungry", R), ("I have no money", R),
    ],
)  # fmt: skip
def test_table_3(kb: KnowledgeBase, text: str, expected: AnswerAttribute) -> None:
    assert _match(kb, COLD, text) is expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("O.K. I will do it", A), ("OK", A), ("sure, I will", A),
        ("", Z),
        ("I don't want to touch", N), ("no", N), ("I won't", N),
        ("I am tired.", R),
    ],
)  # fmt: skip
def test_table_1_headache_request(kb: KnowledgeBase, text: str, expected: AnswerAttribute) -> None:
    assert _match(kb, HEAD, text) is expected


def test_example_3_1_reason(kb: KnowledgeBase) -> None:
    """FEEL is not negative and c_qi includes COLD; HOT contrasts COLD."""
    question = kb.question(COLD)
    assert relation(kb.concepts, question, "COLD") == 1
    assert relation(kb.concepts, question, "HOT") == -1
    assert relation(kb.concepts, question, "FEEL") == 0
    assert relation(kb.concepts, question, "TIRED") == 0


def test_preference_question(kb: KnowledgeBase) -> None:
    """Table 10's "Do you like chocolates?": is-a for the object, polarity for LIKE/DISLIKE."""
    question = _question("QUESTION/LIKE/CHOCOLATE", "CHOCOLATE")

    def answer(text: str) -> AnswerAttribute:
        return match_answer(kb.concepts, question, kb.meaning(text))

    assert answer("Yes, I like chocolates.") is A
    assert answer("I love chocolate") is A
    assert answer("I don't like chocolates") is N
    assert answer("I hate chocolate") is N
    assert answer("I like music") is R


def test_unrecognised_speech_is_others(kb: KnowledgeBase) -> None:
    assert _match(kb, COLD, "zorp blat") is R


def test_attribute_outside_condition_is_others(kb: KnowledgeBase) -> None:
    question = ConditionalQuestion(
        id=COLD,
        path=("QUESTION", "TEMPERATURE", "COLD"),
        focus="COLD",
        speech=("?",),
        condition=frozenset({"AFFIRMATIVE", "OTHERS"}),
        replies={},
    )
    assert match_answer(kb.concepts, question, kb.meaning("no")) is R
    assert match_answer(kb.concepts, question, kb.meaning("yes")) is A


_pairs = st.sampled_from(["AFFIRMATIVE", "NEGATIVE", "COLD", "HOT", "FEEL", "TIRED", "WARM",
                          "FREEZING", None])  # fmt: skip


@settings(max_examples=200, deadline=None)
@given(first=_pairs, second=_pairs, negated=st.booleans())
def test_negation_flips_affirmative_and_negative(
    kb: KnowledgeBase, first: str | None, second: str | None, negated: bool
) -> None:
    question = kb.question(COLD)
    plain = match_answer(kb.concepts, question,
                         Meaning((first, second), None, False, 1.0, None))  # fmt: skip
    flipped = match_answer(kb.concepts, question,
                           Meaning((first, second), None, True, 1.0, None))  # fmt: skip
    swap = {A: N, N: A, R: R, Z: Z}
    assert flipped is swap[plain]
    assert plain in {A, N, R, Z}
    del negated
