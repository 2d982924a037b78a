"""What a document kind is, and the registry that composes kinds into one rule-set language.

The knowledge layer offers the mechanism only: a :class:`Kind` (a schema plus the functions
that compile and link its documents), a :class:`KindRef` (a kind known by name before its
module is imported), and a :class:`KindRegistry` that composes them. Each engine declares its
own kinds (``empathy_rules.<engine>.KINDS``); the assembly (``empathy_rules.load``) composes
them with this layer's own kinds (:data:`KINDS`) and any a third party registers through the
``empathy_rules.kinds`` entry-point group (see ``docs/architecture.md``).
"""

from __future__ import annotations

import hashlib
import importlib
import os
import sys
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from importlib.machinery import PathFinder
from pathlib import Path
from typing import Any, Protocol

from empathy_rules.errors import EmpathyRulesError
from empathy_rules.knowledge._concept_compile import compile_concepts, link_concepts
from empathy_rules.knowledge._concepts import SECTION as CONCEPTS
from empathy_rules.knowledge._context import CompileContext
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._priority import SECTION as PRIORITY_TABLES
from empathy_rules.knowledge._priority import compile_priority_tables
from empathy_rules.knowledge._questions import SECTION as QUESTIONS
from empathy_rules.knowledge._questions import compile_questions, link_questions

__all__ = [
    "ENTRY_POINT_GROUP",
    "KINDS",
    "CompileFunction",
    "Kind",
    "KindRef",
    "KindRegistry",
    "LinkFunction",
    "entry_point_kinds",
]

ENTRY_POINT_GROUP = "empathy_rules.kinds"
"""The entry-point group through which an installed package adds kinds (a Kind or a tuple)."""

CompileFunction = Callable[[Document, CompileContext], None]
LinkFunction = Callable[[CompileContext], None]


class _Traversable(Protocol):
    def read_text(self, encoding: str | None = ...) -> str: ...


@dataclass(frozen=True)
class Kind:
    """A document kind: its JSON Schema plus the function that compiles one document.

    ``compile`` turns one validated document into entries (``ctx.define``); the optional
    ``link`` runs once after every document compiled, for checks that need the whole rule set.
    ``schema`` is a bundled schema's file name (``"policies.schema.json"``), a path (or
    ``importlib.resources`` file) of a schema, or the schema itself as a mapping. ``sections``
    names the sections the kind defines; ``needs`` the kinds whose sections its ``link`` reads
    (they compile first). ``phase`` orders compilation when everything compiles at once
    (the concept hierarchy is phase 0).
    """

    name: str
    versions: frozenset[int]
    schema: str | Path | _Traversable | Mapping[str, Any]
    compile: CompileFunction
    link: LinkFunction | None = None
    phase: int = 1
    description: str = ""
    sections: tuple[str, ...] = ()
    needs: tuple[str, ...] = ()


@dataclass(frozen=True)
class KindRef:
    """A kind declared by ``package``'s ``KINDS``, known here by name until it is needed.

    A load of files that passed every check before imports ``package`` only when one of
    ``sections`` is first read, so a program that never reads them never imports it.
    """

    name: str
    package: str
    versions: frozenset[int]
    sections: tuple[str, ...]
    needs: tuple[str, ...] = ()
    description: str = ""

    def resolve(self) -> Kind:
        """The declared kind (imports its package); raises if the two disagree."""
        declared: Iterable[Kind] = importlib.import_module(self.package).KINDS
        for kind in declared:
            if kind.name == self.name:
                if (kind.versions, kind.sections, kind.needs) != (
                    self.versions,
                    self.sections,
                    self.needs,
                ):
                    raise EmpathyRulesError(
                        f"kind `{self.name}`: {self.package}.KINDS disagrees with its reference"
                    )
                return kind
        raise EmpathyRulesError(f"{self.package}.KINDS declares no kind `{self.name}`")


class KindRegistry(Mapping[str, "Kind | KindRef"]):
    """An immutable, ordered set of kinds by name; compose with :meth:`with_kinds`.

    A ``partial`` registry reads only its own kinds from a rule set and passes over documents
    of any other kind, so one layer can load its part of a rule set written for all of them.
    """

    __slots__ = ("_kinds", "partial")

    def __init__(self, kinds: Iterable[Kind | KindRef] = (), *, partial: bool = False) -> None:
        table: dict[str, Kind | KindRef] = {}
        for kind in kinds:
            if not isinstance(kind, Kind | KindRef):
                raise TypeError(f"a kind is a Kind or a KindRef, not {type(kind).__name__}")
            if kind.name in table:
                raise EmpathyRulesError(f"kind `{kind.name}` is registered twice")
            table[kind.name] = kind
        self._kinds = table
        self.partial = partial

    def with_kinds(self, *kinds: Kind | KindRef) -> KindRegistry:
        """A new registry with ``kinds`` added (a name already taken is an error)."""
        return KindRegistry([*self._kinds.values(), *kinds], partial=self.partial)

    def __getitem__(self, name: str) -> Kind | KindRef:
        return self._kinds[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._kinds)

    def __len__(self) -> int:
        return len(self._kinds)

    def __repr__(self) -> str:
        return f"KindRegistry({', '.join(self._kinds)})"

    def kind(self, name: str) -> Kind:
        """The kind ``name``, its package imported if it was only referenced."""
        declared = self._kinds[name]
        return declared if isinstance(declared, Kind) else declared.resolve()

    def section_owners(self) -> dict[str, str]:
        """Which kind defines each declared section."""
        return {section: k.name for k in self._kinds.values() for section in k.sections}

    def fingerprint(self) -> str:
        """A digest of what the registry holds: a change re-checks cached rule sets."""
        digest = hashlib.sha256(b"partial" if self.partial else b"")
        for name, kind in self._kinds.items():
            digest.update(f"{name}\0{sorted(kind.versions)}\0{kind.sections}\0".encode())
            if isinstance(kind, KindRef):
                digest.update(kind.package.encode())
            else:
                digest.update(_code_identity(kind).encode())
        return digest.hexdigest()


