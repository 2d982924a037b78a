"""MEANING(u): the paper's examples (Tables 1-4), negation, speech-recognition robustness."""

from __future__ import annotations

from typing import Any

import pytest

import empathy_rules as er
from empathy_rules import KnowledgeBase
from empathy_rules.language import Meaning, meaning


@pytest.fixture(scope="module")
def kb() -> KnowledgeBase:
    return er.load_default()


# Table 3 (u = "Is it cold?") and Example 3.1: utterance -> (intention, MEANING(u), negated)
TABLE_3 = [
    ("yes", "ANSWER-YES", ("AFFIRMATIVE", None), False),
    ("sure", "ANSWER-YES", ("AFFIRMATIVE", None), False),
    ("I feel cold", "STATE-COLD", ("FEEL", "COLD"), False),
    ("I feel hot", "STATE-HOT", ("FEEL", "HOT"), False),
    ("no", "ANSWER-NO", ("NEGATIVE", None), False),
    ("it is hot", "STATE-HOT", ("FEEL", "HOT"), False),
    ("I don't feel cold", "STATE-COLD", ("FEEL", "COLD"), True),
    ("I'm tired now", "STATE-TIRED", ("TIRED", None), False),
    ("Hungry", "STATE-HUNGRY", ("HUNGRY", None), False),
    ("I have no money", "TOPIC-MONEY", ("MONEY", None), True),
]


@pytest.mark.parametrize(("text", "intention", "pair", "negated"), TABLE_3)
def test_table_3_meanings(
    kb: KnowledgeBase, text: str, intention: str, pair: tuple[str | None, str | None], negated: bool
) -> None:
    found = kb.meaning(text)
    assert (found.intention, found.concepts, found.negated) == (intention, pair, negated)


def test_table_3_others_get_girs_reply(kb: KnowledgeBase) -> None:
    for text in ("I'm tired now", "Hungry", "I have no money"):
        assert kb.meaning(text).reply == "Sleeping and eating is very important"


@pytest.mark.parametrize(
    ("text", "intention"),
    [
        ("O.K. I will do it", "ANSWER-ACCEPT"),
        ("I don't want to touch", "ANSWER-REFUSE"),
        ("I am tired.", "STATE-TIRED"),
    ],
)
def test_table_1_answers_to_the_headache_request(
    kb: KnowledgeBase, text: str, intention: str
) -> None:
    assert kb.meaning(text).intention == intention


def test_accept_and_refuse_carry_their_polarity(kb: KnowledgeBase) -> None:
    assert kb.meaning("O.K. I will do it").concepts[0] == "AFFIRMATIVE"
    assert kb.meaning("I don't want to touch").concepts == ("NEGATIVE", "TOUCH")


@pytest.mark.parametrize("text", ["", "   ", "\n\t", "um", "uh, hmm..."])
def test_nothing_said_is_nothing(kb: KnowledgeBase, text: str) -> None:
    found = kb.meaning(text)
    assert found.concepts == ("NOTHING", None)
    assert found.intention is None
    assert found.is_nothing
    assert found.span is None


@pytest.mark.parametrize(
    ("text", "intention", "negated"),
    [
        ("not bad", "STATE-FINE", False),  # a negated BAD reads as FINE (the rule absorbs it)
        ("not really", "ANSWER-NO", False),
        ("of course not", "ANSWER-NO", False),
        ("of course", "ANSWER-YES", False),
        ("I'm not hungry", "STATE-FULL", False),
        ("I am not cold", "STATE-COLD", True),
        ("I don't like chocolates", "PREFERENCE-DISLIKE", False),
        ("I'm not sure", "ANSWER-MAYBE", False),
    ],
)
def test_negation(kb: KnowledgeBase, text: str, intention: str, negated: bool) -> None:
    found = kb.meaning(text)
    assert (found.intention, found.negated) == (intention, negated)


@pytest.mark.parametrize(
    "variant",
    [
        "i feel cold",
        "I FEEL COLD",
        "I feel cold!!!",
        "um I feel cold",
        "well, I I feel cold",
        "I feel, uh, cold",
        "i  feel   cold",
    ],
)
def test_speech_recognition_variants(kb: KnowledgeBase, variant: str) -> None:
    found = kb.meaning(variant)
    assert (found.intention, found.concepts) == ("STATE-COLD", ("FEEL", "COLD"))


