"""Asking once when an answer is unclear: the CLARIFY step around MATCH.

Below a question's ``clarify`` threshold (the vocabulary's ``relevance:`` data; ``false``
reproduces the paper exactly) the robot does not guess: it asks ``CLARIFY_QUESTION`` and
MATCHes the reply against the same question. A second unclear answer falls back to OTHERS,
so GIR or the question's OTHERS reply answers it.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import TYPE_CHECKING

from empathy_rules.attributes import AnswerAttribute, TouchAttribute
from empathy_rules.errors import InputError
from empathy_rules.language import AnswerMatcher, Relevance, language

if TYPE_CHECKING:
    from empathy_rules.dialogue._touch import TouchReading
    from empathy_rules.knowledge import CompiledRuleSet as KnowledgeBase
    from empathy_rules.knowledge import ConditionalQuestion
    from empathy_rules.language import Answer, Meaning

__all__ = ["CLARIFY_QUESTION", "Clarifier"]

CLARIFY_QUESTION = "Sorry — was that a yes?"
"""What the robot asks when it is not sure of an answer."""


class Clarifier:
    """MATCH with confidence for one session, and whether a reading needs asking again."""

    def __init__(self, kb: KnowledgeBase) -> None:
        self.kb = kb
        try:
            self.relevance: Relevance | None = language(kb).vocabulary.relevance
        except InputError:  # a rule set without a language: the paper's MATCH only
            self.relevance = None
        self._matcher = (
            AnswerMatcher(kb.concepts, self.relevance) if self.relevance is not None else None
        )
        self.match: Callable[[ConditionalQuestion, Meaning], Answer | None] = (
            _no_answer if self._matcher is None else self._matcher.answer
        )
        """The relevant answer with its confidence (None without a language)."""
        self.answerer: Callable[[ConditionalQuestion], Callable[[Meaning], Answer | None]] = (
            _no_answerer if self._matcher is None else self._matcher.answerer
        )
        """:attr:`match` for one question, as one call."""
        self._thresholds: dict[str, float | None] = {}

    def unclear(
        self,
        question: ConditionalQuestion,
        found: Answer | None,
        reading: TouchReading | None,
        meaning: Meaning | None = None,
    ) -> bool:
        """True when the robot should ask once: confidence below the question's threshold,
        no touch result that decides the reply anyway, and not an off-topic answer GIR
        understood (an OTHERS answer with an intention gets its own reply)."""
        if found is None or self.relevance is None:
            return False
        attribute = found[0]  # .attribute (by index: read per turn)
        if attribute is _OTHERS and meaning is not None and meaning.intention:
            return False
        if attribute is _NOTHING:
            return False
        if reading is not None and reading.attribute is not _NON_TOUCHED:
            return False
        qid = question.id
        if qid in self._thresholds:
            threshold = self._thresholds[qid]
        else:
            threshold = self._thresholds[qid] = self.relevance.of(qid).clarify
        return threshold is not None and found[1] < threshold  # .confidence


_OTHERS = AnswerAttribute.OTHERS
_NOTHING = AnswerAttribute.NOTHING
_NON_TOUCHED = TouchAttribute.NON_TOUCHED


def _no_answer(question: ConditionalQuestion, meaning: Meaning) -> Answer | None:
    """MATCH with relevance of a rule set without a language: none."""
    return None


def _no_answerer(question: ConditionalQuestion) -> Callable[[Meaning], Answer | None]:
    """MATCH with relevance for one question of a rule set without a language: none."""
    return partial(_no_answer, question)
