"""Load → validate → compile: from a rule set on disk to a :class:`CompiledRuleSet`.

The kinds are passed in (a :class:`KindRegistry`); this layer knows none of the engines'.
With :attr:`Checks.ALL` every kind compiles at once with every check. With
:attr:`Checks.UNLESS_VERIFIED`, files that passed every check before, unchanged (see
``_cache``), skip the expensive checks, and a kind known only by reference (a
:class:`KindRef`) compiles when one of its sections is first read: its diagnostics were all
seen when the files were checked, so nothing is lost, and a program that never reads, say,
the emotion sections never imports the emotion engine.
"""

from __future__ import annotations

import enum
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation, sort_key
from empathy_rules.errors import RuleSetError
from empathy_rules.knowledge._cache import (
    is_verified,
    mark_verified,
    read_compiled,
    rule_set_digest,
    write_compiled,
)
from empathy_rules.knowledge._concepts import SECTION as CONCEPTS
from empathy_rules.knowledge._context import CompileContext
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._header import to_document
from empathy_rules.knowledge._kb import CompiledRuleSet, SectionTable
from empathy_rules.knowledge._kinds import Kind, KindRegistry
from empathy_rules.knowledge._merge import EntryMerger
from empathy_rules.knowledge._ruleset import DEFAULT_NAME, Layer, discover, display_path
from empathy_rules.knowledge._yaml import LoadLimits, parse_yaml, read_text
from empathy_rules.knowledge.resources import bundled

__all__ = ["Checks", "compile_rule_set", "load_rule_set"]

Source = str | os.PathLike[str]


class Checks(enum.Enum):
    """How much checking a compile does."""

    ALL = "all"
    """Every check, every time, every kind compiled at once (``check``, the CLI's ``check``)."""
    UNLESS_VERIFIED = "unless-verified"
    """Skip the expensive checks for files that passed them unchanged; compile referenced
    kinds on first use (``load``)."""


def _read(path: Path, limits: LoadLimits, diagnostics: list[Diagnostic]) -> tuple[str, str] | None:
    display = display_path(path)
    text, problems = read_text(path, display, limits)
    diagnostics.extend(problems)
    return None if text is None else (display, text)


def _document(
    display: str,
    text: str,
    limits: LoadLimits,
    kinds: KindRegistry,
    diagnostics: list[Diagnostic],
    merger: EntryMerger,
    *,
    verify: bool,
) -> Document | None:
    raw, problems = parse_yaml(text, display, limits)
    diagnostics.extend(problems)
    if raw is None:
        return None
    raw = merger.apply(raw, diagnostics)  # `override: merge` entries, before the schema check
    if raw is None:
        return None
    document, problems = to_document(raw, kinds, validate=verify)
    diagnostics.extend(problems)
    return document


@dataclass
class _Run:
    """One compile in progress: the context, the documents per layer, and what is done."""

    ctx: CompileContext
    kinds: KindRegistry
    layers: list[list[Document]]
    root: str
    done: set[str]

    def compile_phased(self, names: list[str]) -> None:
        """Compile the kinds ``names`` together, phase by phase (every check's order)."""
        chosen = {name: self.kinds.kind(name) for name in names}
        for phase in sorted({kind.phase for kind in chosen.values()}):
            for index, docs in enumerate(self.layers):
                self.ctx.layer = index
                for doc in docs:
                    kind = chosen.get(doc.kind)
                    if kind is not None and kind.phase == phase:
                        _guarded(self.ctx, doc.file, kind.compile, doc, self.ctx)
            self.ctx.layer = len(self.layers) - 1
            for kind in chosen.values():
                if kind.phase == phase and kind.link is not None:
                    _guarded(self.ctx, self.root, kind.link, self.ctx)
        self.done.update(names)

    def compile_deferred(self, name: str) -> None:
        """Compile a deferred kind together with every kind it needs that is not done yet."""
        self.compile_phased([n for n in self.kinds if n in _closure(self.kinds, [name], self.done)])

    def sections(self) -> dict[str, Mapping[str, Any]]:
        """The sections compiled so far, entries sorted by name."""
        return {
            name: {key: d.value for key, d in sorted(entries.items())}
            for name, entries in sorted(self.ctx.sections.items())
            if name != CONCEPTS
        }

    def deferred(self, owners: Mapping[str, str]) -> Callable[[str], Mapping[str, Any]]:
        """Compiles the kind owning a section on first read; raises if that finds errors."""

        def compile_section(section: str) -> Mapping[str, Mapping[str, Any]]:
            owner = owners.get(section)
            if owner is not None and owner not in self.done:
                self.compile_deferred(owner)
            errors = [d for d in self.ctx.diagnostics if d.is_error]
            if errors:
                raise RuleSetError(sorted(errors, key=sort_key))
            return self.sections()

        return compile_section


