"""empathy_rules: empathetic, multimodal conversations and emotions for companion robots.

Knowledge lives in YAML and Lark files (``rules/``, ``grammars/``), checked by JSON Schemas
(``schemas/``); this package compiles them into an immutable :class:`KnowledgeBase` and runs
the engines over it. Names are imported on first use, so ``import empathy_rules`` is cheap and
a program that only reads a microphone never loads the rule-set machinery.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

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

_WHERE = {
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


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'empathy_rules' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"empathy_rules.{module}"), name)
    globals()[name] = value  # later lookups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