def _code_identity(kind: Kind) -> str:
    """The compile functions' modules and source files, and the schema, of a kind."""
    parts = [repr(kind.schema)]
    for function in (kind.compile, kind.link):
        if function is None or function.__module__.startswith("empathy_rules."):
            continue  # the library's own code is in the library digest (see ``_cache``)
        module = importlib.import_module(function.__module__)
        parts.append(f"{function.__module__}.{function.__qualname__}")
        source = getattr(module, "__file__", None)
        if source is not None and Path(source).is_file():
            parts.append(hashlib.sha256(Path(source).read_bytes()).hexdigest())
    return "\0".join(parts)


def _declared_anywhere(group: str) -> bool:
    """False only when no distribution on ``sys.path`` can declare ``group``: a scan of the
    ``*.dist-info``/``*.egg-info`` folders' ``entry_points.txt`` that spares importing
    :mod:`importlib.metadata` (~25 ms) in the common case. True whenever unsure."""
    if any(
        f is not PathFinder and getattr(f, "find_distributions", None) is not None
        for f in sys.meta_path
    ):
        return True  # another finder may know distributions this scan cannot see
    for entry in sys.path:
        try:
            children = list(os.scandir(entry or "."))
        except (FileNotFoundError, NotADirectoryError):
            if Path(entry).is_file():
                return True  # a zip on the path
            continue
        except OSError:
            return True
        for child in children:
            name = child.name.lower()
            if name.endswith(".egg"):
                return True
            if not name.endswith((".dist-info", ".egg-info")):
                continue
            try:
                if group.encode() in (Path(child.path) / "entry_points.txt").read_bytes():
                    return True
            except (FileNotFoundError, NotADirectoryError):
                continue
            except OSError:
                return True
    return False


def entry_point_kinds() -> tuple[Kind, ...]:
    """Kinds that installed packages offer through the ``empathy_rules.kinds`` group."""
    if not _declared_anywhere(ENTRY_POINT_GROUP):
        return ()
    from importlib import metadata  # noqa: PLC0415 - costly, and only when a package declares kinds

    found: list[Kind] = []
    for point in sorted(metadata.entry_points(group=ENTRY_POINT_GROUP), key=lambda p: p.name):
        value = point.load()
        offered = (value,) if isinstance(value, Kind) else tuple(value)
        for kind in offered:
            if not isinstance(kind, Kind):
                raise EmpathyRulesError(
                    f"entry point `{point.name}` ({point.value}) offers {type(kind).__name__}, "
                    "not an empathy_rules Kind"
                )
            found.append(kind)
    return tuple(found)


def _manifest(doc: Document, ctx: CompileContext) -> None:
    """A manifest is read by the rule-set layout, not compiled; one elsewhere is a mistake."""
    ctx.error(
        "E206",
        "a `rule-set` manifest must be the `ruleset.yaml` at the top of its folder",
        doc.loc("kind"),
        hint="rename it to `ruleset.yaml` in the rule set's folder",
    )


RULE_SET = Kind(
    "rule-set",
    frozenset({1}),
    "rule-set.schema.json",
    _manifest,
    description="a rule set's manifest: name, extends, include",
)

KINDS: tuple[Kind, ...] = (
    RULE_SET,
    Kind(
        "concept-hierarchy",
        frozenset({1}),
        "concept-hierarchy.schema.json",
        compile_concepts,
        link=link_concepts,
        phase=0,
        description="concepts with is-a, contrast and synonyms",
        sections=(CONCEPTS,),
    ),
    Kind(
        "priority-tables",
        frozenset({1}),
        "priority-tables.schema.json",
        compile_priority_tables,
        description="PRIORITY(C_u1, C_a1) tables",
        sections=(PRIORITY_TABLES,),
    ),
    Kind(
        "conditional-questions",
        frozenset({1}),
        "conditional-questions.schema.json",
        compile_questions,
        link=link_questions,
        description="conditional questions with CONDITION, SPEECH and REPLY tables",
        sections=(QUESTIONS,),
        needs=("priority-tables",),
    ),
)
"""The knowledge layer's own kinds: the manifest, concepts, PRIORITY tables and questions."""
