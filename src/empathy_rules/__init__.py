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
    from empathy_rules._assembly import (
        KnowledgeBase,
        check,
        compile_rule_set,
        default_kinds,
        is_inherited,
        load,
        load_default,
    )
    from empathy_rules.attributes import AnswerAttribute, TouchAttribute
    from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
    from empathy_rules.dialogue import (
        Conversation,
        InteractionLogWriter,
        Response,
        TestRun,
        Touch,
        Turn,
        run_tests,
    )
    from empathy_rules.emotion import EmotionModel, Expression
    from empathy_rules.errors import (
        EmpathyRulesError,
        InputError,
        MissingExtraError,
        RuleSetError,
        UnknownNameError,
    )
    from empathy_rules.knowledge import (
        Checks,
        ConceptHierarchy,
        ConditionalQuestion,
        Kind,
        KindRegistry,
        LoadLimits,
    )

__all__ = [
    "AnswerAttribute",
    "Checks",
    "ConceptHierarchy",
    "ConditionalQuestion",
    "Conversation",
    "Diagnostic",
    "EmotionModel",
    "EmpathyRulesError",
    "Expression",
    "InputError",
    "InteractionLogWriter",
    "Kind",
    "KindRegistry",
    "KnowledgeBase",
    "LoadLimits",
    "MissingExtraError",
    "Response",
    "RuleSetError",
    "Severity",
    "SourceLocation",
    "TestRun",
    "Touch",
    "TouchAttribute",
    "Turn",
    "UnknownNameError",
    "__version__",
    "check",
    "compile_rule_set",
    "default_kinds",
    "is_inherited",
    "load",
    "load_default",
    "run_tests",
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
    "MissingExtraError": "errors",
    "UnknownNameError": "errors",
    "Conversation": "dialogue",
    "InteractionLogWriter": "dialogue",
    "InteractionLog": ("dialogue", "InteractionLog"),  # deprecated: InteractionLogWriter
    "Response": "dialogue",
    "TestRun": "dialogue",
    "Touch": "dialogue",
    "run_tests": "dialogue",
    "Turn": "dialogue",
    "EmotionModel": "emotion",
    "Expression": "emotion",
    "Checks": "knowledge",
    "ConceptHierarchy": "knowledge",
    "ConditionalQuestion": "knowledge",
    "Kind": "knowledge",
    "KindRegistry": "knowledge",
    "LoadLimits": "knowledge",
    "KnowledgeBase": "_assembly",
    "check": "_assembly",
    "compile_rule_set": "_assembly",
    "default_kinds": "_assembly",
    "is_inherited": "_assembly",
    "load": "_assembly",
    "load_default": "_assembly",
}


__getattr__, __dir__ = lazy_exports(__name__, _WHERE, __all__)
