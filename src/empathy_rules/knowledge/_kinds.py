"""The table of document kinds: each is one JSON Schema plus one compile function.

Adding a kind means writing its schema in ``schemas/``, its compile (and optional link)
function, and one line here.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from empathy_rules.knowledge._concepts import compile_concepts, link_concepts
from empathy_rules.knowledge._context import CompileContext, Kind
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._priority import compile_priority_tables
from empathy_rules.knowledge._questions import compile_questions, link_questions

__all__ = ["KINDS"]


def _manifest(doc: Document, ctx: CompileContext) -> None:
    """A manifest is read by the rule-set layout, not compiled; one elsewhere is a mistake."""
    ctx.error("E206", "a `rule-set` manifest must be the `ruleset.yaml` at the top of its folder",
              doc.loc("kind"), hint="rename it to `ruleset.yaml` in the rule set's folder")  # fmt: skip


_TABLE: tuple[Kind, ...] = (
    Kind("rule-set", frozenset({1}), "rule-set.schema.json", _manifest,
         description="a rule set's manifest: name, extends, include"),
    Kind("concept-hierarchy", frozenset({1}), "concept-hierarchy.schema.json", compile_concepts,
         link=link_concepts, phase=0, description="concepts with is-a, contrast and synonyms"),
    Kind("priority-tables", frozenset({1}), "priority-tables.schema.json", compile_priority_tables,
         description="PRIORITY(C_u1, C_a1) tables"),
    Kind("conditional-questions", frozenset({1}), "conditional-questions.schema.json",
         compile_questions, link=link_questions,
         description="conditional questions with CONDITION, SPEECH and REPLY tables"),
)  # fmt: skip

KINDS: Mapping[str, Kind] = MappingProxyType({kind.name: kind for kind in _TABLE})
