"""Untrusted text: shown safely and read within bounds.

A rule set, a log or an utterance may hold any character, and a line on stdin may be 300 MB
long. The library writes and reads such text with these functions; a program built on it (the
CLI is one) uses the same ones::

    import sys

    from empathy_rules.text import SafeStream, read_capped_line

    out = SafeStream(sys.stdout)  # ESC, OSC, bidi marks and lone surrogates shown as \\uXXXX
    line = read_capped_line(sys.stdin, 10_000)  # LineTooLong past the cap, the line skipped

Showing: :class:`SafeStream` and :func:`visible` for a terminal, :func:`markdown` and
:func:`html_text` for a table cell or a page, :func:`csv_cell` against spreadsheet formulas.
Reading: :func:`read_capped_line` / :class:`LineTooLong`, :func:`strict_json` /
:class:`JsonPolicyError` (no NaN, huge integers, duplicate keys or deep nesting), and
:func:`repaired_text` for undecodable input bytes.
"""

from __future__ import annotations

from empathy_rules._safe_text import SafeStream, csv_cell, html_text, markdown, visible
from empathy_rules._untrusted import (
    JsonPolicyError,
    LineTooLong,
    read_capped_line,
    repaired_text,
    strict_json,
)

__all__ = [
    "JsonPolicyError",
    "LineTooLong",
    "SafeStream",
    "csv_cell",
    "html_text",
    "markdown",
    "read_capped_line",
    "repaired_text",
    "strict_json",
    "visible",
]
