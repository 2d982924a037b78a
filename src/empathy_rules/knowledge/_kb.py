"""The compiled, immutable knowledge base that the engines read."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from empathy_rules.errors import InputError
from empathy_rules.knowledge._concepts import ConceptHierarchy, normalise_reference
from empathy_rules.knowledge._context import did_you_mean
from empathy_rules.knowledge._priority import PriorityTable
from empathy_rules.knowledge._questions import ConditionalQuestion

if TYPE_CHECKING:
    from empathy_rules.language import Meaning

__all__ = ["KnowledgeBase"]

_EMPTY: Mapping[str, Any] = {}


@dataclass(frozen=True)
class KnowledgeBase:
    """Everything a rule set defines, compiled and indexed; safe to share between sessions.

    ``sections`` maps a section name (``"questions"``, ``"priority-tables"``, and the sections
    of later kinds) to its entries by name. Two knowledge bases compiled from equal data are
    equal, wherever the files were.
    """

    name: str
    concepts: ConceptHierarchy
    sections: Mapping[str, Mapping[str, Any]]
    files: tuple[str, ...] = field(default=(), compare=False)

    def section(self, name: str) -> Mapping[str, Any]:
        """The entries of one section (empty when the rule set defines none)."""
        return self.sections.get(name, _EMPTY)

    @property
    def questions(self) -> Mapping[str, ConditionalQuestion]:
        """Conditional questions by id (``QUESTION/TEMPERATURE/COLD``)."""
        return self.section("questions")

    @property
    def priority_tables(self) -> Mapping[str, PriorityTable]:
        """PRIORITY tables by name."""
        return self.section("priority-tables")

    def question(self, reference: str) -> ConditionalQuestion:
        """A question by id, written with or without ``<>`` and in any case."""
        if not isinstance(reference, str):
            raise InputError(f"a question id is a string, not {type(reference).__name__}")
        wanted = "/".join(normalise_reference(p) for p in reference.split("/"))
        found = self.questions.get(wanted)
        if found is None:
            hint = did_you_mean(wanted, self.questions)
            raise InputError(f"unknown question `{reference}`" + (f"; {hint}" if hint else ""))
        return found

    def meaning(self, utterance: str) -> Meaning:
        """MEANING(u): the concept pair and intention of an utterance (see ``language``)."""
        from empathy_rules.language import meaning  # noqa: PLC0415 - language builds on knowledge

        return meaning(self, utterance)
