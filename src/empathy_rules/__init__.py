"""empathy_rules: empathetic, multimodal conversations and emotions for companion robots.

Knowledge lives in YAML and Lark files (``rules/``, ``grammars/``), checked by JSON Schemas
(``schemas/``); this package compiles them into an immutable :class:`KnowledgeBase` and runs
the engines over it.
"""

from empathy_rules._version import __version__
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
