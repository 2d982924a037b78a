"""Text from users and files made safe to show: on a terminal, in Markdown/HTML, in a CSV cell.

A rule set, a log or an utterance may hold any character. Printed raw, ESC and OSC sequences
(``\\x1b]0;...``) drive the terminal, a lone surrogate (from a non-UTF-8 file name) makes the
write fail, a ``|`` adds a Markdown table column, ``<img onerror=...>`` runs in an HTML view,
and a CSV cell starting with ``=`` runs as a spreadsheet formula. Each function here neutralises
one of those; the CLI writes every byte of its output through :class:`SafeStream`.
"""

from __future__ import annotations

import html
import re
from typing import IO, Any

__all__ = ["SafeStream", "csv_cell", "html_text", "markdown", "visible"]

_BIDI = (*range(0x202A, 0x202F), *range(0x2066, 0x206A), 0x200E, 0x200F, 0x061C)
_UNSAFE = (
    *(c for c in range(0x20) if c not in (0x09, 0x0A)),  # C0 controls, ESC among them
    0x7F,  # DEL
    *range(0x80, 0xA0),  # C1 controls (0x9b is a one-byte CSI)
    0x2028,  # line and paragraph separators
    0x2029,
    *_BIDI,  # bidirectional overrides reorder what the reader sees
    *range(0xD800, 0xE000),  # lone surrogates: not encodable, so a write would fail
)
_VISIBLE = {c: f"\\u{c:04x}" for c in _UNSAFE}
"""Each unsafe character as ``\\uXXXX``: readable on a terminal and a valid JSON escape, so a
JSON document written through :class:`SafeStream` stays valid JSON with the same meaning."""


def visible(text: str, *, newlines: bool = True) -> str:
    """``text`` with control, escape, bidi and surrogate characters shown as ``\\uXXXX``.

    Tabs stay; newlines stay unless ``newlines`` is False (a one-line field).
    """
    shown = text.translate(_VISIBLE)
    return shown if newlines else shown.replace("\n", "\\u000a").replace("\t", "\\u0009")


_MARKDOWN = re.compile(r"([\\`*_{}\[\]<>()#+!|~&])")


def markdown(text: str) -> str:
    """``text`` as literal Markdown inline text: one line, every markup character escaped (so a
    ``|`` cannot add a table column and ``<img ...>`` is text, not HTML)."""
    return _MARKDOWN.sub(r"\\\1", visible(text, newlines=False))


def html_text(text: str) -> str:
    """``text`` for an HTML page: ``<``, ``>``, ``&`` and quotes as entities, controls visible."""
    return html.escape(visible(text), quote=True)


_FORMULA = ("=", "+", "-", "@", "\t", "\r", "\n")
_NUMBER = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


def csv_cell(value: Any) -> Any:
    """A CSV cell a spreadsheet will not execute: a text starting with ``=``, ``+``, ``-``,
    ``@`` (or a tab, CR, LF) gets a leading ``'``, unless it is a plain number (``-1.5``) or
    a lone ``-``.
    Anything that is not a string is returned unchanged."""
    if (
        isinstance(value, str)
        and value.startswith(_FORMULA)
        and value not in ("-", "+")  # the placeholder of a missing value is not a formula
        and not _NUMBER.match(value)
    ):
        return "'" + value
    return value


class SafeStream:
    """A text stream wrapper whose ``write`` passes text through :func:`visible` first.

    Everything else (``flush``, ``isatty``, ``fileno``, ``buffer``...) is the wrapped stream's.
    """

    def __init__(self, stream: IO[str]) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        """Write ``text`` with its unsafe characters made visible."""
        self._stream.write(visible(text))
        return len(text)

    def writelines(self, lines: Any) -> None:
        """Write each line through :meth:`write`."""
        for line in lines:
            self.write(line)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)
