"""The tables every report prints: aligned text shaped like the paper's, Markdown and CSV.

Kept apart from the reports themselves (:mod:`._report`), which import the log reader and,
through it, the dialogue engine: an ANOVA or a survey prints its tables with this module alone.
"""

from __future__ import annotations

import csv
import enum
import io
import math
from collections.abc import Sequence

from empathy_rules._safe_text import csv_cell, markdown
from empathy_rules.experiments._common import SkippedRow

__all__ = ["ReportFormat", "note_line", "paper_rounding"]


class ReportFormat(enum.Enum):
    """Output formats of a report."""

    TEXT = "text"
    """Aligned plain-text tables, shaped like the paper's."""
    MARKDOWN = "markdown"
    """GitHub-flavoured Markdown tables; significant values in bold."""
    CSV = "csv"
    """One CSV table, one row per value."""
    JSON = "json"
    """The report's ``to_dict()`` as JSON, for scripts."""


def paper_rounding(value: float | None, digits: int = 2) -> str:
    """``value`` to ``digits`` significant figures the way the paper prints it (0.87, 98, 55.5)."""
    if value is None or not math.isfinite(value):
        return "-"
    return f"{value:.{digits}g}"


def _num(value: float | None, places: int | None = None) -> str:
    if value is None or not math.isfinite(value):
        return "-"
    return repr(value) if places is None else f"{value:.{places}f}"


def _p(value: float | None) -> str:
    return "-" if value is None else f"{value:.3g}"


def _table(headers: Sequence[str], rows: Sequence[Sequence[str]], fmt: ReportFormat) -> str:
    if fmt is ReportFormat.CSV:  # cells a spreadsheet would run as formulas are quoted
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow([csv_cell(h) for h in headers])
        writer.writerows([csv_cell(c) for c in r] for r in rows)
        return out.getvalue()
    if fmt is ReportFormat.MARKDOWN:  # every cell is literal text: no `|` column, no HTML
        lines = [
            "| " + " | ".join(_md_cell(h) for h in headers) + " |",
            "|" + "|".join(" --- " for _ in headers) + "|",
        ]
        lines += ["| " + " | ".join(_md_cell(c) for c in r) + " |" for r in rows]
        return "\n".join(lines) + "\n"
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(headers)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True)).rstrip()]
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in rows]
    return "\n".join(lines) + "\n"


def _md_cell(cell: str) -> str:
    """A Markdown table cell: literal text, keeping the report's own bold (``**0.87%**``)."""
    if len(cell) > 4 and cell.startswith("**") and cell.endswith("**"):
        return f"**{markdown(cell[2:-2])}**"
    return markdown(cell)


def _grouped(skipped: Sequence[SkippedRow]) -> list[str]:
    """One entry per run of consecutive rows of one file skipped for the same reason.

    Every line number is kept: ``f.csv:2, 3, 4, 6: reason``.
    """
    runs: list[tuple[str, str, list[int]]] = []
    for s in skipped:
        if s.line is None:
            runs.append((s.file, s.reason, []))
        elif runs and runs[-1][:2] == (s.file, s.reason) and runs[-1][2]:
            runs[-1][2].append(s.line)
        else:
            runs.append((s.file, s.reason, [s.line]))
    return [
        f"{file}:{', '.join(map(str, lines))}: {reason}" if lines else f"{file}: {reason}"
        for file, reason, lines in runs
    ]


def _skipped(skipped: Sequence[SkippedRow], fmt: ReportFormat, *, group: bool = False) -> str:
    if not skipped:
        return ""
    entries = _grouped(skipped) if group else [str(s) for s in skipped]
    lines = [f"{len(skipped)} row(s) skipped:"] + [f"  {e}" for e in entries]
    if fmt is ReportFormat.MARKDOWN:
        lines = [f"**{len(skipped)} row(s) skipped:**", ""] + [f"- {markdown(e)}" for e in entries]
    return "\n" + "\n".join(lines) + "\n"


def _title(text: str, fmt: ReportFormat) -> str:
    return f"### {markdown(text)}\n\n" if fmt is ReportFormat.MARKDOWN else f"{text}\n"


def note_line(note: str, fmt: ReportFormat) -> str:
    """The report's note: italic Markdown (its text literal), or in parentheses."""
    return f"_{markdown(note)}_\n" if fmt is ReportFormat.MARKDOWN else f"({note})\n"
