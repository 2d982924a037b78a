"""Annotations and the interaction measures of paper 000 §4.2: IC, CC, IE, CE, LTE, F(X, Y), RR.

An annotation file (CSV) gives, per interaction component of the logs, the observed
concentration rate CR (0/1) and expression rate ER (0/1/2) and the set it belongs to (TI:
touch-based and dialogue components, DI: dialogue components), and optionally the truth for
the recognition rates: ``true_touch`` (the touch attribute the human really gave) and
``true_utterance`` (what the human really said) or ``true_answer``.

Equations (2) and (4) of the paper are printed as copies of (1) and (3); the text defines them
and is followed here: CC(i_m) = 1 when CR(i_m) = CR(i_{m-1}); CE(i_m) = 1 when ER(i_m) =
ER(i_{m-1}) and ER(i_m) >= 1 (``ce_min_level``). F(X, Y) = 100 * sum_{m>=2} Y(i_m) / count(X)
(Equation 6), where i_1 ... i_n are the components of X in order ("set" sequence, which
reproduces Tables 11-12) or, optionally, i_{m-1} is the previous component of the same
session ("session" sequence).
"""

from __future__ import annotations

import enum
import itertools
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from empathy_rules.attributes import ANSWER_ATTRIBUTES, TOUCH_ATTRIBUTES
from empathy_rules.errors import InputError
from empathy_rules.experiments._common import Problems, SkippedRow, Source, read_csv
from empathy_rules.experiments._logs import InteractionComponent, InteractionLog

__all__ = [
    "DEFAULT_SET_OF_POLICY",
    "TEMPLATE_COLUMNS",
    "Annotation",
    "Annotations",
    "InteractionReport",
    "InteractionSet",
    "Measure",
    "MeasureResult",
    "RecognitionReport",
    "SequenceMode",
    "annotation_template",
    "f_measure",
    "indicators",
    "measure_interactions",
    "measure_recognition",
    "normalise_utterance",
    "read_annotations",
    "transitions",
]


class InteractionSet(enum.Enum):
    """The two sets of interaction components compared in paper 000 §4.2."""

    TI = "TI"
    """Touch-based and dialogue interaction components (the combined robot)."""
    DI = "DI"
    """Dialogue interaction components (the dialogue-only robot)."""


class Measure(enum.Enum):
    """Y(i_m) of Equation (6)."""

    IC = "IC"
    """Increase of the concentration rate: CR(i_m) - CR(i_{m-1}) = 1 (Equation 1)."""
    CC = "CC"
    """Continual concentration rate: CR(i_m) = CR(i_{m-1}) (the text of Equation 2)."""
    IE = "IE"
    """Increase of the expression rate: ER(i_m) - ER(i_{m-1}) > 0 (Equation 3)."""
    CE = "CE"
    """Continual expression rate: ER(i_m) = ER(i_{m-1}) >= level 1 (the text of Equation 4)."""
    LTE = "LTE"
    """Level-two expression rate: ER(i_m) = 2 (Equation 5)."""


class SequenceMode(enum.Enum):
    """What i_{m-1}, the component before i_m, is."""

    SET = "set"
    """The previous component of the same set X, all of X's sessions in order (the paper's)."""
    SESSION = "session"
    """The previous component of the same session; a session's first has none."""


DEFAULT_SET_OF_POLICY: Mapping[str, InteractionSet] = {
    "combined": InteractionSet.TI,
    "dbc": InteractionSet.DI,
}
"""The set of a component whose annotation leaves ``set`` blank, by the log's policy."""

TEMPLATE_COLUMNS = ("session", "component", "set", "cr", "er", "note")
"""The columns of :func:`annotation_template`: the observer fills ``cr`` and ``er``."""


def annotation_template(log: InteractionLog) -> list[dict[str, str]]:
    """One blank annotation row per logged component (``set`` from the policy when known).

    Write it with :mod:`csv` (``metrics annotate`` does), fill ``cr`` (0/1) and ``er``
    (0/1/2), and pass it to :func:`read_annotations`.
    """
    rows = []
    for c in log.components:
        known = DEFAULT_SET_OF_POLICY.get(c.policy)
        rows.append(
            {
                "session": c.session,
                "component": str(c.component),
                "set": known.value if known is not None else "",
                "cr": "",
                "er": "",
                "note": f"{c.question}: {c.utterance or '(silence)'}",
            }
        )
    return rows


