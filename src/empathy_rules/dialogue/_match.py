"""MATCH(C_u, C): which CONDITION attribute an answer's MEANING(u) gives a question (Section 3).

For C_u = MEANING(u) = [c_u1, c_u2] and a conditional question c_qi:

1. Nothing said (MEANING(NULL) = [NOTHING, NULL], or an intention meaning "no answer") is
   NOTHING.
2. The answer's own polarity: c_u1 is-a AFFIRMATIVE is positive, is-a NEGATIVE negative
   ("yes", "no", "I don't want to touch" = [NEGATIVE, TOUCH], "I hate it" = [DISLIKE, *]).
3. The answer's relation to the question: the first of c_u2, c_u1 that contrasts the
   question's focus (HOT for COLD: a contrast declared in the hierarchy)
   relates negatively; one that is-a the focus (FREEZING for COLD, CHOCOLATE for
   CHOCOLATE) relates positively. Other concepts of the question's path are not used: for
   "Do you like chocolates?" the answer "I like music" is OTHERS, not AFFIRMATIVE.
4. Neither a polarity nor a relation: OTHERS (GIR understands it). Otherwise the answer is
   AFFIRMATIVE when polarity × relation × (negated ? -1 : 1) is positive, else NEGATIVE:
   "I feel cold" [FEEL, COLD] is AFFIRMATIVE because FEEL is not negative and c_qi includes
   COLD; "I feel hot" is NEGATIVE because HOT contrasts COLD; "I don't feel cold" is NEGATIVE
   because it is negated.

An attribute the question's CONDITION does not list falls back to OTHERS.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from empathy_rules.attributes import AnswerAttribute

if TYPE_CHECKING:
    from empathy_rules.knowledge import ConceptHierarchy, ConditionalQuestion
    from empathy_rules.language import Meaning

__all__ = ["match_answer", "relation"]

_AFFIRMATIVE = AnswerAttribute.AFFIRMATIVE.value
_NEGATIVE = AnswerAttribute.NEGATIVE.value
_NOTHING = AnswerAttribute.NOTHING.value


def relation(concepts: ConceptHierarchy, question: ConditionalQuestion, concept: str) -> int:
    """+1 if ``concept`` is what the question asks about, -1 if it contrasts it, else 0."""
    focus = question.focus
    if concept not in concepts.ancestors:
        return 0
    if concepts.contrasts(concept, focus) or concepts.contrasts(focus, concept):
        return -1
    if concepts.is_a(concept, focus):
        return 1
    return 0


def _polarity(concepts: ConceptHierarchy, concept: str | None) -> int:
    if concept is None or concept not in concepts.ancestors:
        return 0
    if concepts.is_a(concept, _NEGATIVE):
        return -1
    if concepts.is_a(concept, _AFFIRMATIVE):
        return 1
    return 0


def match_answer(
    concepts: ConceptHierarchy, question: ConditionalQuestion, meaning: Meaning
) -> AnswerAttribute:
    """MATCH(MEANING(u), [c, c_qi]) over c in CONDITION(c_qi): the answer attribute C_u1."""
    first, second = meaning.concepts
    if first == _NOTHING and second is None:
        return _allowed(question, AnswerAttribute.NOTHING)
    polarity = _polarity(concepts, first)
    related = 0
    for concept in (second, first):
        if concept is not None:
            related = relation(concepts, question, concept)
            if related:
                break
    if polarity == 0 and related == 0:
        return _allowed(question, AnswerAttribute.OTHERS)
    sign = (polarity or 1) * (related or 1) * (-1 if meaning.negated else 1)
    attribute = AnswerAttribute.AFFIRMATIVE if sign > 0 else AnswerAttribute.NEGATIVE
    return _allowed(question, attribute)


def _allowed(question: ConditionalQuestion, attribute: AnswerAttribute) -> AnswerAttribute:
    if question.condition and attribute.value not in question.condition:
        return AnswerAttribute.OTHERS
    return attribute
