"""Bad input: any string gives a Meaning or a clear InputError, in bounded work."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules import KnowledgeBase
from empathy_rules.language import MAX_UTTERANCE, Meaning, language


@pytest.fixture(scope="module")
def kb() -> KnowledgeBase:
    return er.load_default()


def _valid(found: Meaning, text: str) -> None:
    assert isinstance(found, Meaning)
    assert 0.0 <= found.confidence <= 1.0
    if found.span is not None:
        start, end = found.span
        assert 0 <= start < end <= len(text)
    assert found.reply is None or "{" not in found.reply or found.intention is not None


_SETTINGS = settings(max_examples=150, deadline=None,
                     suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip


@_SETTINGS
@given(text=st.text(max_size=300))
def test_any_unicode_string(kb: KnowledgeBase, text: str) -> None:
    _valid(kb.meaning(text), text)


@_SETTINGS
@given(
    text=st.text(
        alphabet=st.sampled_from("cold hot I'm no  not yes \u00e9\u0130\u00df.,!"), max_size=2000
    )
)
def test_work_is_bounded_by_the_length(kb: KnowledgeBase, text: str) -> None:
    """Linear work: one pass over the words, at most ``max_tokens`` of them reach the parser,
    and no span points outside the text."""
    engine = language(kb).engine
    tokens = engine.tokenize(text)
    assert len(tokens.categories) <= engine.vocabulary.max_tokens
    assert tokens.total <= len(text)
    assert all(0 <= a < b <= len(text) for a, b in tokens.spans)
    _valid(kb.meaning(text), text)


@_SETTINGS
@given(data=st.binary(max_size=300))
def test_binary_garbage_decoded_as_latin_1(kb: KnowledgeBase, data: bytes) -> None:
    text = data.decode("latin-1")
    _valid(kb.meaning(text), text)


@_SETTINGS
@given(
    words=st.lists(
        st.sampled_from(
            sorted({w for w in er.load_default().section("languages")["en"].vocabulary.words})
        ),
        max_size=30,
    )
)
def test_utterances_built_from_the_vocabulary(kb: KnowledgeBase, words: list[str]) -> None:
    text = " ".join(words)
    found = kb.meaning(text)
    _valid(found, text)
    assert found == kb.meaning(text)  # deterministic
    assert (kb.meaning(text.upper()).intention, kb.meaning(text.upper()).concepts) == (
        found.intention, found.concepts)  # fmt: skip


@pytest.mark.parametrize(
    "text",
    [
        "😀😀😀 I feel cold 🥶",
        "\x00\x01\x07 cold \x1b[31m",
        "أنا أشعر بالبرد",  # right-to-left text
        "\u202eI feel cold\u202c",
        "İ feel cold",  # lower() changes the length of this string
        "ß" * 1000,
        "{touched} {0} %s ../../etc/passwd",
    ],
)
def test_strange_strings(kb: KnowledgeBase, text: str) -> None:
    _valid(kb.meaning(text), text)


def test_nothing_in_an_utterance_reaches_a_reply(kb: KnowledgeBase) -> None:
    found = kb.meaning("I feel cold {touched} ../../etc/passwd")
    assert found.reply == kb.meaning("I feel cold").reply


def test_a_megabyte_run_of_one_word(kb: KnowledgeBase) -> None:
    text = ("cold " * (MAX_UTTERANCE // 5))[:MAX_UTTERANCE]
    found = kb.meaning(text)
    assert found.intention == "STATE-COLD"


def test_long_input_is_cut_to_the_token_limit(kb: KnowledgeBase) -> None:
    engine = language(kb).engine
    text = " ".join(["cold", "hot"] * 50_000)
    tokens = engine.tokenize(text)
    assert len(tokens.categories) == engine.vocabulary.max_tokens
    _valid(kb.meaning(text), text)


def test_too_long_is_an_input_error(kb: KnowledgeBase) -> None:
    with pytest.raises(er.InputError, match="longer than the limit"):
        kb.meaning("a" * (MAX_UTTERANCE + 1))


@pytest.mark.parametrize("value", [None, 42, b"I feel cold", ["I", "feel"]])
def test_non_strings_are_input_errors(kb: KnowledgeBase, value: object) -> None:
    with pytest.raises(er.InputError, match="utterance is a string"):
        kb.meaning(value)  # type: ignore[arg-type]