@dataclass(frozen=True)
class Annotation:
    """What an observer annotated for one interaction component (None: not annotated)."""

    session: str
    component: int
    set: InteractionSet | None = None
    cr: int | None = None
    er: int | None = None
    true_answer: str | None = None
    true_touch: str | None = None
    true_utterance: str | None = None
    file: str = field(default="<records>", compare=False)
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Annotations:
    """Validated annotation rows, one per component."""

    rows: tuple[Annotation, ...]
    source: str = "<records>"
    skipped: tuple[SkippedRow, ...] = ()

    def get(self, session: str, component: int) -> Annotation | None:
        """The annotation of one component, or None."""
        return next(
            (a for a in self.rows if a.session == session and a.component == component), None
        )

    @classmethod
    def from_records(
        cls,
        records: Iterable[Mapping[str, Any]],
        *,
        skip_bad: bool = False,
        source: str = "<records>",
    ) -> Annotations:
        """Validate records with the annotation columns as keys (line = position + 1)."""
        rows = (
            (n + 1, {k: "" if v is None else str(v).strip() for k, v in r.items()})
            for n, r in enumerate(records)
        )
        return _annotations(rows, source, skip_bad=skip_bad)


_OPTIONAL = ("set", "cr", "er", "true_answer", "true_touch", "true_utterance", "note")


def read_annotations(source: Source, *, skip_bad: bool = False) -> Annotations:
    """Read an annotation CSV: session, component, and any of set, cr, er, true_* , note."""
    name, rows = read_csv(source, ("session", "component"), _OPTIONAL)
    return _annotations(rows, name, skip_bad=skip_bad)


