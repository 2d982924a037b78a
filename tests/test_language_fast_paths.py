"""The language engine's precomputed and shortcut paths give what the general ones give.

Each fast path is checked against the plain definition it replaces, on generated input:
a caller's memo against none, the tokenizer's read prefix against the whole text, its
run-by-run reading against the word pattern, intention scoring by the per-concept key rules
against every match rule scored as documented, the shared MATCH judge's per-concept table
against the hierarchy's own is-a and contrasts.
"""

from __future__ import annotations

import functools
import itertools
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.attributes import AnswerAttribute
from empathy_rules.language import AnswerMatcher, Memo, answer, language
from empathy_rules.language._answer import _Judge, _judge_of
from empathy_rules.language._engine import Engine

KB = er.load_default()
CORPORA = Path(__file__).parent / "data" / "language"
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


@settings(max_examples=150, deadline=None)
@given(text=UTTERANCES)
def test_reading_run_by_run_equals_the_word_pattern(text: str) -> None:
    # each run between spaces read from the precomputed tables (one-word runs, general runs)
    # against the pattern over the whole text
    assert ENGINE._raw(text) == ENGINE._raw_words_of(text)


def _plain_best(
    shape: str, key: str | None, subj: str | None, objs: tuple[str, ...], neg: bool
) -> Any:
    """The intention scoring as documented: every match rule of every intention, in order."""
    scoring = RELEVANCE.scoring
    distances = ENGINE._distances

    def score(rule: Any) -> int | None:
        if rule.shape is not None and shape not in rule.shape:
            return None
        if rule.negated is not None and rule.negated != neg:
            return None
        points = (scoring.shape if rule.shape is not None else 0) + (
            scoring.negation if rule.negated is not None else 0
        )
        for wanted, concept, weight in (
            (rule.key, key, scoring.key),
            (rule.subject, subj, scoring.subject),
        ):
            if wanted is not None:
                found = distances(concept).get(wanted) if concept is not None else None
                if found is None:
                    return None
                points += weight - found
        if rule.object is not None:
            near = [
                (distances(o) or {o: 0})[rule.object] + at
                for at, o in enumerate(objs)
                if rule.object in (distances(o) or {o: 0})
            ]
            if not near:
                return None
            points += scoring.object - min(near)
        return points

    best: tuple[int, int, str] | None = None
    for order, (iid, intention) in enumerate(ENGINE.intentions.items()):
        for rule in intention.match:
            points = score(rule)
            if points is not None and (best is None or (points, -order) > best[:2]):
                best = (points, -order, iid)
    return None if best is None else best[2]


CONCEPTS = sorted(KB.concepts.concepts)


@settings(max_examples=300, deadline=None)
@given(
    shape=st.sampled_from(sorted(ENGINE.shapes | {"bare"})),
    key=st.none() | st.sampled_from(CONCEPTS),
    subj=st.none() | st.sampled_from(CONCEPTS),
    objs=st.lists(st.sampled_from([*CONCEPTS, "NOT-A-CONCEPT"]), max_size=2),
    neg=st.booleans(),
)
def test_scoring_by_the_precomputed_key_rules_equals_the_plain_scoring(
    shape: str, key: str | None, subj: str | None, objs: list[str], neg: bool
) -> None:
    chosen, _ = ENGINE._best(shape, key, subj, tuple(objs), neg)
    assert chosen == _plain_best(shape, key, subj, tuple(objs), neg)


def test_scoring_the_clauses_of_the_corpora_equals_the_plain_scoring(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    calls: list[tuple[Any, ...]] = []
    scored = ENGINE._best

    def record(engine: Engine, *args: Any) -> Any:
        calls.append(args)
        return scored(*args)

    monkeypatch.setattr(Engine, "_best", record)
    for path in sorted(CORPORA.glob("*.tsv")):
        for line in path.read_text(encoding="utf-8").splitlines():
            if "\t" in line and not line.startswith("#"):
                ENGINE.meaning(line.split("\t")[1])
    monkeypatch.undo()
    assert len(calls) > 1000
    for args in dict.fromkeys(calls):
        assert scored(*args)[0] == _plain_best(*args)


REWRITE_WORDS = sorted({w for key in ENGINE.vocabulary.rewrites for w in key.split()})
SPACES = st.sampled_from([" ", "  ", "\t", "\n", " \u00a0", "\r\n "])


@settings(max_examples=150, deadline=None)
@given(
    words=st.lists(st.sampled_from(WORDS + REWRITE_WORDS), max_size=14),
    gaps=st.lists(SPACES, min_size=15, max_size=15),
    edges=st.tuples(st.sampled_from(["", " ", "\t"]), st.sampled_from(["", " ", "\n"])),
)
def test_runs_placed_by_length_or_by_search_equal_the_word_pattern(
    words: list[str], gaps: list[str], edges: tuple[str, str]
) -> None:
    # single-spaced texts are placed by adding lengths, others by searching each run
    text = edges[0] + "".join(w + g for w, g in zip(words, gaps, strict=False)).rstrip() + edges[1]
    assert ENGINE._raw(text) == ENGINE._raw_words_of(text)
    single = " ".join(words)
    assert ENGINE._raw(single) == ENGINE._raw_words_of(single)


@settings(max_examples=200, deadline=None)
@given(words=st.lists(st.sampled_from(WORDS + REWRITE_WORDS), max_size=10))
def test_the_rewrite_pass_is_skipped_only_when_it_changes_nothing(words: list[str]) -> None:
    raw = ENGINE._raw(" ".join(words))[:3]
    rewritten = ENGINE._rewrite(*raw)
    if ENGINE._rewrite_index.keys().isdisjoint(itertools.pairwise(raw[0])):
        assert rewritten == raw


def test_the_first_word_index_holds_every_multi_word_pair() -> None:
    firsts = ENGINE._word_firsts
    pairs = {(a, b): node for a, nexts in firsts.items() for b, node in nexts.items()}
    assert pairs.keys() == ENGINE._word_index.keys()
    assert all(pairs[key] is node for key, node in ENGINE._word_index.items())
