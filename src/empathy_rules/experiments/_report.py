"""Reports of the experiments layer: text tables aligned like the paper's, Markdown, CSV, JSON."""

from __future__ import annotations

import enum
import json
from collections.abc import Mapping
from typing import Any, cast

from empathy_rules.errors import InputError
from empathy_rules.experiments._interactions import (
    InteractionReport,
    InteractionSet,
    Measure,
    RecognitionReport,
)
from empathy_rules.experiments._sd import QuestionnaireReport
from empathy_rules.experiments._tables import (
    ReportFormat,
    _num,
    _p,
    _skipped,
    _table,
    _title,
    note_line,
    paper_rounding,
)

__all__ = ["render"]


Reference = Mapping[str, Mapping[str, tuple[float, float]]]
"""Printed values to show beside a questionnaire report: label -> condition ("all") -> (A, B)."""


def _questionnaire(
    report: QuestionnaireReport, fmt: ReportFormat, note: str, reference: Reference | None
) -> str:
    a, b = report.tests[0].robots if report.tests else ((*report.robots, "", ""))[:2]
    if fmt is ReportFormat.CSV:
        return _questionnaire_csv(report, a, b)
    bold = fmt is ReportFormat.MARKDOWN
    parts = []
    if note:
        parts.append(note_line(note, fmt))
    for factor in report.factors:
        title = (
            f"{factor.label} ({factor.description or factor.id}) of questionnaire "
            f"`{report.questionnaire}`, {report.subjects} subjects: robot {a} vs robot {b}, "
            f"{report.test.value} t-test, p < {report.alpha:g} "
            + ("in bold" if bold else "marked *")
            + "; d: Cohen's d"
        )
        printed = None if reference is None else reference.get(factor.label, {})
        rows = _factor_rows(report, factor.id, bold, printed)
        headers = ["TC", "answer", "touch", f"robot {a}", f"robot {b}", f"{a}-{b}", "t", "df", "p",
                   "d"]  # fmt: skip
        if reference is not None:
            headers.append(f"paper ({a} / {b})")
        parts.append(_title(title, fmt) + _table(headers, rows, fmt))
    return "\n".join(parts) + _skipped(report.skipped, fmt, group=True)


def _factor_rows(
    report: QuestionnaireReport,
    factor: str,
    bold: bool,
    printed: Mapping[str, tuple[float, float]] | None,
) -> list[list[str]]:
    """One factor's t-tests as table rows, a significant p in bold (Markdown) or starred, and
    the printed values per condition when ``printed`` is given."""
    conditions = {c.id: c for c in report.conditions}
    rows = []
    for t in report.tests:
        if t.factor != factor:
            continue
        c = conditions.get(t.condition or "")
        p = _p(t.pvalue)
        if t.significant:
            p = f"**{p}**" if bold else f"{p}*"
        rows.append([
            t.condition or "all",
            (c.answer or "") if c else "",
            (c.touch or "") if c else "",
            f"{t.percents[0]:.2f}%",
            f"{t.percents[1]:.2f}%",
            f"{t.difference:+.2f}",
            _num(t.statistic, 3),
            _num(t.df, 1),
            p,
            _num(t.cohens_d, 2),
        ])  # fmt: skip
        if printed is not None:
            paper = printed.get(t.condition or "all")
            rows[-1].append("-" if paper is None else f"{paper[0]:.1f} / {paper[1]:.1f}")
    return rows


def _questionnaire_csv(report: QuestionnaireReport, a: str, b: str) -> str:
    """Every t-test of the report as one CSV row, values unrounded."""
    conditions = {c.id: c for c in report.conditions}
    headers = ["factor", "condition", "answer", "touch", f"robot_{a}", f"robot_{b}",
               "difference", "test", "t", "df", "p", "significant", "cohens_d"]  # fmt: skip
    rows = []
    for t in report.tests:
        c = conditions.get(t.condition or "")
        rows.append([t.label, t.condition or "all", (c.answer or "") if c else "",
                     (c.touch or "") if c else "", repr(t.percents[0]), repr(t.percents[1]),
                     repr(t.difference), t.test.value, _num(t.statistic), _num(t.df),
                     _num(t.pvalue), str(t.significant).lower(),
                     _num(t.cohens_d)])  # fmt: skip
    return _table(headers, rows, ReportFormat.CSV)


