"""MEANING(u): the public entry point over a knowledge base's compiled languages."""

from __future__ import annotations

from typing import TYPE_CHECKING

from empathy_rules.errors import InputError
from empathy_rules.language._compile import LANGUAGES, Language, language_of
from empathy_rules.language._model import Meaning

if TYPE_CHECKING:
    from empathy_rules.knowledge import CompiledRuleSet

__all__ = ["language", "meaning"]


def language(kb: CompiledRuleSet, code: str | None = None) -> Language:
    """The compiled language ``code`` of ``kb`` (default ``en``, else its only/first one)."""
    languages = kb.section(LANGUAGES)
    if code is not None and not isinstance(code, str):
        raise InputError(f"a language is named by a string, not {type(code).__name__}")
    found = language_of(languages, code)
    if found is None:
        known = ", ".join(sorted(languages)) or "none"
        raise InputError(
            f"the rule set has no language `{code}` (languages: {known})"
            if code
            else "the rule set defines no language (no vocabulary file)"
        )
    return found


def meaning(kb: CompiledRuleSet, utterance: str, *, language_code: str | None = None) -> Meaning:
    """MEANING(u) = [c_u1, c_u2], the intention, negation, confidence and span of ``utterance``.

    An empty or whitespace-only utterance is [NOTHING, NULL]. Raises :class:`InputError` for
    a non-string or an utterance over 1,000,000 characters.
    """
    return language(kb, language_code).engine.meaning(utterance)
