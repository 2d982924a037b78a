"""Load → validate → compile: from a rule set on disk to a :class:`KnowledgeBase`."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from pathlib import Path
from types import MappingProxyType
from typing import Any

from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation, sort_key
from empathy_rules.errors import RuleSetError
from empathy_rules.knowledge._cache import is_verified, mark_verified, rule_set_digest
from empathy_rules.knowledge._concepts import SECTION as CONCEPTS
from empathy_rules.knowledge._context import CompileContext
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._header import to_document
from empathy_rules.knowledge._kb import KnowledgeBase
from empathy_rules.knowledge._kinds import KINDS
from empathy_rules.knowledge._ruleset import DEFAULT_NAME, discover, display_path
from empathy_rules.knowledge._yaml import LoadLimits, parse_yaml, read_text
from empathy_rules.knowledge.resources import bundled

__all__ = ["check", "compile_rule_set", "load", "load_default"]

Source = str | os.PathLike[str]


def _read(path: Path, limits: LoadLimits, diagnostics: list[Diagnostic]) -> tuple[str, str] | None:
    display = display_path(path)
    text, problems = read_text(path, display, limits)
    diagnostics.extend(problems)
    return None if text is None else (display, text)


def _document(
    display: str, text: str, limits: LoadLimits, diagnostics: list[Diagnostic], *, verify: bool
) -> Document | None:
    raw, problems = parse_yaml(text, display, limits)
    diagnostics.extend(problems)
    if raw is None:
        return None
    document, problems = to_document(raw, validate=verify)
    diagnostics.extend(problems)
    return document


def compile_rule_set(
    source: Source | None = None,
    *,
    limits: LoadLimits | None = None,
    verify: bool | None = True,
) -> tuple[KnowledgeBase | None, list[Diagnostic]]:
    """Compile the rule set at ``source`` (default: the bundled one); never raises for bad input.

    Returns the knowledge base (None when there are errors) and every diagnostic, sorted.
    ``verify=True`` runs every check; ``None`` skips the expensive ones (schema validation,
    example parsing) for files that already passed them unchanged (see ``_cache``).
    Anything that still goes wrong (a source that is not a path, a bug, memory running out)
    is an E000 diagnostic, never an exception.
    """
    try:
        return _compile_rule_set(source, limits=limits, verify=verify)
    except Exception as exc:  # the documented promise: diagnostics, never a traceback
        shown = source if isinstance(source, str) else type(source).__name__
        return None, [
            Diagnostic(
                SourceLocation(str(shown)[:200]),
                Severity.ERROR,
                "E000",
                f"internal error while loading ({type(exc).__name__}); please report it",
            )
        ]


def _compile_rule_set(
    source: Source | None, *, limits: LoadLimits | None, verify: bool | None
) -> tuple[KnowledgeBase | None, list[Diagnostic]]:
    limits = limits or LoadLimits()
    if source is not None and not isinstance(source, (str, os.PathLike)):
        return None, [
            Diagnostic(
                SourceLocation("?"),
                Severity.ERROR,
                "E001",
                f"a rule set is named by a path, not {type(source).__name__}",
            )
        ]
    root = Path(source) if source is not None else bundled(f"rules/{DEFAULT_NAME}")
    layers, diagnostics = discover(root, limits)
    if not layers:
        return None, sorted(diagnostics, key=sort_key)
    if not any(layer.files for layer in layers) and not diagnostics:
        diagnostics.append(
            Diagnostic(
                SourceLocation(display_path(root)),
                Severity.ERROR,
                "E205",
                "the rule set has no knowledge files",
                hint="add YAML files, or point at the right folder",
            )
        )
    texts = [
        [read for p in layer.files if (read := _read(p, limits, diagnostics)) is not None]
        for layer in layers
    ]
    key = rule_set_digest(t for layer_texts in texts for t in layer_texts)
    full = verify is not False and not (verify is None and is_verified(key))
    ctx = CompileContext(verify=full, roots=tuple(layer.root for layer in layers))
    per_layer: list[list[Document]] = []
    for layer, layer_texts in zip(layers, texts, strict=True):
        docs = [
            d
            for display, text in layer_texts
            if (d := _document(display, text, limits, diagnostics, verify=full)) is not None
        ]
        if layer.manifest is not None:
            ctx.attach(layer.manifest)
        for doc in docs:
            ctx.attach(doc)
        per_layer.append(docs)
    for phase in sorted({kind.phase for kind in KINDS.values()}):
        for index, docs in enumerate(per_layer):
            ctx.layer = index
            for doc in docs:
                kind = KINDS[doc.kind]
                if kind.phase == phase:
                    _guarded(ctx, doc.file, kind.compile, doc, ctx)
        ctx.layer = len(per_layer) - 1
        for kind in KINDS.values():
            if kind.phase == phase and kind.link is not None:
                _guarded(ctx, display_path(root), kind.link, ctx)
    diagnostics.extend(ctx.diagnostics)
    diagnostics.sort(key=sort_key)
    if any(d.is_error for d in diagnostics) or ctx.concepts is None:
        return None, diagnostics
    if full:
        mark_verified(key)
    sections: dict[str, Any] = {
        name: MappingProxyType({key: d.value for key, d in sorted(entries.items())})
        for name, entries in sorted(ctx.sections.items())
        if name != CONCEPTS
    }
    kb = KnowledgeBase(
        name=layers[-1].name,
        concepts=ctx.concepts,
        sections=MappingProxyType(sections),
        files=tuple(display_path(p) for layer in layers for p in layer.files),
    )
    return kb, diagnostics


def _guarded(ctx: CompileContext, file: str, step: Callable[..., None], *args: Any) -> None:
    """Run a compile step; a bug in it becomes a diagnostic instead of a traceback."""
    try:
        step(*args)
    except Exception as exc:  # an internal error must not hide the user's other diagnostics
        ctx.error(
            "E000",
            f"internal error while compiling ({type(exc).__name__}: {exc}); please report it",
            SourceLocation(file),
        )


def load(source: Source | None = None, *, limits: LoadLimits | None = None) -> KnowledgeBase:
    """Compile a rule set; raises :class:`RuleSetError` listing every problem."""
    kb, diagnostics = compile_rule_set(source, limits=limits, verify=None)
    if kb is None:
        raise RuleSetError(diagnostics)
    return kb


def load_default() -> KnowledgeBase:
    """The bundled default rule set."""
    return load(None)


def check(*sources: Source, limits: LoadLimits | None = None) -> list[Diagnostic]:
    """Every diagnostic of the given rule sets (the bundled default when none is given)."""
    found: list[Diagnostic] = []
    targets: Iterable[Source | None] = sources or (None,)
    for source in targets:
        found.extend(compile_rule_set(source, limits=limits)[1])
    return found
