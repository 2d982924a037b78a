"""Source locations and diagnostics: what the checker reports, rendered like a compiler."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Diagnostic", "Severity", "SourceLocation", "sort_key"]

_WIDTH = 100


class Severity(enum.Enum):
    """How bad a problem is."""

    ERROR = "error"
    """The rule set cannot be used; loading raises ``RuleSetError``."""
    WARNING = "warning"
    """The rule set works but probably not as the author meant; ``--strict`` fails on it."""


@dataclass(frozen=True, order=True)
class SourceLocation:
    """A position in a file: 1-based line and column (column counts characters)."""

    file: str
    line: int = 1
    column: int = 1

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


@dataclass(frozen=True)
class Diagnostic:
    """One problem: where, how bad, a stable code, a message and an optional hint."""

    location: SourceLocation
    severity: Severity
    code: str
    message: str
    hint: str | None = None
    source_line: str | None = field(default=None, compare=False)

    @property
    def is_error(self) -> bool:
        """True for an error, False for a warning."""
        return self.severity is Severity.ERROR

    def format(self, *, with_source: bool = False) -> str:
        """``FILE:LINE:COL: error[CODE]: message``, optionally with the source line and a caret."""
        text = f"{self.location}: {self.severity.value}[{self.code}]: {self.message}"
        if with_source and self.source_line is not None:
            line = self.source_line.rstrip("\r\n").expandtabs(1)
            caret_at = max(0, min(self.location.column - 1, len(line)))
            if len(line) > _WIDTH:  # show a window around the caret of a very long line
                start = max(0, min(caret_at - _WIDTH // 2, len(line) - _WIDTH))
                line = line[start : start + _WIDTH]
                caret_at -= start
            text += f"\n    {line}\n    {' ' * caret_at}^"
        if self.hint:
            text += f"\n    hint: {self.hint}"
        return text

    def __str__(self) -> str:
        return self.format()

    def to_json(self) -> dict[str, Any]:
        """The JSON shape the CLI prints for ``--format json``."""
        return {
            "file": self.location.file,
            "line": self.location.line,
            "column": self.location.column,
            "severity": self.severity.value,
            "code": self.code,
            "message": self.message,
            "hint": self.hint,
        }


def sort_key(diagnostic: Diagnostic) -> tuple[str, int, int, str]:
    """Order diagnostics by file, line, column and code."""
    loc = diagnostic.location
    return (loc.file, loc.line, loc.column, diagnostic.code)
