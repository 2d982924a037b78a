"""The compiled, immutable rule set that the engines read: concepts, questions and sections.

Each kind defines named entries in one or more *sections* (``"questions"``,
``"emotion-models"``, …). :class:`Entries` is one section: a read-only mapping whose unknown
names raise :class:`~empathy_rules.errors.UnknownNameError` with a "did you mean". The
assembly's :class:`empathy_rules.KnowledgeBase` adds a typed attribute per engine section.

A load of files that passed every check before may leave some kinds uncompiled until one of
their sections is first read (see ``_compile``); that happens once, under a lock, and cannot
fail for a rule set that compiled before, so the object still behaves as immutable.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Generic, TypeVar, overload

from empathy_rules.errors import InputError, UnknownNameError
from empathy_rules.knowledge._concepts import ConceptHierarchy, normalise_reference
from empathy_rules.knowledge._context import did_you_mean
from empathy_rules.knowledge._priority import SECTION as PRIORITY_TABLES
from empathy_rules.knowledge._priority import PriorityTable
from empathy_rules.knowledge._questions import SECTION as QUESTIONS
from empathy_rules.knowledge._questions import ConditionalQuestion

__all__ = ["CompiledRuleSet", "Entries", "Section", "SectionTable"]

T = TypeVar("T")
D = TypeVar("D")


@dataclass(frozen=True)
class Section(Generic[T]):
    """A typed name of a section: ``kb.section(POLICIES)`` is an ``Entries[Policy]``."""

    name: str


class Entries(Mapping[str, T]):
    """The entries of one section by name; read-only, and an unknown name says what is near."""

    __slots__ = ("_items", "section")

    def __init__(self, section: str, items: Mapping[str, T]) -> None:
        self.section = section
        self._items: Mapping[str, T] = MappingProxyType(dict(items))

    def __getitem__(self, name: str) -> T:
        try:
            return self._items[name]
        except (KeyError, TypeError):
            raise self._unknown(name) from None

    @overload
    def get(self, name: str, /) -> T | None: ...
    @overload
    def get(self, name: str, default: T | D, /) -> T | D: ...
    def get(self, name: str, default: Any = None, /) -> Any:
        """The entry ``name``, or ``default`` (no error) when there is none."""
        return self._items.get(name, default)

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __repr__(self) -> str:
        return f"Entries({self.section!r}, {sorted(self._items)!r})"

    def _unknown(self, name: object) -> UnknownNameError:
        if not isinstance(name, str):
            return UnknownNameError(f"a `{self.section}` entry is named by a string, not {name!r}")
        hint = did_you_mean(name, self._items)
        if hint is None:
            known = ", ".join(sorted(self._items)[:12]) or "none"
            hint = f"`{self.section}` has: {known}"
        return UnknownNameError(f"unknown `{self.section}` entry `{name}`; {hint}")


Compiler = Callable[[str], Mapping[str, Mapping[str, Any]]]
"""Compiles the deferred kind owning a section; returns every section it (and its needs) made."""


class SectionTable:
    """Every section of a compiled rule set; sections of deferred kinds compile on first read."""

    __slots__ = ("_compile", "_known", "_lock", "_ready")

    def __init__(
        self,
        ready: Mapping[str, Mapping[str, Any]],
        known: frozenset[str] = frozenset(),
        deferred: Compiler | None = None,
    ) -> None:
        self._ready: dict[str, Entries[Any]] = {n: Entries(n, e) for n, e in ready.items()}
        self._known = known | frozenset(ready)
        self._compile = deferred
        self._lock = threading.Lock()

    @property
    def names(self) -> frozenset[str]:
        """Every section name this rule set's kinds declare."""
        return self._known

    def get(self, name: str) -> Entries[Any]:
        """One section (empty when the rule set defines no entry in it)."""
        found = self._ready.get(name)
        if found is not None:
            return found
        if name not in self._known:
            hint = did_you_mean(name, self._known) or "sections: " + ", ".join(sorted(self._known))
            raise UnknownNameError(f"unknown section `{name}`; {hint}")
        with self._lock:
            found = self._ready.get(name)
            if found is None:
                made = self._compile(name) if self._compile is not None else {}
                for section, entries in made.items():
                    self._ready.setdefault(section, Entries(section, entries))
                found = self._ready.setdefault(name, Entries(name, {}))
        return found

    def everything(self) -> dict[str, Entries[Any]]:
        """Every section, compiling whatever is still deferred."""
        return {name: self.get(name) for name in sorted(self._known)}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SectionTable):
            return NotImplemented
        mine, theirs = self.everything(), other.everything()
        return {n: dict(e) for n, e in mine.items() if e} == {
            n: dict(e) for n, e in theirs.items() if e
        }

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True, eq=True)
class CompiledRuleSet:
    """Everything a rule set defines, compiled and indexed; safe to share between sessions.

    The engines read it: :attr:`concepts`, :attr:`questions`, :attr:`priority_tables`, and
    any kind's section through :meth:`section`. Two compiled from equal data are equal,
    wherever the files were.
    """

    name: str
    concepts: ConceptHierarchy
    sections: SectionTable = field(repr=False)
    files: tuple[str, ...] = field(default=(), compare=False)

    @overload
    def section(self, name: Section[T]) -> Entries[T]: ...
    @overload
    def section(self, name: str) -> Entries[Any]: ...
    def section(self, name: str | Section[Any]) -> Entries[Any]:
        """The entries of one section; an unknown section name raises :class:`InputError`."""
        return self.sections.get(name.name if isinstance(name, Section) else name)

    @property
    def questions(self) -> Entries[ConditionalQuestion]:
        """Conditional questions by id (``QUESTION/TEMPERATURE/COLD``)."""
        return self.sections.get(QUESTIONS)

    @property
    def priority_tables(self) -> Entries[PriorityTable]:
        """PRIORITY tables by name."""
        return self.sections.get(PRIORITY_TABLES)

    def question(self, reference: str) -> ConditionalQuestion:
        """A question by id, written with or without ``<>`` and in any case."""
        if not isinstance(reference, str):
            raise InputError(f"a question id is a string, not {type(reference).__name__}")
        wanted = "/".join(normalise_reference(p) for p in reference.split("/"))
        found = self.questions.get(wanted)
        if found is None:
            hint = did_you_mean(wanted, self.questions)
            raise UnknownNameError(
                f"unknown question `{reference}`" + (f"; {hint}" if hint else "")
            )
        return found
