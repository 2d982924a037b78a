"""Compiling concept-hierarchy files, and resolving concept references from other kinds.

``compile_concepts`` reads one file's concepts; ``link_concepts`` checks the hierarchy as a
whole (unknown names, cycles, contrasts) and publishes it as ``ctx.concepts``, which the
other kinds' compile functions then read through :func:`resolve_ref` and
:func:`attribute_keys`.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

from empathy_rules.diagnostics import SourceLocation
from empathy_rules.knowledge._concepts import (
    SECTION,
    Ancestors,
    Concept,
    ConceptHierarchy,
    normalise_reference,
)
from empathy_rules.knowledge._context import CompileContext
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._names import did_you_mean

__all__ = ["attribute_keys", "compile_concepts", "link_concepts", "resolve_ref"]


def _names(value: Any) -> list[str]:
    if value is None:
        return []
    return [value] if isinstance(value, str) else [str(v) for v in value]


def compile_concepts(doc: Document, ctx: CompileContext) -> None:
    """Define every concept of a ``concept-hierarchy`` document."""
    for raw_name, given in doc.data.get("concepts", {}).items():
        body = given or {}
        name = normalise_reference(raw_name)
        at = doc.key_loc("concepts", raw_name)
        concept = Concept(
            name=name,
            parents=tuple(_names(body.get("is_a"))),
            contrast=tuple(_names(body.get("contrast"))),
            synonyms=tuple(normalise_reference(s) for s in _names(body.get("synonyms"))),
            label=str(body.get("label", "")),
            description=str(body.get("description", "")),
            location=at,
        )
        ctx.define(
            SECTION,
            name,
            (concept, doc.file, raw_name),
            at,
            override=bool(body.get("override")),
            what="concept",
        )


def link_concepts(ctx: CompileContext) -> None:
    """Check the hierarchy as a whole and publish it as ``ctx.concepts``."""
    entries = {name: d.value for name, d in ctx.section(SECTION).items()}
    aliases = _aliases(entries, ctx)
    resolved = _resolve(entries, aliases, ctx)
    order = _topological(resolved, ctx)
    ancestors = Ancestors({name: resolved[name].parents for name in order})
    direct = _direct_contrasts(resolved, ancestors, ctx)
    _report_common_descendants(resolved, order, direct, ctx)
    ctx.concepts = ConceptHierarchy(
        MappingProxyType(resolved),
        MappingProxyType(aliases),
        ancestors,
        MappingProxyType(_inherited(resolved, order, direct)),
    )


_Entry = tuple[Concept, str, str]
"""A defined concept as compiled from one file: the concept, its file and its name as written."""


def _aliases(entries: Mapping[str, _Entry], ctx: CompileContext) -> dict[str, str]:
    """Every name and synonym → the concept it names (E307 for a synonym taken twice)."""
    aliases: dict[str, str] = {name: name for name in entries}
    for name, (concept, file, raw) in entries.items():
        doc = ctx.document(file)
        for index, synonym in enumerate(concept.synonyms):
            at = (
                doc.loc("concepts", raw, "synonyms", index)
                if doc
                else concept.location or SourceLocation(file)
            )
            owner = aliases.get(synonym)
            if owner is not None and owner != name:
                ctx.error(
                    "E307",
                    f"`{synonym}` already names concept `{owner}`; it cannot also "
                    f"be a synonym of `{name}`",
                    at,
                )
                continue
            aliases[synonym] = name
    return aliases


def _resolve(
    entries: Mapping[str, _Entry], aliases: Mapping[str, str], ctx: CompileContext
) -> dict[str, Concept]:
    """Each concept with its parents and contrasts resolved to names (E301 for an unknown one)."""

    def ref(value: str, file: str, path: tuple[str | int, ...], fallback: Any) -> str | None:
        found = aliases.get(normalise_reference(value))
        if found is None:
            doc = ctx.document(file)
            at = doc.loc(*path) if doc else fallback
            ctx.error(
                "E301",
                f"unknown concept `{value}`",
                at,
                hint=did_you_mean(normalise_reference(value), aliases),
            )
        return found

    resolved: dict[str, Concept] = {}
    for name, (concept, file, raw) in entries.items():
        parents = tuple(
            p
            for i, v in enumerate(concept.parents)
            if (p := ref(v, file, ("concepts", raw, "is_a", i), concept.location)) is not None
        )
        contrast = tuple(
            c
            for i, v in enumerate(concept.contrast)
            if (c := ref(v, file, ("concepts", raw, "contrast", i), concept.location)) is not None
        )
        resolved[name] = Concept(
            name,
            parents,
            contrast,
            concept.synonyms,
            concept.label,
            concept.description,
            concept.location,
        )
    return resolved


def _direct_contrasts(
    resolved: Mapping[str, Concept], ancestors: Ancestors, ctx: CompileContext
) -> dict[str, set[str]]:
    """The declared contrasts made symmetric (E305 for one with itself or its own line)."""
    direct: dict[str, set[str]] = {name: set() for name in resolved}
    for name, concept in resolved.items():
        for other in concept.contrast:
            if other == name or ancestors.reaches(name, other) or ancestors.reaches(other, name):
                relation = "itself" if other == name else "a concept it is-a, or that is-a it"
                ctx.error(
                    "E305",
                    f"`{name}` contrasts `{other}`, {relation}",
                    concept.location or SourceLocation("?"),
                    hint="a concept cannot contrast itself, an ancestor or a descendant",
                )
                continue
            direct[name].add(other)
            direct[other].add(name)
    return direct


def _shared_union(own: frozenset[str], inherited: list[frozenset[str]]) -> frozenset[str]:
    """``own`` ∪ every inherited set, reusing an inherited set when it already holds the rest,
    so a chain without new members shares one object instead of copying it at every link."""
    parts = [part for part in inherited if part]
    if own:
        parts.append(own)
    if not parts:
        return frozenset()
    if len(parts) == 1:
        return parts[0]
    largest = max(parts, key=len)
    if all(part <= largest for part in parts):
        return largest
    return frozenset().union(*parts)


def _propagate(
    concepts: Mapping[str, Concept], order: list[str], own: Mapping[str, frozenset[str]]
) -> dict[str, frozenset[str]]:
    """For each concept, the union of ``own`` over its ancestry (parents before children)."""
    found: dict[str, frozenset[str]] = {}
    for name in order:
        inherited = [found[p] for p in concepts[name].parents if p in found]
        found[name] = _shared_union(own.get(name, frozenset()), inherited)
    return found


def _inherited(
    concepts: Mapping[str, Concept], order: list[str], direct: Mapping[str, set[str]]
) -> dict[str, frozenset[str]]:
    """Each concept's contrasting concepts: those its ancestors (or itself) contrast."""
    own = {name: frozenset(others) for name, others in direct.items() if others}
    return _propagate(concepts, order, own)


