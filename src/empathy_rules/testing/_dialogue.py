"""Hypothesis strategies for conversation turns over a knowledge base.

``utterances(kb)`` draws what speech recognition might hand over: an intention's example, a
string of vocabulary words, or either with fillers, odd casing and lost punctuation.
``touch_events(kb, question)`` draws touches on the positions of the rule set's device profile
(every position concept when it has none), in time order inside the answer window.
``turns(kb)`` draws whole turns: a question, an utterance or silence, and touches.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from hypothesis import strategies as st

from empathy_rules.dialogue import Touch, TouchPositions

if TYPE_CHECKING:
    from empathy_rules import KnowledgeBase
    from empathy_rules.knowledge import ConditionalQuestion

__all__ = ["TurnInput", "positions", "touch_events", "turns", "utterances"]

_FILLERS = ("um", "uh", "well", "hmm", "er")


@dataclass(frozen=True)
class TurnInput:
    """One drawn turn: the question, what is said (None: silence) and the touches."""

    question: str
    utterance: str | None
    touches: tuple[Touch, ...]


def _examples(kb: KnowledgeBase) -> list[str]:
    found: list[str] = []
    for intention in kb.language.intentions.values():
        found.extend(getattr(intention, "examples", ()))
    return sorted(set(found))


def _words(kb: KnowledgeBase) -> list[str]:
    words: set[str] = set()
    for vocabulary in kb.language.vocabularies.values():
        words.update(getattr(vocabulary, "words", {}))
    return sorted(words)


def _noisy(draw: st.DrawFn, text: str) -> str:
    words = text.split()
    insert_filler: bool = draw(st.booleans())
    if words and insert_filler:
        at = draw(st.integers(0, len(words)))
        words.insert(at, draw(st.sampled_from(_FILLERS)))
    repeat_word: bool = draw(st.booleans())
    if words and repeat_word:
        at = draw(st.integers(0, len(words) - 1))
        words.insert(at, words[at])  # a repeated word
    out = " ".join(words)
    casing = draw(st.sampled_from(["keep", "lower", "upper", "strip"]))
    if casing == "lower":
        out = out.lower()
    elif casing == "upper":
        out = out.upper()
    elif casing == "strip":
        out = "".join(ch for ch in out if ch.isalnum() or ch in " '")
    return out


def utterances(kb: KnowledgeBase) -> st.SearchStrategy[str]:
    """Utterances built from the rule set's intention examples and vocabulary."""
    examples = _examples(kb)
    words = _words(kb)
    choices: list[st.SearchStrategy[str]] = []
    if examples:
        choices.append(st.sampled_from(examples))
    if words:
        choices.append(st.lists(st.sampled_from(words), min_size=1, max_size=6).map(" ".join))
    if not choices:
        choices.append(st.text(max_size=40))
    base = st.one_of(choices)

    @st.composite
    def build(draw: st.DrawFn) -> str:
        text: str = draw(base)
        noisy: bool = draw(st.booleans())
        return _noisy(draw, text) if noisy else text

    return build()


def positions(kb: KnowledgeBase) -> list[str]:
    """The touchable positions: the device profiles' sensors, else every POSITION concept.

    These are the positions :class:`~empathy_rules.dialogue.Conversation` accepts as touches
    (:class:`~empathy_rules.dialogue.TouchPositions`).
    """
    return list(TouchPositions.of(kb).names())


def touch_events(
    kb: KnowledgeBase, question: ConditionalQuestion | None = None, *, max_touches: int = 3
) -> st.SearchStrategy[tuple[Touch, ...]]:
    """Touches in time order within the question's answer window (asked at t = 0)."""
    window = question.answer_window if question is not None else 10.0
    where = st.sampled_from(positions(kb))
    counts, onset = st.integers(0, max_touches), st.floats(0.0, window)
    durations, pressures = st.floats(0.0, 5.0), st.none() | st.floats(0.0, 1.0)

    @st.composite
    def build(draw: st.DrawFn) -> tuple[Touch, ...]:
        count = draw(counts)
        onsets = sorted(draw(st.lists(onset, min_size=count, max_size=count)))
        return tuple(Touch(draw(where), at, draw(durations), draw(pressures)) for at in onsets)

    return build()


def turns(
    kb: KnowledgeBase, questions: Sequence[str] | None = None
) -> st.SearchStrategy[TurnInput]:
    """Whole turns over ``questions`` (default: every question of the rule set)."""
    ids = sorted(questions if questions is not None else kb.questions)
    chosen = st.sampled_from(ids)
    said = st.none() | utterances(kb)
    events = {
        qid: touch_events(kb, kb.questions[qid])
        for qid in ids
        if kb.questions[qid].is_touch_request
    }  # built once: a strategy per touch request, not per example

    @st.composite
    def build(draw: st.DrawFn) -> TurnInput:
        qid: str = draw(chosen)
        utterance: str | None = draw(said)
        touches = draw(events[qid]) if qid in events else ()
        return TurnInput(qid, utterance, touches)

    return build()
