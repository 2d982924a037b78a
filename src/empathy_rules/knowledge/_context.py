"""What a kind's compile function sees: a place to define named entries and report problems."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
from empathy_rules.knowledge._names import did_you_mean  # the compile functions' hint, with ctx

if TYPE_CHECKING:
    from empathy_rules.knowledge._concepts import ConceptHierarchy
    from empathy_rules.knowledge._document import Document

__all__ = ["CompileContext", "Defined", "did_you_mean"]


@dataclass(frozen=True)
class Defined:
    """A named entry and where it was defined; ``layer`` 0 is the innermost base rule set."""

    value: Any
    location: SourceLocation
    layer: int


@dataclass
class CompileContext:
    """Collects entries and diagnostics while a rule set compiles.

    Each kind's compile function calls :meth:`define` for every named entry of a document.
    Entries from a rule set that ``extends`` another live in a higher ``layer``; redefining a
    name is an error unless the later entry says ``override: true`` and comes from a higher
    layer. Phase-0 kinds (the concept hierarchy) compile first, so later kinds can use
    :attr:`concepts`.
    """

    diagnostics: list[Diagnostic] = field(default_factory=list)
    sections: dict[str, dict[str, Defined]] = field(default_factory=dict)
    concepts: ConceptHierarchy | None = None
    layer: int = 0
    verify: bool = True
    """False when the files passed every check before: kinds may skip expensive checks."""
    roots: tuple[Path, ...] = ()
    """The resolved folders of the rule set's layers: files a document names must lie inside."""
    _documents: dict[str, Document] = field(default_factory=dict, repr=False)

    # -- diagnostics -----------------------------------------------------------------------------
    def report(
        self,
        severity: Severity,
        code: str,
        message: str,
        at: SourceLocation,
        hint: str | None = None,
    ) -> None:
        """Record one diagnostic, attaching the source line when the file is known."""
        doc = self._documents.get(at.file)
        source = doc.line_text(at.line) if doc is not None else None
        self.diagnostics.append(Diagnostic(at, severity, code, message, hint, source))

    def error(self, code: str, message: str, at: SourceLocation, hint: str | None = None) -> None:
        """Record an error."""
        self.report(Severity.ERROR, code, message, at, hint)

    def warning(self, code: str, message: str, at: SourceLocation, hint: str | None = None) -> None:
        """Record a warning."""
        self.report(Severity.WARNING, code, message, at, hint)

    @property
    def failed(self) -> bool:
        """True once any error has been recorded."""
        return any(d.is_error for d in self.diagnostics)

    # -- entries ---------------------------------------------------------------------------------
    def attach(self, document: Document) -> None:
        """Remember a document so diagnostics can quote its lines."""
        self._documents[document.file] = document

    def define(
        self,
        section: str,
        name: str,
        value: Any,
        at: SourceLocation,
        *,
        override: bool = False,
        what: str = "entry",
    ) -> bool:
        """Add ``name`` to ``section``; False (and a diagnostic) when it may not be added."""
        table = self.sections.setdefault(section, {})
        previous = table.get(name)
        if previous is None:
            if override:
                self.error(
                    "E304",
                    f"{what} `{name}` says `override: true` but no base rule set defines it",
                    at,
                    hint="remove `override: true`",
                )
                return False
            table[name] = Defined(value, at, self.layer)
            return True
        if override and previous.layer < self.layer:
            table[name] = Defined(value, at, self.layer)
            return True
        if override:
            hint = f"`{name}` is first defined in the same rule set at {previous.location}"
        else:
            hint = (
                "give it another name, or mark it `override: true` in a rule set that "
                "extends the one defining it"
            )
        self.error(
            "E303",
            f"{what} `{name}` is defined again (first defined at {previous.location})",
            at,
            hint=hint,
        )
        return False

    def section(self, section: str) -> Mapping[str, Defined]:
        """The entries defined so far in ``section``."""
        return self.sections.get(section, {})

    def document(self, file: str) -> Document | None:
        """A document attached to this context, by its display path."""
        return self._documents.get(file)