def _report_common_descendants(
    concepts: Mapping[str, Concept],
    order: list[str],
    direct: Mapping[str, set[str]],
    ctx: CompileContext,
) -> None:
    """E305 for two contrasting concepts with a common descendant, at the first concept (in
    is-a order) where their lines meet."""
    own = {name: frozenset({name}) for name, others in direct.items() if others}
    lines = _propagate(concepts, order, own)
    reported: set[tuple[str, str]] = set()
    for meet in order:
        mine = lines[meet]
        if len(mine) < 2 or any(lines.get(p) is mine for p in concepts[meet].parents):
            continue  # the same set as a parent's: any meeting was reported there
        for name in sorted(mine):
            for other in sorted(direct[name] & mine):
                if name >= other or (name, other) in reported:
                    continue
                reported.add((name, other))
                where = concepts[name].location
                ctx.error(
                    "E305",
                    f"`{meet}` is-a both `{name}` and `{other}`, which contrast"
                    + (f" (declared at {where})" if where is not None else ""),
                    concepts[meet].location or where or SourceLocation("?"),
                    hint=f"drop one of `{meet}`'s is-a links, or the contrast",
                )


def _topological(concepts: Mapping[str, Concept], ctx: CompileContext) -> list[str]:
    """Every concept, parents before children; reports each is-a cycle once (iterative DFS)."""
    done: set[str] = set()
    order: list[str] = []
    reported: set[frozenset[str]] = set()
    for root in concepts:
        if root in done:
            continue
        stack: list[tuple[str, int]] = [(root, 0)]
        on_path: dict[str, int] = {root: 0}
        while stack:
            node, index = stack[-1]
            parents = concepts[node].parents
            if index < len(parents):
                stack[-1] = (node, index + 1)
                parent = parents[index]
                if parent in on_path:
                    cycle = [n for n, _ in stack[on_path[parent] :]]
                    if frozenset(cycle) not in reported:
                        reported.add(frozenset(cycle))
                        shown = " → ".join([*cycle, parent])
                        ctx.error(
                            "E302",
                            f"cyclic is-a hierarchy: {shown}",
                            concepts[node].location or SourceLocation("?"),
                            hint="remove one of the `is_a` links",
                        )
                    continue
                if parent not in done:
                    on_path[parent] = len(stack)
                    stack.append((parent, 0))
                continue
            stack.pop()
            del on_path[node]
            done.add(node)
            order.append(node)
    return order


def attribute_keys(
    ctx: CompileContext, doc: Document, table: Mapping[str, Any], *path: str | int
) -> dict[str, str]:
    """The keys of a mapping keyed by attributes (``AFFIRMATIVE`` or ``<AFFIRMATIVE>``):
    canonical name -> the key as written. Two spellings of one name are E303."""
    found: dict[str, str] = {}
    for raw in table:
        name = normalise_reference(str(raw))
        if name in found:
            ctx.error(
                "E303",
                f"`{raw}` and `{found[name]}` both name {name}",
                doc.key_loc(*path, raw),
                hint="keep one of them",
            )
            continue
        found[name] = str(raw)
    return found


def resolve_ref(
    ctx: CompileContext,
    doc: Document,
    value: Any,
    *path: str | int,
    what: str = "concept",
    at: SourceLocation | None = None,
) -> str | None:
    """Resolve a concept reference written in ``doc`` at ``path`` (or exactly ``at``); E301
    with a hint if unknown."""
    hierarchy = ctx.concepts
    if hierarchy is None or not isinstance(value, str):
        return None
    found = hierarchy.lookup(value)
    if found is None:
        where = at if at is not None else doc.loc(*path)
        if "/" in value and all(hierarchy.lookup(p) for p in value.split("/")):
            ctx.error(
                "E308",
                f"`{value}` is not an is-a path of the concept hierarchy",
                where,
                hint="write the path from ancestor to descendant",
            )
        else:
            ctx.error(
                "E301",
                f"unknown {what} `{value}`",
                where,
                hint=did_you_mean(normalise_reference(value), hierarchy.aliases),
            )
    return found
