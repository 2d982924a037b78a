"""Knowledge files: loading with positions, schemas, concepts, questions, and the kind mechanism.

This layer knows no engine. It reads YAML with source positions, validates it against a
kind's JSON Schema, and compiles it with the kinds it is given (a :class:`KindRegistry`):
its own (:data:`KINDS`: the manifest, concepts, PRIORITY tables, conditional questions) and
those each engine declares. ``empathy_rules.load`` composes them; see ``docs/architecture.md``.
"""

from empathy_rules.knowledge._cache import cache_folder
from empathy_rules.knowledge._compile import Checks, compile_rule_set, load_rule_set
from empathy_rules.knowledge._concept_compile import resolve_ref
from empathy_rules.knowledge._concepts import SECTION as CONCEPTS
from empathy_rules.knowledge._concepts import Concept, ConceptHierarchy, normalise_reference
from empathy_rules.knowledge._contained import read_contained, relative_imports
from empathy_rules.knowledge._context import CompileContext, Defined, did_you_mean
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._kb import CompiledRuleSet, Entries, Section, SectionTable
from empathy_rules.knowledge._kinds import (
    ENTRY_POINT_GROUP,
    KINDS,
    CompileFunction,
    Kind,
    KindRef,
    KindRegistry,
    LinkFunction,
    entry_point_kinds,
)
from empathy_rules.knowledge._priority import SECTION as PRIORITY_TABLES
from empathy_rules.knowledge._priority import PriorityCell, PriorityChoice, PriorityTable
from empathy_rules.knowledge._questions import SECTION as QUESTIONS
from empathy_rules.knowledge._questions import Cell, ConditionalQuestion, Reply, ReplyRule
from empathy_rules.knowledge._templates import PLACEHOLDERS, Template, TemplateSyntaxError
from empathy_rules.knowledge._yaml import LoadLimits

__all__ = [
    "CONCEPTS",
    "ENTRY_POINT_GROUP",
    "KINDS",
    "PLACEHOLDERS",
    "PRIORITY_TABLES",
    "QUESTIONS",
    "Cell",
    "Checks",
    "CompileContext",
    "CompileFunction",
    "CompiledRuleSet",
    "Concept",
    "ConceptHierarchy",
    "ConditionalQuestion",
    "Defined",
    "Document",
    "Entries",
    "Kind",
    "KindRef",
    "KindRegistry",
    "LinkFunction",
    "LoadLimits",
    "PriorityCell",
    "PriorityChoice",
    "PriorityTable",
    "Reply",
    "ReplyRule",
    "Section",
    "SectionTable",
    "Template",
    "TemplateSyntaxError",
    "cache_folder",
    "compile_rule_set",
    "did_you_mean",
    "entry_point_kinds",
    "load_rule_set",
    "normalise_reference",
    "read_contained",
    "relative_imports",
    "resolve_ref",
]
