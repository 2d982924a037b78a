"""Reading untrusted text: strict JSON lines and input lines capped as they are read.

``json.loads`` alone turns ``NaN``/``Infinity``/``1e999`` into non-finite floats, parses a
5,000-digit integer slowly then fails with ValueError past 4,300 digits, keeps the last of two
duplicate keys silently, and recurses until RecursionError on ``[[[[...``. :func:`strict_json`
refuses each of those with a :class:`JsonPolicyError` (a ValueError) that names the problem.
``readline()`` without a limit reads a 300 MB line whole before anyone can refuse it;
:func:`read_capped_line` stops at the cap and discards the rest of the line in small pieces.
"""

from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path
from typing import IO, Any, AnyStr

from empathy_rules.errors import InputError

__all__ = [
    "MAX_JSON_DEPTH",
    "MAX_JSON_INTEGER",
    "JsonPolicyError",
    "LineTooLong",
    "read_capped_line",
    "regular_file",
    "repaired_text",
    "strict_json",
    "unicode_text",
]

MAX_JSON_DEPTH = 64
"""Deepest nesting of arrays and objects in one JSON record."""
MAX_JSON_INTEGER = 2**53 - 1
"""Largest integer magnitude in a JSON record (what every JSON reader holds exactly)."""
_MAX_DIGITS = len(str(MAX_JSON_INTEGER))


class JsonPolicyError(ValueError):
    """A JSON record that parses but breaks the policy, or does not parse (``msg`` says why)."""

    def __init__(self, msg: str, *, syntax: bool = False) -> None:
        super().__init__(msg)
        self.msg = msg
        self.syntax = syntax
        """True when the text is not JSON at all (a torn last line, a typo)."""


def _refuse_constant(token: str) -> Any:
    raise JsonPolicyError(f"`{token}` is not a finite number")


def _integer(text: str) -> int:
    if len(text.lstrip("-")) > _MAX_DIGITS or abs(value := int(text)) > MAX_JSON_INTEGER:
        shown = text if len(text) <= 24 else f"{text[:24]}... ({len(text):,} digits)"
        raise JsonPolicyError(f"integer {shown} is out of range (beyond ±(2**53 - 1))")
    return value


def _float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        shown = text if len(text) <= 24 else f"{text[:24]}... ({len(text):,} characters)"
        raise JsonPolicyError(f"number {shown} is not finite (it overflows a float)")
    return value


def _unique(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    found: dict[str, Any] = {}
    for key, value in pairs:
        if key in found:
            raise JsonPolicyError(f"duplicate key {json.dumps(key)[:80]} in one record")
        found[key] = value
    return found


def _depth(text: str) -> int:
    """The deepest bracket nesting of ``text`` outside strings."""
    depth = deepest = 0
    in_string = escaped = False
    for char in text:
        if in_string:
            if escaped:
                escaped = False
            elif char == "\\":
                escaped = True
            elif char == '"':
                in_string = False
        elif char == '"':
            in_string = True
        elif char in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif char in "]}":
            depth -= 1
    return deepest


def strict_json(text: str) -> Any:
    """Parse one JSON value; raises :class:`JsonPolicyError` for text that is not JSON, a
    non-finite number, an integer beyond ±(2**53 - 1), a duplicate key, or nesting deeper than
    :data:`MAX_JSON_DEPTH`."""
    if text.count("[") + text.count("{") > MAX_JSON_DEPTH and _depth(text) > MAX_JSON_DEPTH:
        raise JsonPolicyError(f"nested deeper than {MAX_JSON_DEPTH} levels")
    try:
        return json.loads(
            text,
            parse_constant=_refuse_constant,
            parse_int=_integer,
            parse_float=_float,
            object_pairs_hook=_unique,
        )
    except json.JSONDecodeError as exc:
        raise JsonPolicyError(f"{exc.msg} at column {exc.colno}", syntax=True) from None
    except RecursionError:  # pragma: no cover - the depth pre-check refuses these first
        raise JsonPolicyError(f"nested deeper than {MAX_JSON_DEPTH} levels") from None


class LineTooLong(ValueError):
    """An input line longer than the cap; the rest of it was read and discarded."""


def read_capped_line(stream: IO[AnyStr], cap: int) -> AnyStr:
    """One line of ``stream`` (text or bytes, with its newline; empty at the end), reading at
    most ``cap`` characters of it into memory. A longer line is consumed in pieces and
    discarded, then :class:`LineTooLong` is raised, so the next call starts at the next line."""
    line = stream.readline(cap + 1)
    newline: Any = "\n" if isinstance(line, str) else b"\n"
    if len(line) <= cap or line.endswith(newline):
        return line
    while True:  # drain the rest of the over-long line without holding it
        rest = stream.readline(64 * 1024)
        if not rest or rest.endswith(newline):
            break
    raise LineTooLong(f"an input line is longer than {cap:,} characters; it was skipped")


def regular_file(path: str | os.PathLike[str], *, max_bytes: int | None = None) -> int:
    """The size of ``path``, a regular file; InputError for a missing file, a folder, a device
    (``/dev/zero`` never ends), a FIFO, or a file larger than ``max_bytes``."""
    name = os.fspath(path)
    try:
        status = Path(path).stat()
    except FileNotFoundError:
        raise InputError(f"{name}: no such file") from None
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or type(exc).__name__
        raise InputError(f"{name}: cannot be read ({reason})") from None
    if stat.S_ISDIR(status.st_mode):
        raise InputError(f"{name}: is a folder, not a file")
    if not stat.S_ISREG(status.st_mode):
        what = "a FIFO" if stat.S_ISFIFO(status.st_mode) else "a device or special file"
        raise InputError(f"{name}: is {what}, not a regular file")
    if max_bytes is not None and status.st_size > max_bytes:
        raise InputError(f"{name}: is {status.st_size:,} bytes; the limit is {max_bytes:,}")
    return status.st_size


def repaired_text(text: str) -> str:
    """``text`` with undecodable input bytes (lone surrogates from ``surrogateescape``, or any
    other lone surrogate) replaced by U+FFFD, so it can be written as UTF-8."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        raw = text.encode("utf-8", "surrogateescape" if _escaped_only(text) else "replace")
        return raw.decode("utf-8", "replace")
    return text


def _escaped_only(text: str) -> bool:
    return all(not 0xD800 <= ord(c) < 0xDC80 and not 0xDD00 <= ord(c) < 0xE000 for c in text)


def unicode_text(text: str, what: str) -> str:
    """``text`` unchanged when it is valid Unicode; InputError naming ``what`` when it holds a
    lone surrogate (it cannot be written to a log or a terminal as UTF-8)."""
    if text.isascii():
        return text
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise InputError(
            f"{what} holds a lone surrogate (U+{ord(text[exc.start]):04X} at index {exc.start}): "
            "it is not valid Unicode text; decode the input with errors='replace'"
        ) from None
    return text
