"""Shared plumbing of the experiments layer: CSV reading with line numbers, skipped rows, scipy."""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any, TextIO

from empathy_rules.errors import InputError, MissingExtraError

__all__ = [
    "MissingExtraError",
    "Problems",
    "SkippedRow",
    "Source",
    "display_name",
    "finite_or_none",
    "natural_key",
    "open_text",
    "read_csv",
    "scipy_stats",
]

Source = str | os.PathLike[str] | TextIO
"""A file to read: a path, or an open text stream (its ``name`` is used in messages)."""


@dataclass(frozen=True)
class SkippedRow:
    """A row left out of a measurement because it was bad, and why."""

    file: str
    line: int | None
    reason: str

    def __str__(self) -> str:
        return (
            f"{self.file}:{self.line}: {self.reason}"
            if self.line
            else f"{self.file}: {self.reason}"
        )

    def to_dict(self) -> dict[str, Any]:
        """A JSON-compatible form."""
        return {"file": self.file, "line": self.line, "reason": self.reason}


class Problems:
    """Bad rows found while reading: raise on the first, or collect them when skipping."""

    def __init__(self, *, skip_bad: bool) -> None:
        self.skip_bad = skip_bad
        self.skipped: list[SkippedRow] = []

    def bad(self, file: str, line: int | None, reason: str) -> None:
        """Report one bad row: raises :class:`InputError` unless bad rows are skipped."""
        row = SkippedRow(file, line, reason)
        if not self.skip_bad:
            raise InputError(f"{row} (pass skip_bad=True to leave such rows out)")
        self.skipped.append(row)


def display_name(source: Source) -> str:
    """The name of a source for messages."""
    if isinstance(source, str | os.PathLike):
        return os.fspath(source)
    return str(getattr(source, "name", "<stream>"))


def open_text(source: Source) -> tuple[str, str]:
    """The display name and the whole text of a source; unreadable files are InputErrors."""
    name = display_name(source)
    if not isinstance(source, str | os.PathLike):
        return name, source.read()
    path = Path(source)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{name}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{name}: is a folder, not a file") from None
    except OSError as exc:
        raise InputError(f"{name}: cannot be read ({exc.strerror})") from None
    try:
        return name, data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{name}: is not UTF-8 text (byte {exc.start})") from None


def read_csv(
    source: Source, required: Sequence[str], optional: Sequence[str] = ()
) -> tuple[str, Iterator[tuple[int, dict[str, str]]]]:
    """Open a CSV file with a header; yields ``(line, row)`` with lower-case column names.

    A missing required column raises :class:`InputError` at once; a row with the wrong number
    of fields is yielded with the key ``"\\0"`` holding the reason, for the caller to report.
    """
    name, text = open_text(source)
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        header = next(reader)
    except StopIteration:
        raise InputError(f"{name}: is empty (expected a header line)") from None
    except csv.Error as exc:
        raise InputError(f"{name}:1: not CSV ({exc})") from None
    columns = [h.strip().lower() for h in header]
    missing = [c for c in required if c not in columns]
    if missing:
        raise InputError(
            f"{name}:1: the header lacks column{'s' if len(missing) > 1 else ''} "
            f"{', '.join(missing)} (it has {', '.join(columns) or 'none'})"
        )
    known = set(required) | set(optional)
    unknown = [c for c in columns if c and c not in known]
    if unknown:
        raise InputError(
            f"{name}:1: unknown column{'s' if len(unknown) > 1 else ''} {', '.join(unknown)} "
            f"(known: {', '.join([*required, *optional])})"
        )

    def rows() -> Iterator[tuple[int, dict[str, str]]]:
        line = 1
        while True:
            try:
                fields = next(reader)
            except StopIteration:
                return
            except csv.Error as exc:
                raise InputError(f"{name}:{reader.line_num}: not CSV ({exc})") from None
            line = reader.line_num
            if not fields or all(not f.strip() for f in fields):
                continue
            if len(fields) != len(columns):
                yield line, {"\0": f"has {len(fields)} fields, the header {len(columns)}"}
                continue
            yield line, {c: f.strip() for c, f in zip(columns, fields, strict=True)}

    return name, rows()


def scipy_stats() -> ModuleType:
    """``scipy.stats``, or :class:`MissingExtraError` naming the ``analysis`` extra."""
    try:
        from scipy import stats  # noqa: PLC0415 - optional dependency
    except ImportError:  # pragma: no cover - depends on the environment
        raise MissingExtraError("statistics", "scipy", "analysis") from None
    module: ModuleType = stats
    return module


def finite_or_none(value: Any) -> float | None:
    """A finite float, or None for NaN, infinity and missing values."""
    if value is None:
        return None
    number = float(value)
    return number if math.isfinite(number) else None


def natural_key(text: str) -> tuple[Any, ...]:
    """Sort key putting ``TC2`` before ``TC10`` and ``s9`` before ``s10``."""
    parts: list[Any] = []
    digits = ""
    letters = ""
    for ch in text:
        if ch.isdigit():
            if letters:
                parts.append((1, letters))
                letters = ""
            digits += ch
        else:
            if digits:
                parts.append((0, int(digits)))
                digits = ""
            letters += ch
    if digits:
        parts.append((0, int(digits)))
    if letters:
        parts.append((1, letters))
    return tuple(parts)


@dataclass(frozen=True)
class Trial:
    """One trial's score: participant, feedback condition (between), behaviour (within)."""

    participant: str
    feedback: str
    behaviour: str
    trial: int
    score: float
