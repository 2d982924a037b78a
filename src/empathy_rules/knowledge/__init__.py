"""Knowledge files: loading with positions, schemas, the concept hierarchy, compiling."""

from empathy_rules.knowledge._compile import check, compile_rule_set, load, load_default
from empathy_rules.knowledge._concepts import Concept, ConceptHierarchy
from empathy_rules.knowledge._context import CompileContext, Kind
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._kb import KnowledgeBase
from empathy_rules.knowledge._kinds import KINDS
from empathy_rules.knowledge._priority import PriorityCell, PriorityTable, Winner
from empathy_rules.knowledge._questions import Cell, ConditionalQuestion, Reply, ReplyRule
from empathy_rules.knowledge._templates import PLACEHOLDERS, Template
from empathy_rules.knowledge._yaml import LoadLimits

__all__ = [
    "KINDS",
    "PLACEHOLDERS",
    "Cell",
    "CompileContext",
    "Concept",
    "ConceptHierarchy",
    "ConditionalQuestion",
    "Document",
    "Kind",
    "KnowledgeBase",
    "LoadLimits",
    "PriorityCell",
    "PriorityTable",
    "Reply",
    "ReplyRule",
    "Template",
    "Winner",
    "check",
    "compile_rule_set",
    "load",
    "load_default",
]
