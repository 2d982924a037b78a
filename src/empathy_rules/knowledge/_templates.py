"""Safe reply templates: ``"You touch my {touched}, ..."`` with named placeholders only.

A template is parsed once, at compile time, into literal text and placeholder names. Filling
it substitutes plain strings; there is no attribute access, indexing or format spec, so a
value (which may come from a user) can never reach code — ``str.format`` is never used.
``{{`` and ``}}`` stand for literal braces.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

__all__ = ["PLACEHOLDERS", "Template", "TemplateSyntaxError"]

PLACEHOLDERS: Mapping[str, str] = {
    "touched": "the position the person touched (MIS-TOUCHED and TOUCHED cells)",
    "requested": "the position the robot asked to be touched (touch requests)",
}
"""Placeholders a reply may use, and what fills them."""

_TOKEN = re.compile(r"\{\{|\}\}|\{([^{}]*)\}|\{|\}")
_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


class TemplateSyntaxError(ValueError):
    """A template is malformed; ``column`` is the 1-based offset inside the template."""

    def __init__(self, message: str, column: int) -> None:
        super().__init__(message)
        self.column = column


@dataclass(frozen=True)
class Template:
    """A parsed template: alternating literal parts and placeholder names."""

    source: str
    parts: tuple[str, ...]
    names: tuple[str, ...]

    @classmethod
    def parse(cls, source: str) -> Template:
        """Parse ``source``; raises :class:`TemplateSyntaxError` for stray braces or bad names."""
        parts: list[str] = []
        names: list[str] = []
        literal: list[str] = []
        position = 0
        for match in _TOKEN.finditer(source):
            literal.append(source[position : match.start()])
            token = match.group(0)
            if token == "{{":
                literal.append("{")
            elif token == "}}":
                literal.append("}")
            elif match.group(1) is not None:
                name = match.group(1).strip()
                if not _NAME.match(name):
                    raise TemplateSyntaxError(
                        f"`{{{match.group(1)}}}` is not a placeholder name", match.start() + 1
                    )
                parts.append("".join(literal))
                literal = []
                names.append(name)
            else:
                raise TemplateSyntaxError(
                    f"unmatched `{token}` (write `{token * 2}` for a literal brace)",
                    match.start() + 1,
                )
            position = match.end()
        literal.append(source[position:])
        parts.append("".join(literal))
        return cls(source, tuple(parts), tuple(names))

    def render(self, values: Mapping[str, str]) -> str:
        """The text with each placeholder replaced by ``values[name]`` (verbatim, never parsed)."""
        out = [self.parts[0]]
        for name, literal in zip(self.names, self.parts[1:], strict=True):
            out.append(values[name])
            out.append(literal)
        return "".join(out)

    @property
    def placeholders(self) -> frozenset[str]:
        """The placeholder names this template needs."""
        return frozenset(self.names)