def _closure(kinds: KindRegistry, names: list[str], done: set[str]) -> set[str]:
    """``names`` and every kind they need, transitively, that is not in ``done``."""
    found: set[str] = set()
    pending = [n for n in names if n in kinds]
    while pending:
        name = pending.pop()
        if name in found or name in done:
            continue
        found.add(name)
        pending.extend(n for n in kinds[name].needs if n in kinds)
    return found


def _eager(kinds: KindRegistry, full: bool) -> list[str]:
    """The kinds to compile now: all with every check, else the imported ones and their needs."""
    if full:
        return list(kinds)
    imported = [name for name, declared in kinds.items() if isinstance(declared, Kind)]
    chosen = _closure(kinds, imported, set())
    return [name for name in kinds if name in chosen]


def _no_files(root: Path) -> Diagnostic:
    return Diagnostic(
        SourceLocation(display_path(root)),
        Severity.ERROR,
        "E205",
        "the rule set has no knowledge files",
        hint="add YAML files, or point at the right folder",
    )


def _texts(
    layers: list[Layer], limits: LoadLimits, kinds: KindRegistry, diagnostics: list[Diagnostic]
) -> tuple[str, list[list[tuple[str, str]]]]:
    """Read every file: the rule set's digest and each layer's (display path, text) pairs."""
    texts = [
        [read for p in layer.files if (read := _read(p, limits, diagnostics)) is not None]
        for layer in layers
    ]
    key = rule_set_digest((t for layer_texts in texts for t in layer_texts), kinds.fingerprint())
    return key, texts


def _documents(
    texts: list[list[tuple[str, str]]],
    limits: LoadLimits,
    kinds: KindRegistry,
    diagnostics: list[Diagnostic],
    *,
    verify: bool,
) -> list[list[Document]]:
    """Parse every file (with every check when ``verify``); ``override: merge`` entries of a
    layer apply to the layers below it."""
    merger = EntryMerger()
    documents: list[list[Document]] = []
    for layer_texts in texts:
        documents.append(
            [
                d
                for display, text in layer_texts
                if (
                    d := _document(display, text, limits, kinds, diagnostics, merger, verify=verify)
                )
                is not None
            ]
        )
        merger.next_layer()
    return documents


@dataclass(frozen=True)
class _Kept:
    """A verified load's work, kept under its digest (``_cache.write_compiled``): what parsing
    reported, the documents, and the context after the eager kinds compiled."""

    diagnostics: list[Diagnostic]
    documents: list[list[Document]]
    ctx: CompileContext
    done: frozenset[str]

    def trimmed(self) -> _Kept:
        """Without the documents of the kinds already compiled: nothing reads them again
        (they served only those kinds' own compile and diagnostics), and at 10,000
        questions they were most of what a load read back."""
        documents = [[d for d in docs if d.kind not in self.done] for docs in self.documents]
        attached = {f: d for f, d in self.ctx._documents.items() if d.kind not in self.done}
        return _Kept(self.diagnostics, documents, replace(self.ctx, _documents=attached), self.done)


def _compiled_run(
    texts: list[list[tuple[str, str]]],
    layers: list[Layer],
    kinds: KindRegistry,
    limits: LoadLimits,
    diagnostics: list[Diagnostic],
    *,
    root: str,
    full: bool,
) -> tuple[_Run, _Kept]:
    """Parse the files and compile the eager kinds (every kind when ``full``)."""
    parsed_from = len(diagnostics)
    per_layer = _documents(texts, limits, kinds, diagnostics, verify=full)
    context = CompileContext(verify=full, roots=tuple(layer.root for layer in layers))
    run = _Run(context, kinds, per_layer, root, set())
    for layer in layers:
        if layer.manifest is not None:
            run.ctx.attach(layer.manifest)
    for doc in (d for docs in per_layer for d in docs):
        run.ctx.attach(doc)
    run.compile_phased(_eager(kinds, full))
    kept = _Kept(diagnostics[parsed_from:], per_layer, run.ctx, frozenset(run.done))
    return run, kept


