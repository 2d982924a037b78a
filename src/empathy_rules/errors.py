"""The error tree of empathy_rules.

::

    EmpathyRulesError            root of everything this library raises on purpose
    ├── RuleSetError             a knowledge file (YAML, grammar, schema) is wrong;
    │                            carries every Diagnostic found, not just the first
    └── InputError               a runtime input (utterance, touch, feature record,
        │                        log row, argument) is wrong
        ├── UnknownNameError     a name looked up in a knowledge base is not there; the
        │                        message says "did you mean"; also a KeyError, so
        │                        ``in`` and ``.get`` work as on any mapping
        └── MissingExtraError    an optional dependency is not installed; the message
                                 names the extra that brings it; also an ImportError

Author errors and data errors are different classes so that a robot can keep
running after a bad input while a bad rule set fails at load time.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from empathy_rules.diagnostics import Diagnostic

__all__ = [
    "EmpathyRulesError",
    "InputError",
    "MissingExtraError",
    "RuleSetError",
    "UnknownNameError",
]


class EmpathyRulesError(Exception):
    """Root of the errors empathy_rules raises on purpose."""


class RuleSetError(EmpathyRulesError):
    """A rule set could not be loaded or compiled; ``diagnostics`` lists every problem."""

    def __init__(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        errors = [d for d in self.diagnostics if d.is_error]
        first = errors[0] if errors else (self.diagnostics[0] if self.diagnostics else None)
        summary = first.format() if first is not None else "invalid rule set"
        more = len(errors) - 1
        if more > 0:
            summary += f" (and {more} more error{'s' if more > 1 else ''})"
        super().__init__(summary)


class InputError(EmpathyRulesError, ValueError):
    """A runtime input is wrong: the message names what and why; the session stays usable."""


class UnknownNameError(InputError, KeyError):
    """A section, entry or question name that the knowledge base does not define."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class MissingExtraError(InputError, ImportError):
    """An optional dependency is not installed: ``feature`` needs ``requirement`` from ``extra``.

    The message is always ``<feature> needs <requirement>: pip install 'empathy-rules[<extra>]'``.
    """

    def __init__(self, feature: str, requirement: str, extra: str) -> None:
        self.extra = extra
        super().__init__(f"{feature} needs {requirement}: pip install 'empathy-rules[{extra}]'")