@pytest.mark.parametrize(
    ("text", "intention"),
    [
        ("I'm cold", "STATE-COLD"),
        ("Im cold", "STATE-COLD"),
        ("I’m cold", "STATE-COLD"),  # a typographic apostrophe
        ("it's hot", "STATE-HOT"),
        ("I dont want to touch", "ANSWER-REFUSE"),
        ("I won't do it", "ANSWER-REFUSE"),
        ("no no no", "ANSWER-NO"),
    ],
)
def test_contractions_and_repeats(kb: KnowledgeBase, text: str, intention: str) -> None:
    assert kb.meaning(text).intention == intention


def test_unknown_words_lower_confidence_but_keep_the_reading(kb: KnowledgeBase) -> None:
    clean = kb.meaning("I feel cold")
    noisy = kb.meaning("I feel cold blorp zibble")
    assert noisy.intention == "STATE-COLD"
    assert 0.0 < noisy.confidence < clean.confidence == 1.0


def test_partial_parse_falls_back_to_the_best_reading(kb: KnowledgeBase) -> None:
    found = kb.meaning("cold my I the am feel")
    assert found.intention == "STATE-COLD"
    assert found.partial
    assert found.confidence < 1.0


def test_unrecognised_speech_has_no_intention(kb: KnowledgeBase) -> None:
    found = kb.meaning("zorp blat quux")
    assert found.intention is None
    assert found.concepts == (None, None)
    assert found.confidence == 0.0


def test_span_is_the_clause_read(kb: KnowledgeBase) -> None:
    text = "well, I feel cold now"
    found = kb.meaning(text)
    assert found.span is not None
    start, end = found.span
    assert text[start:end] == "I feel cold"


def test_the_weightier_clause_wins(kb: KnowledgeBase) -> None:
    assert kb.meaning("hello, I'm hungry").intention == "STATE-HUNGRY"
    assert kb.meaning("no, thank you").intention == "ANSWER-NO"


def test_meaning_function_and_kb_method_agree(kb: KnowledgeBase) -> None:
    assert meaning(kb, "I feel cold") == kb.meaning("I feel cold")


def test_a_meaning_is_an_immutable_record_built_the_ordinary_way(kb: KnowledgeBase) -> None:
    found = kb.meaning("I don't feel cold")
    assert type(found) is Meaning
    rebuilt = Meaning(*found)
    assert rebuilt == found and hash(rebuilt) == hash(found)
    assert Meaning(**found._asdict()) == found
    assert not hasattr(found, "__dict__")
    with pytest.raises(AttributeError):
        found.negated = False  # type: ignore[misc]


def test_meaning_to_json(kb: KnowledgeBase) -> None:
    record = kb.meaning("I feel cold").to_json()
    assert record["concepts"] == ["FEEL", "COLD"]
    assert record["intention"] == "STATE-COLD"
    assert record["negated"] is False


def test_table_driver_builds_what_lark_builds(kb: KnowledgeBase) -> None:
    """The engine runs Lark's LALR tables itself; on every sequence Lark parses, the clause
    skeletons equal those of Lark's own parse with the inline transformer, and a sequence
    Lark rejects is rejected too."""
    import random

    from lark import Token
    from lark.exceptions import UnexpectedInput

    from empathy_rules.language import language

    engine = language(kb).engine
    categories = sorted(engine.terminals)
    chooser = random.Random(7)
    parsed = 0
    for _ in range(3000):
        sequence = tuple(chooser.choice(categories) for _ in range(chooser.randint(1, 7)))
        expected: tuple[object, ...] | None
        got: tuple[object, ...] | None
        try:
            tree: Any = engine.parser.parse([Token(c, str(i)) for i, c in enumerate(sequence)])
            expected = tuple(tree)
            parsed += 1
        except UnexpectedInput:
            expected = None
        try:
            got = tuple(engine._table.parse(sequence)[0])
        except ValueError:
            got = None
        assert got == expected, sequence
    assert parsed > 200
