"""The experiments layer's kind: semantic-differential questionnaires (paper 000, Section 4)."""

from __future__ import annotations

from empathy_rules.experiments._questionnaire import SECTION as QUESTIONNAIRES
from empathy_rules.experiments._questionnaire import compile_questionnaires
from empathy_rules.experiments._survey import SECTION as SURVEYS
from empathy_rules.experiments._survey import compile_surveys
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
    Kind(
        "survey",
        frozenset({1}),
        "survey.schema.json",
        compile_surveys,
        description="multiple-choice surveys after a study (paper 001 §4.3)",
        sections=(SURVEYS,),
    ),
)
