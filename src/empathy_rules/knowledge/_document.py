"""A loaded knowledge document: plain data plus the source position of every node."""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from empathy_rules.diagnostics import SourceLocation

__all__ = ["Document", "Path"]

Path = tuple[str | int, ...]
"""A path into a document's data: mapping keys and sequence indices."""


@dataclass(frozen=True)
class Document:
    """One YAML knowledge file after loading.

    ``data`` is JSON-compatible (dict, list, str, int, float, bool, None). ``values`` and
    ``keys`` map a path to where that value, or that mapping key, starts in the file.
    """

    file: str
    kind: str
    version: int
    data: Mapping[str, Any]
    text: str = field(repr=False, compare=False)
    values: Mapping[Path, tuple[int, int]] = field(repr=False, compare=False)
    keys: Mapping[Path, tuple[int, int]] = field(repr=False, compare=False)

    def loc(self, *path: str | int) -> SourceLocation:
        """Where the value at ``path`` starts (the nearest enclosing node when unknown)."""
        return self._nearest(self.values, path)

    def key_loc(self, *path: str | int) -> SourceLocation:
        """Where the mapping key that ends ``path`` starts (falls back to :meth:`loc`)."""
        where = self.keys.get(tuple(path))
        if where is not None:
            return SourceLocation(self.file, *where)
        return self.loc(*path)

    def line_text(self, line: int) -> str | None:
        """The text of 1-based ``line``, or None past the end."""
        lines = self._lines
        return lines[line - 1] if 0 < line <= len(lines) else None

    @functools.cached_property
    def _lines(self) -> list[str]:
        """The file's lines, split once (diagnostics ask for many)."""
        return self.text.splitlines()

    def _nearest(self, table: Mapping[Path, tuple[int, int]], path: Path) -> SourceLocation:
        probe = tuple(path)
        while probe:
            where = table.get(probe)
            if where is not None:
                return SourceLocation(self.file, *where)
            probe = probe[:-1]
        where = table.get((), (1, 1))
        return SourceLocation(self.file, *where)
