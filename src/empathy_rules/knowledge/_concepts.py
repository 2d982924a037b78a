"""The concept hierarchy: UPPER-CASE concepts with is-a parents, contrasts and synonyms.

This module is the hierarchy as data and its lookups; compiling concept-hierarchy files and
resolving other files' references is :mod:`._concept_compile`, which the compile context
(holding the hierarchy) does not need.

A reference to a concept may be written ``COLD``, ``<COLD>`` (the papers' spelling), in any
case (``cold``, ``left hand``), or as an is-a path such as ``TEMPERATURE/COLD``; every
spelling resolves to the one canonical name.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from empathy_rules.diagnostics import SourceLocation
from empathy_rules.errors import InputError
from empathy_rules.knowledge._names import did_you_mean

__all__ = ["SECTION", "Ancestors", "Concept", "ConceptHierarchy", "normalise_reference"]

SECTION = "concepts"
_SPACES = re.compile(r"[\s_]+")


def normalise_reference(text: str) -> str:
    """``" <left hand> "`` → ``"LEFT-HAND"``: strip, drop angle brackets, upper-case."""
    ref = text.strip()
    if ref.startswith("<") and ref.endswith(">"):
        ref = ref[1:-1].strip()
    return _SPACES.sub("-", ref).upper()


@dataclass(frozen=True)
class Concept:
    """One concept as written in a concept-hierarchy file."""

    name: str
    parents: tuple[str, ...] = ()
    contrast: tuple[str, ...] = ()
    synonyms: tuple[str, ...] = ()
    label: str = ""
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)


@dataclass(frozen=True, eq=True)
class ConceptHierarchy:
    """The compiled hierarchy: lookups, is-a, contrast and labels, all precomputed."""

    concepts: Mapping[str, Concept]
    aliases: Mapping[str, str] = field(repr=False)
    ancestors: Mapping[str, frozenset[str]] = field(repr=False)
    contrasted: Mapping[str, frozenset[str]] = field(repr=False)

    def __contains__(self, reference: object) -> bool:
        return isinstance(reference, str) and self.lookup(reference) is not None

    def __iter__(self) -> Iterator[str]:
        return iter(self.concepts)

    def __len__(self) -> int:
        return len(self.concepts)

    def lookup(self, reference: str) -> str | None:
        """The canonical name ``reference`` denotes, or None."""
        if "/" not in reference:
            return self.aliases.get(normalise_reference(reference))
        parts = [self.aliases.get(normalise_reference(p)) for p in reference.split("/")]
        if any(p is None for p in parts):
            return None
        names = [p for p in parts if p is not None]
        for upper, lower in itertools.pairwise(names):
            if not self.is_a(lower, upper):
                return None
        return names[-1]

    def resolve(self, reference: str) -> str:
        """Like :meth:`lookup` but raises :class:`InputError` with a suggestion."""
        if not isinstance(reference, str):
            raise InputError(f"a concept is named by a string, not {type(reference).__name__}")
        name = self.lookup(reference)
        if name is None:
            hint = did_you_mean(normalise_reference(reference), self.aliases)
            raise InputError(f"unknown concept `{reference}`" + (f"; {hint}" if hint else ""))
        return name

    def is_a(self, concept: str, ancestor: str) -> bool:
        """True if ``concept`` is ``ancestor`` or descends from it."""
        closure = self.ancestors
        if isinstance(closure, Ancestors):
            return closure.reaches(concept, ancestor)
        return ancestor in closure.get(concept, frozenset())

    def contrasts(self, first: str, second: str) -> bool:
        """True if the two concepts (or any of their ancestors) are declared contrasting."""
        opposed = self.contrasted.get(first, frozenset())
        if not opposed:
            return False
        closure = self.ancestors
        if isinstance(closure, Ancestors):
            return any(a in opposed for a in closure.walk(second))
        return not opposed.isdisjoint(closure.get(second, frozenset()))

    def parents(self, concept: str) -> tuple[str, ...]:
        """The direct is-a parents of ``concept``."""
        return self.concepts[concept].parents

    def path(self, concept: str) -> str:
        """The is-a path from a root along first parents: ``STATE/TEMPERATURE/COLD``."""
        chain = [concept]
        while self.concepts[chain[-1]].parents:
            chain.append(self.concepts[chain[-1]].parents[0])
        return "/".join(reversed(chain))

    def label(self, concept: str) -> str:
        """The words a reply uses for the concept: ``left hand`` for ``LEFT-HAND``."""
        found = self.concepts.get(concept)
        if found is not None and found.label:
            return found.label
        return concept.replace("-", " ").lower()


class Ancestors(Mapping[str, frozenset[str]]):
    """The reflexive-transitive is-a closure, kept as the parents of each concept.

    A full ancestor set per concept is quadratic in an is-a chain (10,000 concepts deep: 50 M
    entries); this mapping stores the parents only, and walks them when asked, so memory stays
    linear in the hierarchy and :meth:`reaches` costs at most the concept's ancestry.
    """

    def __init__(self, parents: Mapping[str, tuple[str, ...]]) -> None:
        self._parents = dict(parents)

    def __getitem__(self, name: str) -> frozenset[str]:
        if name not in self._parents:
            raise KeyError(name)
        return frozenset(self.walk(name))

    def __iter__(self) -> Iterator[str]:
        return iter(self._parents)

    def __len__(self) -> int:
        return len(self._parents)

    def __contains__(self, name: object) -> bool:
        return name in self._parents

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Ancestors):
            return self._parents == other._parents
        return Mapping.__eq__(self, other)

    __hash__ = None  # type: ignore[assignment]

    def walk(self, name: str) -> Iterator[str]:
        """``name`` and every concept it is-a, each once (cycles are safe)."""
        if name not in self._parents:
            return
        seen = {name}
        pending = [name]
        while pending:
            node = pending.pop()
            yield node
            for parent in self._parents.get(node, ()):
                if parent not in seen:
                    seen.add(parent)
                    pending.append(parent)

    def reaches(self, name: str, ancestor: str) -> bool:
        """True if ``name`` is ``ancestor`` or descends from it."""
        return any(node == ancestor for node in self.walk(name))