def _level(text: str, allowed: Sequence[int], what: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value not in allowed or text.strip() not in {str(a) for a in allowed}:
        raise ValueError(f"{what} `{text}` is not one of {', '.join(map(str, allowed))}")
    return value


def _attribute(text: str, allowed: Sequence[str], what: str) -> str:
    value = text.strip().strip("<>").upper().replace("_", "-").replace(" ", "-")
    if value not in allowed:
        raise ValueError(f"{what} `{text}` is not one of {', '.join(allowed)}")
    return value


def _annotations(
    rows: Iterable[tuple[int, Mapping[str, str]]], source: str, *, skip_bad: bool
) -> Annotations:
    problems = Problems(skip_bad=skip_bad)
    seen: dict[tuple[str, int], int] = {}
    kept: list[Annotation] = []
    for line, row in rows:
        if "\0" in row:
            problems.bad(source, line, row["\0"])
            continue
        session = row.get("session", "")
        try:
            if not session:
                raise ValueError("empty session")
            try:
                component = int(row.get("component", ""))
            except ValueError:
                raise ValueError(
                    f"component `{row.get('component', '')}` is not a whole number"
                ) from None
            if component < 1:
                raise ValueError(f"component {component} is below 1")
            raw_set = row.get("set", "").strip().upper()
            if raw_set and raw_set not in InteractionSet.__members__:
                raise ValueError(f"set `{row['set']}` is not TI or DI")
            annotation = Annotation(
                session=session,
                component=component,
                set=InteractionSet[raw_set] if raw_set else None,
                cr=_level(row["cr"], (0, 1), "cr") if row.get("cr") else None,
                er=_level(row["er"], (0, 1, 2), "er") if row.get("er") else None,
                true_answer=_attribute(row["true_answer"], ANSWER_ATTRIBUTES, "true_answer")
                if row.get("true_answer")
                else None,
                true_touch=_attribute(row["true_touch"], TOUCH_ATTRIBUTES, "true_touch")
                if row.get("true_touch")
                else None,
                true_utterance=row.get("true_utterance") or None,
                file=source,
                line=line,
            )
        except ValueError as exc:
            problems.bad(source, line, str(exc))
            continue
        key = (annotation.session, annotation.component)
        if key in seen:
            problems.bad(
                source,
                line,
                f"component {key[1]} of session `{key[0]}` is annotated twice "
                f"(first on line {seen[key]})",
            )
            continue
        seen[key] = line
        kept.append(annotation)
    return Annotations(tuple(kept), source, tuple(problems.skipped))


# -- the measures ------------------------------------------------------------------------------
def indicators(
    cr: Sequence[int], er: Sequence[int], *, ce_min_level: int = 1
) -> dict[Measure, list[int]]:
    """Y(i_m) for m = 2 .. n of one sequence (index 0 is i_2), per Equations (1)-(5)."""
    if len(cr) != len(er):
        raise InputError(f"cr has {len(cr)} levels but er has {len(er)}")
    out: dict[Measure, list[int]] = {m: [] for m in Measure}
    for m in range(1, len(cr)):
        out[Measure.IC].append(int(cr[m] - cr[m - 1] == 1))
        out[Measure.CC].append(int(cr[m] == cr[m - 1]))
        out[Measure.IE].append(int(er[m] - er[m - 1] > 0))
        out[Measure.CE].append(int(er[m] == er[m - 1] and er[m] >= ce_min_level))
        out[Measure.LTE].append(int(er[m] == 2))
    return out


def transitions(levels: Sequence[int]) -> tuple[int, int, int]:
    """(increases, decreases, unchanged) over consecutive levels."""
    up = sum(1 for a, b in itertools.pairwise(levels) if b > a)
    down = sum(1 for a, b in itertools.pairwise(levels) if b < a)
    return up, down, max(len(levels) - 1, 0) - up - down


def f_measure(total: int, count: int) -> float:
    """F(X, Y) of Equation (6): 100 * sum / count(X), in percent."""
    if count <= 0:
        raise InputError("F(X, Y) needs count(X) >= 1")
    return 100.0 * total / count


@dataclass(frozen=True)
class MeasureResult:
    """One row of Tables 11-12: F(X, Y) with its sum and count."""

    set: InteractionSet
    measure: Measure
    sum: int
    count: int
    transitions: int

    @property
    def rate(self) -> float:
        """F(X, Y) in percent."""
        return f_measure(self.sum, self.count)


@dataclass(frozen=True)
class InteractionReport:
    """F(X, Y) for every set and measure, and the transitions behind them."""

    results: tuple[MeasureResult, ...]
    sequence: SequenceMode
    ce_min_level: int
    cr_transitions: Mapping[InteractionSet, tuple[int, int, int]]
    er_transitions: Mapping[InteractionSet, tuple[int, int, int]]
    skipped: tuple[SkippedRow, ...] = ()

    def result(self, set_: InteractionSet | str, measure: Measure | str) -> MeasureResult:
        """The row for one set and measure."""
        s = InteractionSet(set_) if isinstance(set_, str) else set_
        m = Measure(measure) if isinstance(measure, str) else measure
        for r in self.results:
            if r.set is s and r.measure is m:
                return r
        raise InputError(f"no {m.value} for set {s.value} (the data has no {s.value} components)")

    def to_dict(self) -> dict[str, Any]:
        """``{set: {measure: {"sum", "count", "rate"}}}`` plus the settings and skipped rows."""
        out: dict[str, Any] = {}
        for r in self.results:
            out.setdefault(r.set.value, {})[r.measure.value] = {
                "sum": r.sum,
                "count": r.count,
                "rate": r.rate,
            }
        return {
            **out,
            "sequence": self.sequence.value,
            "ce_min_level": self.ce_min_level,
            "transitions": {
                s.value: {
                    "cr": dict(zip(("up", "down", "same"), self.cr_transitions[s], strict=True)),
                    "er": dict(zip(("up", "down", "same"), self.er_transitions[s], strict=True)),
                }
                for s in self.cr_transitions
            },
            "skipped": [s.to_dict() for s in self.skipped],
        }


def _joined(
    log: InteractionLog, annotations: Annotations, problems: Problems
) -> list[tuple[InteractionComponent, Annotation]]:
    """Each annotated component with its annotation; annotations naming no component are bad."""
    by_key = {c.key: c for c in log.components}
    joined: dict[tuple[str, int], Annotation] = {}
    for a in annotations.rows:
        if (a.session, a.component) not in by_key:
            sessions = log.sessions
            known = (
                f"session `{a.session}` has components 1-"
                f"{max(c.component for c in log.components if c.session == a.session)}"
                if a.session in sessions
                else f"the log has no session `{a.session}`"
            )
            problems.bad(
                a.file,
                a.line,
                f"annotates component {a.component} of session `{a.session}`, which the "
                f"log{'s' if len(log.files) > 1 else ''} ({', '.join(log.files)}) lack "
                f"({known})",
            )
            continue
        joined[(a.session, a.component)] = a
    return [(c, joined[c.key]) for c in log.components if c.key in joined]


def measure_interactions(
    log: InteractionLog,
    annotations: Annotations,
    *,
    sequence: SequenceMode | str = SequenceMode.SET,
    ce_min_level: int = 1,
    set_of_policy: Mapping[str, InteractionSet] = DEFAULT_SET_OF_POLICY,
    skip_bad: bool = False,
) -> InteractionReport:
    """IC, CC, IE, CE and LTE with F(X, Y) for each set TI and DI (Tables 11 and 12).

    Every component of the logs needs an annotation with ``cr`` and ``er``; one without, and
    an annotation naming a component the logs lack, are errors (or, with ``skip_bad``,
    left out and listed in ``skipped``).
    """
    try:
        mode = SequenceMode(sequence) if isinstance(sequence, str) else sequence
    except ValueError:
        raise InputError(f"unknown sequence `{sequence}` (use set or session)") from None
    if ce_min_level not in (0, 1, 2):
        raise InputError(f"ce_min_level must be 0, 1 or 2, not {ce_min_level!r}")
    problems = Problems(skip_bad=skip_bad)
    problems.skipped.extend(log.skipped)
    problems.skipped.extend(annotations.skipped)
    series = _series(log, annotations, set_of_policy, problems)
    results: list[MeasureResult] = []
    cr_moves: dict[InteractionSet, tuple[int, int, int]] = {}
    er_moves: dict[InteractionSet, tuple[int, int, int]] = {}
    for set_ in InteractionSet:
        entries = series.get(set_)
        if not entries:
            continue
        totals, steps, cr_moves[set_], er_moves[set_] = _measure_set(entries, mode, ce_min_level)
        results.extend(MeasureResult(set_, m, totals[m], len(entries), steps) for m in Measure)
    if not results:
        raise InputError("no annotated components to measure")
    return InteractionReport(
        tuple(results), mode, ce_min_level, cr_moves, er_moves, tuple(problems.skipped)
    )


def _series(
    log: InteractionLog,
    annotations: Annotations,
    set_of_policy: Mapping[str, InteractionSet],
    problems: Problems,
) -> dict[InteractionSet, list[tuple[str, int, int]]]:
    """(session, CR, ER) of every annotated component, in log order, by set TI / DI."""
    pairs = _joined(log, annotations, problems)
    annotated = {c.key for c, _ in pairs}
    for c in log.components:
        if c.key not in annotated:
            problems.bad(
                c.file,
                c.line,
                f"component {c.component} of session `{c.session}` has no annotation in "
                f"{annotations.source}",
            )
    series: dict[InteractionSet, list[tuple[str, int, int]]] = {}
    for component, a in pairs:
        if a.cr is None or a.er is None:
            lacking = " and ".join(n for n, v in (("cr", a.cr), ("er", a.er)) if v is None)
            problems.bad(a.file, a.line, f"leaves {lacking} blank")
            continue
        set_ = a.set or set_of_policy.get(component.policy)
        if set_ is None:
            problems.bad(
                a.file,
                a.line,
                f"no set given and policy `{component.policy}` has none "
                f"(known: {', '.join(set_of_policy)}); write TI or DI in the `set` column",
            )
            continue
        series.setdefault(set_, []).append((component.session, a.cr, a.er))
    return series


def _measure_set(
    entries: list[tuple[str, int, int]], mode: SequenceMode, ce_min_level: int
) -> tuple[dict[Measure, int], int, tuple[int, int, int], tuple[int, int, int]]:
    """One set's indicator totals, its steps, and its CR and ER moves (up, down, level)."""
    chains: list[list[tuple[int, int]]] = []
    last_session: str | None = None
    for session, cr, er in entries:
        if not chains or (mode is SequenceMode.SESSION and session != last_session):
            chains.append([])
        chains[-1].append((cr, er))
        last_session = session
    totals = dict.fromkeys(Measure, 0)
    steps = cr_up = cr_down = er_up = er_down = 0
    for chain in chains:
        crs = [lv[0] for lv in chain]
        ers = [lv[1] for lv in chain]
        for measure, values in indicators(crs, ers, ce_min_level=ce_min_level).items():
            totals[measure] += sum(values)
        steps += len(chain) - 1
        up, down, _ = transitions(crs)
        cr_up, cr_down = cr_up + up, cr_down + down
        up, down, _ = transitions(ers)
        er_up, er_down = er_up + up, er_down + down
    cr_moves = (cr_up, cr_down, steps - cr_up - cr_down)
    er_moves = (er_up, er_down, steps - er_up - er_down)
    return totals, steps, cr_moves, er_moves


# -- recognition rates -------------------------------------------------------------------------
_PUNCTUATION = re.compile(r"[^\w\s']+")


def normalise_utterance(text: str | None) -> str:
    """Lower case, punctuation dropped, spaces collapsed: how transcripts are compared."""
    if not text:
        return ""
    return " ".join(_PUNCTUATION.sub(" ", text.casefold()).split())


@dataclass(frozen=True)
class RecognitionReport:
    """Table 13: RRT = 100 NCT / TIN and RRV = 100 NCV / DIN."""

    nct: int
    tin: int
    ncv: int
    din: int
    false_touches: int
    skipped: tuple[SkippedRow, ...] = ()

    @property
    def rrt(self) -> float | None:
        """Recognition rate of touch actions in percent (None without touch actions)."""
        return 100.0 * self.nct / self.tin if self.tin else None

    @property
    def rrv(self) -> float | None:
        """Recognition rate of voice in percent (None without voices)."""
        return 100.0 * self.ncv / self.din if self.din else None

    def to_dict(self) -> dict[str, Any]:
        """``{"RRT": {"rate", "correct", "total"}, "RRV": {...}}`` plus the extra counts."""
        return {
            "RRT": {
                "rate": self.rrt,
                "correct": self.nct,
                "total": self.tin,
                "NCT": self.nct,
                "TIN": self.tin,
            },
            "RRV": {
                "rate": self.rrv,
                "correct": self.ncv,
                "total": self.din,
                "NCV": self.ncv,
                "DIN": self.din,
            },
            "false_touches": self.false_touches,
            "skipped": [s.to_dict() for s in self.skipped],
        }


def measure_recognition(
    log: InteractionLog, annotations: Annotations, *, skip_bad: bool = False
) -> RecognitionReport:
    """RRT and RRV (Table 13) over the components whose truth is annotated.

    A touch action is a component whose ``true_touch`` is TOUCHED or MIS-TOUCHED; it was
    recognised when the logged touch attribute equals it. A voice is a component whose
    ``true_utterance`` is given (recognised when the logged utterance equals it, compared by
    :func:`normalise_utterance`), or else whose ``true_answer`` is not NOTHING (recognised
    when the logged answer attribute equals it). ``false_touches`` counts touches the robot
    read where ``true_touch`` is NON-TOUCHED (not part of RRT).
    """
    problems = Problems(skip_bad=skip_bad)
    problems.skipped.extend(log.skipped)
    problems.skipped.extend(annotations.skipped)
    pairs = _joined(log, annotations, problems)
    nct = tin = ncv = din = false_touches = 0
    for component, a in pairs:
        if a.true_touch is not None:
            if a.true_touch == "NON-TOUCHED":
                if component.touch in ("TOUCHED", "MIS-TOUCHED"):
                    false_touches += 1
            else:
                tin += 1
                nct += component.touch == a.true_touch
        if a.true_utterance is not None:
            din += 1
            ncv += normalise_utterance(component.utterance) == normalise_utterance(a.true_utterance)
        elif a.true_answer is not None and a.true_answer != "NOTHING":
            din += 1
            ncv += component.answer == a.true_answer
    if tin == 0 and din == 0:
        raise InputError(
            f"{annotations.source}: no component has true_touch, true_utterance or "
            "true_answer annotated, so there is nothing to recognise"
        )
    return RecognitionReport(nct, tin, ncv, din, false_touches, tuple(problems.skipped))
