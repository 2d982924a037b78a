"""Language understanding: Lark grammars + YAML vocabularies → MEANING(u) and intentions.

``meaning(kb, "I don't feel cold")`` gives ``Meaning(concepts=("FEEL", "COLD"),
intention="STATE-COLD", negated=True, ...)``; see ``docs/language.md``.
"""

from __future__ import annotations

from empathy_rules.language._answer import Answer, AnswerMatcher, answer
from empathy_rules.language._compile import Language
from empathy_rules.language._engine import MAX_UTTERANCE, Memo, Tokens, build_parser
from empathy_rules.language._evaluate import (
    Evaluation,
    LabelledAnswer,
    Miss,
    evaluate,
    read_answers,
)
from empathy_rules.language._kinds import KINDS
from empathy_rules.language._meaning import language, meaning
from empathy_rules.language._model import (
    SLOT,
    Choice,
    ClauseMeaning,
    Intention,
    MatchRule,
    Meaning,
    QuestionRelevance,
    Relevance,
    Sense,
    Vocabulary,
)

__all__ = [
    "KINDS",
    "MAX_UTTERANCE",
    "SLOT",
    "Answer",
    "AnswerMatcher",
    "Choice",
    "ClauseMeaning",
    "Evaluation",
    "Intention",
    "LabelledAnswer",
    "Language",
    "MatchRule",
    "Meaning",
    "Memo",
    "Miss",
    "QuestionRelevance",
    "Relevance",
    "Sense",
    "Tokens",
    "Vocabulary",
    "answer",
    "build_parser",
    "evaluate",
    "language",
    "meaning",
    "read_answers",
]