def _interactions(report: InteractionReport, fmt: ReportFormat, note: str) -> str:
    if fmt is ReportFormat.CSV:
        headers = ["set", "measure", "sum", "count", "rate", "paper_rounding"]
        rows = [[r.set.value, r.measure.value, str(r.sum), str(r.count), repr(r.rate),
                 paper_rounding(r.rate)] for r in report.results]  # fmt: skip
        return _table(headers, rows, fmt)
    headers = ["", "Σ", "count(X)", "rate [%]", "paper's rounding"]
    parts = []
    if note:
        parts.append(note_line(note, fmt))
    tables = (
        ("Table 11. Concentration rates", (Measure.IC, Measure.CC)),
        ("Table 12. Expression rates", (Measure.IE, Measure.CE, Measure.LTE)),
    )
    for title, measures in tables:
        rows = [
            [f"F({r.set.value}, {r.measure.value}(i_m))", str(r.sum), str(r.count), repr(r.rate),
             paper_rounding(r.rate)]
            for m in measures
            for r in report.results
            if r.measure is m
        ]  # fmt: skip
        parts.append(
            _title(f"{title} (i_(m-1): previous component of the {report.sequence.value})", fmt)
            + _table(headers, rows, fmt)
        )
    moves = [
        [s.value, *map(str, report.cr_transitions[s]), *map(str, report.er_transitions[s])]
        for s in InteractionSet
        if s in report.cr_transitions
    ]
    parts.append(
        _title("Transitions (every one counted once)", fmt)
        + _table(["set", "CR up", "CR down", "CR same", "ER up", "ER down", "ER same"], moves, fmt)
    )
    return "\n".join(parts) + _skipped(report.skipped, fmt)


def _recognition(report: RecognitionReport, fmt: ReportFormat, note: str) -> str:
    rows = [
        [f"NCT (={report.nct})", f"TIN (={report.tin})", f"RRT (={_num(report.rrt)})",
         paper_rounding(report.rrt, 3)],
        [f"NCV (={report.ncv})", f"DIN (={report.din})", f"RRV (={_num(report.rrv)})",
         paper_rounding(report.rrv, 3)],
    ]  # fmt: skip
    if fmt is ReportFormat.CSV:
        rows = [
            ["RRT", str(report.nct), str(report.tin), _num(report.rrt),
             paper_rounding(report.rrt, 3)],
            ["RRV", str(report.ncv), str(report.din), _num(report.rrv),
             paper_rounding(report.rrv, 3)],
        ]  # fmt: skip
        return _table(["measure", "correct", "total", "rate", "paper_rounding"], rows, fmt)
    head = note_line(note, fmt) + "\n" if note else ""
    text = head + _title("Table 13. Recognition rates", fmt)
    text += _table(["Y'", "X'", "(Y'/X')100", "paper's rounding"], rows, fmt)
    if report.false_touches:
        text += f"\n{report.false_touches} touch(es) read where the truth is NON-TOUCHED\n"
    return text + _skipped(report.skipped, fmt)


def render(
    report: Any,
    fmt: ReportFormat | str = ReportFormat.TEXT,
    *,
    note: str = "",
    reference: Mapping[str, Any] | None = None,
) -> str:
    """A report (questionnaire, interactions, recognition, ANOVA) in ``fmt``.

    ``note`` heads it; ``reference`` adds printed values beside the report's (text and
    Markdown; JSON holds them under ``"paper"``): a questionnaire's :data:`Reference`, an
    ANOVA's effect -> {"F", "p"} (see :func:`~empathy_rules.experiments.example_reference`).
    """
    try:
        form = ReportFormat(fmt) if isinstance(fmt, str) else fmt
    except ValueError:
        raise InputError(f"unknown format `{fmt}` (text, markdown, csv, json)") from None
    if form is ReportFormat.JSON:
        data = report.to_dict()
        if note:
            data = {"note": note, **data}
        if reference:
            data["paper"] = reference
        return json.dumps(data, indent=2, allow_nan=False, default=_json_default) + "\n"
    if hasattr(report, "survey") and hasattr(report, "render"):  # a SurveyReport
        return str(report.render(form.value, note))
    if isinstance(report, QuestionnaireReport):
        return _questionnaire(report, form, note, cast("Reference | None", reference))
    if isinstance(report, InteractionReport):
        return _interactions(report, form, note)
    if isinstance(report, RecognitionReport):
        return _recognition(report, form, note)
    renderer = getattr(report, "render", None)  # a report that renders itself (ANOVA, ...)
    if renderer is not None:
        extra = {"reference": reference} if reference else {}
        return str(renderer(form.value, note=note, **extra))
    raise InputError(f"cannot render a {type(report).__name__}")


def _json_default(value: Any) -> Any:
    if isinstance(value, enum.Enum):
        return value.value
    raise TypeError(f"not JSON: {type(value).__name__}")
