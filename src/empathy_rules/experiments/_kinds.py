"""The experiments layer's kind: semantic-differential questionnaires (paper 000, Section 4)."""

from __future__ import annotations

from empathy_rules.experiments._questionnaire import SECTION as QUESTIONNAIRES
from empathy_rules.experiments._questionnaire import compile_questionnaires
from empathy_rules.knowledge import Kind

__all__ = ["KINDS"]

KINDS: tuple[Kind, ...] = (
    Kind(
        "questionnaire",
        frozenset({1}),
        "questionnaire.schema.json",
        compile_questionnaires,
        description="semantic-differential questionnaires: adjective pairs, factors, TC_n",
        sections=(QUESTIONNAIRES,),
    ),
)
