"""Language understanding: Lark grammars + YAML vocabularies → MEANING(u) and intentions.

``meaning(kb, "I don't feel cold")`` gives ``Meaning(concepts=("FEEL", "COLD"),
intention="STATE-COLD", negated=True, ...)``; see ``docs/language.md``.
"""

from __future__ import annotations

from empathy_rules.language._compile import Language
from empathy_rules.language._engine import MAX_UTTERANCE, Tokens, build_parser
from empathy_rules.language._kinds import KINDS
from empathy_rules.language._meaning import language, meaning
from empathy_rules.language._model import (
    SLOT,
    Choice,
    Intention,
    MatchRule,
    Meaning,
    Sense,
    Vocabulary,
)

__all__ = [
    "KINDS",
    "MAX_UTTERANCE",
    "SLOT",
    "Choice",
    "Intention",
    "Language",
    "MatchRule",
    "Meaning",
    "Sense",
    "Tokens",
    "Vocabulary",
    "build_parser",
    "language",
    "meaning",
]
