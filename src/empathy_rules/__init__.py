"""empathy_rules: empathetic, multimodal conversations and emotions for companion robots.

Knowledge lives in YAML and Lark files (``rules/``, ``grammars/``), checked by JSON Schemas
(``schemas/``); this package compiles them into an immutable :class:`KnowledgeBase` and runs
the engines over it. Names are imported on first use, so ``import empathy_rules`` is cheap and
a program that only reads a microphone never loads the rule-set machinery.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from empathy_rules._lazy import lazy_exports
from empathy_rules._version import __version__

if TYPE_CHECKING:
    from empathy_rules.attributes import AnswerAttribute, TouchAttribute
    from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
    from empathy_rules.dialogue import Conversation, InteractionLog, Response, Touch, Turn
    from empathy_rules.emotion import EmotionModel, Expression
    from empathy_rules.errors import EmpathyRulesError, InputError, RuleSetError
    from empathy_rules.knowledge import (
        ConceptHierarchy,
        ConditionalQuestion,
        KnowledgeBase,
        LoadLimits,
        check,
        load,
        load_default,
    )

__all__ = [
    "AnswerAttribute",
    "ConceptHierarchy",
    "ConditionalQuestion",
    "Conversation",
    "Diagnostic",
    "EmotionModel",
    "EmpathyRulesError",
    "Expression",
    "InputError",
    "InteractionLog",
    "KnowledgeBase",
    "LoadLimits",
    "Response",
    "RuleSetError",
    "Severity",
    "SourceLocation",
    "Touch",
    "TouchAttribute",
    "Turn",
    "__version__",
    "check",
    "load",
    "load_default",
]

_WHERE: dict[str, str | tuple[str, str]] = {
    "AnswerAttribute": "attributes",
    "TouchAttribute": "attributes",
    "Diagnostic": "diagnostics",
    "Severity": "diagnostics",
    "SourceLocation": "diagnostics",
    "EmpathyRulesError": "errors",
    "InputError": "errors",
    "RuleSetError": "errors",
    "Conversation": "dialogue",
    "InteractionLog": "dialogue",
    "Response": "dialogue",
    "Touch": "dialogue",
    "Turn": "dialogue",
    "EmotionModel": "emotion",
    "Expression": "emotion",
    "ConceptHierarchy": "knowledge",
    "ConditionalQuestion": "knowledge",
    "KnowledgeBase": "knowledge",
    "LoadLimits": "knowledge",
    "check": "knowledge",
    "load": "knowledge",
    "load_default": "knowledge",
}


__getattr__, __dir__ = lazy_exports(__name__, _WHERE, __all__)
