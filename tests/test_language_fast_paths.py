"""The language engine's precomputed and shortcut paths give what the general ones give.

Each fast path is checked against the plain definition it replaces, on generated input:
a caller's memo against none, the tokenizer's read prefix against the whole text, the
shared MATCH judge's per-concept table against the hierarchy's own is-a and contrasts.
"""

from __future__ import annotations

import functools

from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.attributes import AnswerAttribute
from empathy_rules.language import AnswerMatcher, Memo, answer, language
from empathy_rules.language._answer import _Judge, _judge_of

KB = er.load_default()
LANGUAGE = language(KB)
ENGINE = LANGUAGE.engine
RELEVANCE = LANGUAGE.vocabulary.relevance
WORDS = sorted(
    {w for w in ENGINE.vocabulary.words if " " not in w}
    | {w for w in ENGINE.vocabulary.markers if " " not in w}
    | {"zorb", "chocolatte", "freezzing", "mm-hm", "don't", "I'm", "it’s", ",", ".", "?", "…"}
)
SEPARATORS = st.sampled_from([" ", " ", ", ", ". ", " - ", "  "])
UTTERANCES = st.builds(
    lambda words, sep: sep.join(words), st.lists(st.sampled_from(WORDS), max_size=14), SEPARATORS
)


@settings(max_examples=150, deadline=None)
@given(texts=st.lists(UTTERANCES, min_size=1, max_size=6))
def test_a_memo_never_changes_a_meaning(texts: list[str]) -> None:
    memo = Memo(size=3)  # small, so tables are also emptied on the way
    assert [ENGINE.meaning(t, memo) for t in texts] == [ENGINE.meaning(t) for t in texts]


@settings(max_examples=60, deadline=None)
@given(
    words=st.lists(st.sampled_from(WORDS), min_size=60, max_size=400),
    sep=SEPARATORS,
)
def test_reading_a_prefix_keeps_the_tokens_of_the_whole_text(words: list[str], sep: str) -> None:
    text = sep.join(words)
    read = ENGINE.tokenize(text)
    whole = ENGINE._tokenize(text)  # every word of the text read
    keep = ("words", "categories", "concepts", "spans", "markers", "unknown_at")
    assert [getattr(read, k) for k in keep] == [getattr(whole, k) for k in keep]
    assert read.truncated == whole.truncated


def _is_any(concept: str, group: frozenset[str]) -> bool:
    return any(KB.concepts.is_a(concept, g) for g in group)


def _polarity(concept: str) -> int:
    concepts = KB.concepts
    if concepts.is_a(concept, AnswerAttribute.NEGATIVE.value):
        return -1
    return 1 if concepts.is_a(concept, AnswerAttribute.AFFIRMATIVE.value) else 0


def test_the_judges_concept_table_follows_the_hierarchy() -> None:
    concepts = KB.concepts
    for qid in KB.questions:
        question = KB.question(qid)
        judge = _Judge(concepts, question, RELEVANCE)
        for concept in concepts:
            polarity, focus, _, _, off, flags = judge.info(concept)
            assert polarity == _polarity(concept)
            is_any = functools.partial(_is_any, concept)
            assert bool(flags & 1) == is_any(RELEVANCE.others)
            assert bool(flags & 2) == is_any(RELEVANCE.past)
            assert bool(flags & 8) == is_any(RELEVANCE.hedges)
            if not judge.by_act and focus == 0:
                target = question.focus
                assert not concepts.contrasts(concept, target)
                assert not concepts.is_a(concept, target)
            if off:
                assert focus == 0 and not is_any(judge.topics) and not is_any(RELEVANCE.free)
        assert judge.info("NOT-A-CONCEPT") == (0, 0, 0, 0, False, 0)


@settings(max_examples=100, deadline=None)
@given(text=UTTERANCES, pick=st.integers(min_value=0))
def test_a_shared_judge_answers_as_a_new_one(text: str, pick: int) -> None:
    questions = list(KB.questions)
    question = KB.question(questions[pick % len(questions)])
    found = ENGINE.meaning(text)
    shared = AnswerMatcher(KB.concepts, RELEVANCE).answer(question, found)
    alone = answer(KB.concepts, question, found, RELEVANCE)
    assert shared == alone
    warm = _judge_of(KB.concepts, question, RELEVANCE)  # shared, filled by earlier answers
    fresh = _Judge(KB.concepts, question, RELEVANCE)
    for clause in found.clauses:
        assert (warm.judge(clause), warm.silent(clause)) == (
            fresh.judge(clause),
            fresh.silent(clause),
        )
