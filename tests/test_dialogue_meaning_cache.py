"""The per-session LRU of MEANING(u) by text: the cached meaning equals the uncached one."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.dialogue import Conversation
from empathy_rules.dialogue._meaning_cache import MAX_TEXT, MeaningCache
from empathy_rules.language import language

HELD_OUT = Path(__file__).parent / "data" / "language" / "heldout.yaml"
UTTERANCES = [str(row[0]) for row in yaml.safe_load(HELD_OUT.read_text(encoding="utf-8"))]
KB = er.load_default()
ENGINE = language(KB).engine


def test_cached_meanings_equal_uncached_ones_for_every_held_out_utterance() -> None:
    cache = MeaningCache(ENGINE.meaning, size=16)
    for _ in range(2):  # the second pass is served (partly) from the cache
        for utterance in UTTERANCES:
            assert cache(utterance) == ENGINE.meaning(utterance)
    assert len(cache) == 16


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from([*UTTERANCES[:20], "yes", "no", "", "yes yes"]), max_size=40))
def test_cache_is_bounded_and_transparent(texts: list[str]) -> None:
    cache = MeaningCache(ENGINE.meaning, size=4)
    for text in texts:
        assert cache(text) == ENGINE.meaning(text)
        assert len(cache) <= 4


def test_least_recently_heard_text_is_forgotten_first() -> None:
    calls: list[str] = []

    def compute(text: str) -> object:
        calls.append(text)
        return ENGINE.meaning(text)

    cache = MeaningCache(compute, size=2)  # type: ignore[arg-type]
    for text in ["yes", "no", "yes", "maybe", "yes", "no"]:
        cache(text)
    assert calls == ["yes", "no", "maybe", "no"]  # "no" was the oldest when "maybe" came


def test_long_texts_are_not_remembered() -> None:
    cache = MeaningCache(ENGINE.meaning)
    text = "yes " * (MAX_TEXT // 4 + 1)
    assert cache(text) == ENGINE.meaning(text)
    assert len(cache) == 0


def test_a_cache_holds_at_least_one_text() -> None:
    with pytest.raises(ValueError, match="at least one"):
        MeaningCache(ENGINE.meaning, size=0)


def test_repeated_turns_give_the_same_replies_as_fresh_sessions() -> None:
    repeated = Conversation(KB, seed=1, clock=lambda: 0.0)
    turn = repeated.ask("REQUEST/TOUCH/HEAD")
    for utterance in UTTERANCES[:60] * 2:
        fresh = Conversation(KB, seed=1, clock=lambda: 0.0)
        expected = fresh.respond(fresh.ask("REQUEST/TOUCH/HEAD"), utterance)
        got = repeated.respond(turn, utterance)
        assert (got.text, got.answer, got.meaning) == (
            expected.text,
            expected.answer,
            expected.meaning,
        )


def test_a_cache_made_for_an_engine_owns_its_memo_and_equals_the_engine() -> None:
    cache = MeaningCache.of(ENGINE, size=8)
    texts = ["I feel cold", "no, I'm fine", "I feel hot", "I feel cold"]
    assert [cache(t) for t in texts] == [ENGINE.meaning(t) for t in texts]
    assert len(cache) == 3