def _kept_run(
    key: str, layers: list[Layer], kinds: KindRegistry, root: str
) -> tuple[_Run, _Kept] | None:
    """The run a previous verified load of these exact files kept, if it is there and ours."""
    kept = read_compiled(key)
    if not isinstance(kept, _Kept):
        return None
    kept.ctx.roots = tuple(layer.root for layer in layers)  # where the files are now
    run = _Run(kept.ctx, kinds, kept.documents, root, set(kept.done))
    return run, kept


def compile_rule_set(
    source: Source | None,
    kinds: KindRegistry,
    *,
    limits: LoadLimits | None = None,
    checks: Checks = Checks.ALL,
) -> tuple[CompiledRuleSet | None, list[Diagnostic]]:
    """Compile the rule set at ``source`` (None: the bundled one); never raises for bad input.

    Returns the compiled rule set (None when there are errors) and every diagnostic, sorted.
    Anything that still goes wrong (a source that is not a path, a bug, memory running out)
    is an E000 diagnostic, never an exception.
    """
    try:
        return _compile_rule_set(source, kinds, limits=limits, checks=checks)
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
    source: Source | None, kinds: KindRegistry, *, limits: LoadLimits | None, checks: Checks
) -> tuple[CompiledRuleSet | None, list[Diagnostic]]:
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
    layers, diagnostics = discover(root, limits, kinds)
    if not layers:
        return None, sorted(diagnostics, key=sort_key)
    if not any(layer.files for layer in layers) and not diagnostics:
        diagnostics.append(_no_files(root))
    key, texts = _texts(layers, limits, kinds, diagnostics)
    full = checks is Checks.ALL or not is_verified(key)
    shown = display_path(root)
    found = None if full else _kept_run(key, layers, kinds, shown)
    if found is None:
        run, kept = _compiled_run(texts, layers, kinds, limits, diagnostics, root=shown, full=full)
        if not full and not any(d.is_error for d in (*diagnostics, *run.ctx.diagnostics)):
            write_compiled(key, kept.trimmed())  # before a deferred kind adds to it
    else:
        run, kept = found
        diagnostics.extend(kept.diagnostics)
    diagnostics.extend(fold_cascade(diagnostics, run.ctx.diagnostics))
    diagnostics.sort(key=sort_key)
    if any(d.is_error for d in diagnostics) or run.ctx.concepts is None:
        return None, diagnostics
    if full:
        mark_verified(key)
    owners = {s: k for s, k in kinds.section_owners().items() if k not in run.done}
    table = SectionTable(
        run.sections(),
        known=frozenset(kinds.section_owners()) - {CONCEPTS},
        deferred=run.deferred(owners) if owners else None,
    )
    compiled = CompiledRuleSet(
        name=layers[-1].name,
        concepts=run.ctx.concepts,
        sections=table,
        files=tuple(display_path(p) for layer in layers for p in layer.files),
    )
    return compiled, diagnostics


REFERENCE_CODES = frozenset({"E301", "E403", "E603", "E604", "E709", "E710", "E803"})
"""Errors naming something another file should define: a dropped file may be the cause."""


def fold_cascade(early: list[Diagnostic], later: list[Diagnostic]) -> list[Diagnostic]:
    """One mistake, one diagnostic: when a file did not load or validate (``early`` errors),
    the unknown-name errors of other files (``later``) are folded into one W230 note."""
    dropped = sorted({d.location.file for d in early if d.is_error})
    folded = [d for d in later if d.code in REFERENCE_CODES and d.location.file not in dropped]
    if not dropped or not folded:
        return later
    first = min(folded, key=sort_key)
    names = ", ".join(f"`{f}`" for f in dropped)
    count = len(folded)
    note = Diagnostic(
        first.location,
        Severity.WARNING,
        "W230",
        f"{count} unknown-name error{'s' * (count != 1)} (the first: {first.message}) may "
        f"follow from the errors in {names} (what holds an error there did not load); "
        "not listed",
        hint="fix those errors and check again",
        source_line=first.source_line,
    )
    gone = {id(d) for d in folded}
    return [d for d in later if id(d) not in gone] + [note]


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


def load_rule_set(
    source: Source | None, kinds: KindRegistry, *, limits: LoadLimits | None = None
) -> CompiledRuleSet:
    """Compile a rule set, checks skipped where they passed before; raises RuleSetError."""
    compiled, diagnostics = compile_rule_set(
        source, kinds, limits=limits, checks=Checks.UNLESS_VERIFIED
    )
    if compiled is None:
        raise RuleSetError(diagnostics)
    return compiled
