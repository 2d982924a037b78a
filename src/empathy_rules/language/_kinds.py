"""The language engine's kinds: vocabularies (with their grammars) and intentions."""

from __future__ import annotations

from empathy_rules.knowledge import Kind
from empathy_rules.language._compile import (
    INTENTIONS,
    LANGUAGES,
    VOCABULARIES,
    compile_intentions,
    compile_vocabulary,
    link_languages,
)

__all__ = ["KINDS"]

KINDS: tuple[Kind, ...] = (
    Kind(
        "vocabulary",
        frozenset({1}),
        "vocabulary.schema.json",
        compile_vocabulary,
        link=link_languages,
        description="words of one language: categories, concepts, contractions, fillers",
        sections=(VOCABULARIES, LANGUAGES),
        needs=("intentions",),
    ),
    Kind(
        "intentions",
        frozenset({1}),
        "intentions.schema.json",
        compile_intentions,
        description="speech intentions: concept pair, match rules, examples, GIR reply",
        sections=(INTENTIONS,),
    ),
)
