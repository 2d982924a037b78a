"""Questionnaire responses and their factor values: FFV, EFV and the t-tests of Tables 7-9.

Responses are CSV rows ``subject, robot, tc, item, rating``. A factor value is the
percentage of the total ratings over the factor's items (paper 000 §4.1): the sum of the
(scored) ratings over the largest possible sum, per test condition TC_n and robot (Tables 7
and 8) and per robot over all conditions (Table 9). Robots are compared per condition with a
paired (default: each subject rated both robots) or Welch t-test on the subjects' own values.

Bad rows are errors naming the file and line, or, with ``skip_bad``, left out and named one by
one in ``skipped``: a bad row itself, every row of a block (subject, robot, TC) it leaves
incomplete, and, for the paired test, every row of a block whose subject no longer has the other
robot in that TC ("unpaired after skipping").
"""

from __future__ import annotations

import enum
import math
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from empathy_rules.errors import InputError
from empathy_rules.experiments._common import (
    Problems,
    SkippedRow,
    Source,
    finite_or_none,
    natural_key,
    read_csv,
    scipy_stats,
)
from empathy_rules.experiments._questionnaire import (
    Condition,
    Factor,
    Item,
    Questionnaire,
    ScoreBasis,
)
from empathy_rules.knowledge import did_you_mean

__all__ = [
    "FactorValue",
    "QuestionnaireReport",
    "Rating",
    "Responses",
    "TTest",
    "TTestKind",
    "analyse_questionnaire",
    "read_responses",
]

_COLUMNS = ("subject", "robot", "tc", "item", "rating")


class TTestKind(enum.Enum):
    """Which t-test compares two robots."""

    PAIRED = "paired"
    """Paired (dependent) t-test over subjects who rated both robots: the paper's design."""
    WELCH = "welch"
    """Welch's unequal-variance t-test over two independent groups of subjects."""


@dataclass(frozen=True)
class Rating:
    """One rating of one item by one subject for one robot in one test condition."""

    subject: str
    robot: str
    condition: str
    item: str
    rating: int
    score: int
    line: int | None = field(default=None, compare=False)
    """The line of the responses file it was read from (for messages), if known."""


@dataclass(frozen=True)
class Responses:
    """Validated questionnaire responses: every block (subject, robot, TC) rates every item once.

    ``skip_bad`` records whether bad rows were left out (and listed in ``skipped``) rather than
    raised; :func:`analyse_questionnaire` then also leaves out blocks left unpaired.
    """

    questionnaire: Questionnaire
    ratings: tuple[Rating, ...]
    skipped: tuple[SkippedRow, ...] = ()
    source: str = "<records>"
    skip_bad: bool = False

    @classmethod
    def from_records(
        cls,
        questionnaire: Questionnaire,
        records: Iterable[Mapping[str, Any]],
        *,
        skip_bad: bool = False,
        source: str = "<records>",
    ) -> Responses:
        """Validate records with keys subject, robot, tc, item, rating (line = position + 1)."""
        rows = (
            (n + 1, {k: "" if v is None else str(v).strip() for k, v in r.items()})
            for n, r in enumerate(records)
        )
        return _validate(questionnaire, rows, source, skip_bad=skip_bad)


def read_responses(
    source: Source, questionnaire: Questionnaire, *, skip_bad: bool = False
) -> Responses:
    """Read responses from CSV (columns subject, robot, tc, item, rating; any order)."""
    name, rows = read_csv(source, _COLUMNS)
    return _validate(questionnaire, rows, name, skip_bad=skip_bad)


def _canonical(text: str) -> str:
    return text.strip().upper().replace("_", "").replace(" ", "")


@dataclass(frozen=True)
class _Names:
    """How a questionnaire's rows name its conditions, robots and items."""

    q: Questionnaire
    conditions: Mapping[str, str]
    robots: Mapping[str, str]
    items: Mapping[str, Item]

    @classmethod
    def of(cls, q: Questionnaire) -> _Names:
        return cls(
            q,
            {_canonical(c.id): c.id for c in q.conditions},
            {_canonical(r.id): r.id for r in q.robots},
            {i.id: i for i in q.items},
        )

    def condition(self, raw: str) -> str:
        """The condition a row names (any spelling), or ValueError saying which exist."""
        return self._named(self.conditions, raw, "test condition", "defines")

    def robot(self, raw: str) -> str:
        """The robot a row names (any spelling), or ValueError saying which are compared."""
        return self._named(self.robots, raw, "robot", "compares")

    def _named(self, ids: Mapping[str, str], raw: str, what: str, verb: str) -> str:
        """``raw`` as one of ``ids`` (canonical spelling -> id); any name when there are none."""
        if not ids:
            return raw
        found = ids.get(_canonical(raw))
        if found is None:
            raise ValueError(
                f"unknown {what} `{raw}` (questionnaire `{self.q.name}` {verb} "
                f"{', '.join(ids.values())})"
            )
        return found

    def item(self, raw: str) -> Item:
        """The item a row names, or ValueError with a "did you mean"."""
        found = self.items.get(raw) or self.items.get(raw.lower())
        if found is None:
            hint = did_you_mean(raw, self.items)
            raise ValueError(f"unknown item `{raw}`" + (f"; {hint}" if hint else ""))
        return found

    def rating(self, raw: str) -> int:
        """A whole rating on the scale, or ValueError."""
        lo, hi = self.q.scale.min, self.q.scale.max
        try:
            value = float(raw)
        except ValueError:
            raise ValueError(f"rating `{raw}` is not a number") from None
        if not math.isfinite(value) or value != int(value) or not lo <= value <= hi:
            raise ValueError(f"rating `{raw}` is outside the scale {lo}-{hi} (whole numbers)")
        return int(value)


def _validate(
    q: Questionnaire,
    rows: Iterable[tuple[int, Mapping[str, str]]],
    source: str,
    *,
    skip_bad: bool,
) -> Responses:
    problems = Problems(skip_bad=skip_bad)
    names = _Names.of(q)
    seen: dict[tuple[str, str, str, str], int] = {}
    block_rows: dict[tuple[str, str, str], list[tuple[int, Rating]]] = {}
    for line, row in rows:
        if "\0" in row:
            problems.bad(source, line, row["\0"])
            continue
        missing = [c for c in _COLUMNS if not row.get(c, "")]
        if missing:
            problems.bad(source, line, f"empty {', '.join(missing)}")
            continue
        subject, raw_robot, raw_tc, item_id, raw_rating = (row[c] for c in _COLUMNS)
        try:
            tc, robot = names.condition(raw_tc), names.robot(raw_robot)
            item, rating = names.item(item_id), names.rating(raw_rating)
        except ValueError as exc:
            problems.bad(source, line, str(exc))
            continue
        key = (subject, robot, tc, item.id)
        if key in seen:
            problems.bad(
                source,
                line,
                f"subject `{subject}` rated `{item.id}` for robot {robot} in {tc} twice "
                f"(first on line {seen[key]})",
            )
            continue
        seen[key] = line
        block_rows.setdefault((subject, robot, tc), []).append(
            (line, Rating(subject, robot, tc, item.id, rating, q.score(item, rating), line))
        )
    kept = _complete_blocks(q, block_rows, source, problems, skip_bad=skip_bad)
    return Responses(q, tuple(kept), tuple(problems.skipped), source, skip_bad)


def _complete_blocks(
    q: Questionnaire,
    block_rows: Mapping[tuple[str, str, str], list[tuple[int, Rating]]],
    source: str,
    problems: Problems,
    *,
    skip_bad: bool,
) -> list[Rating]:
    """The ratings of blocks (subject, robot, condition) that rate every item; the others
    are an error, or with ``skip_bad`` each of their rows is left out, named by its line."""
    kept: list[Rating] = []
    for (subject, robot, tc), block in block_rows.items():
        have = {r.item for _, r in block}
        lacking = [i.id for i in q.items if i.id not in have]
        if lacking:
            misses = f"misses item{'s' if len(lacking) > 1 else ''} {', '.join(lacking)}"
            if skip_bad:  # every row of the incomplete block is named, each with its line
                for line in sorted(line for line, _ in block):
                    problems.bad(
                        source,
                        line,
                        f"left out with the incomplete block of subject `{subject}` / robot "
                        f"{robot} / {tc}, which {misses}",
                    )
            else:  # raises
                problems.bad(
                    source,
                    min(line for line, _ in block),
                    f"subject `{subject}` {misses} for robot {robot} in {tc} "
                    f"({len(block)} row{'s' if len(block) > 1 else ''} of this block found)",
                )
            continue
        kept.extend(r for _, r in block)
    return kept


@dataclass(frozen=True)
class FactorValue:
    """A factor value in percent for one robot, in one condition (None: over all conditions)."""

    factor: str
    label: str
    robot: str
    condition: str | None
    percent: float
    ratings: int
    subjects: int


@dataclass(frozen=True)
class TTest:
    """A t-test of one factor between two robots, in one condition (None: over all)."""

    factor: str
    label: str
    condition: str | None
    robots: tuple[str, str]
    percents: tuple[float, float]
    n: tuple[int, int]
    test: TTestKind
    statistic: float | None
    pvalue: float | None
    df: float | None
    significant: bool
    cohens_d: float | None = None
    """Cohen's d: d_z (mean difference / SD of the differences) for the paired test, the
    difference over the root mean square of the two SDs for Welch's (None: undefined)."""

    @property
    def difference(self) -> float:
        """First robot's value minus the second's, in percentage points."""
        return self.percents[0] - self.percents[1]


@dataclass(frozen=True)
class QuestionnaireReport:
    """FFV/EFV per condition and robot (Tables 7-8), per robot (Table 9), and their t-tests."""

    questionnaire: str
    factors: tuple[Factor, ...]
    robots: tuple[str, ...]
    conditions: tuple[Condition, ...]
    values: tuple[FactorValue, ...]
    tests: tuple[TTest, ...]
    alpha: float
    test: TTestKind
    subjects: int
    skipped: tuple[SkippedRow, ...] = ()

    def _factor_id(self, factor: str) -> str:
        for f in self.factors:
            if factor in (f.id, f.label):
                return f.id
        raise InputError(
            f"unknown factor `{factor}` (known: "
            + ", ".join(f"{f.id} ({f.label})" for f in self.factors)
            + ")"
        )

    def value(self, factor: str, robot: str, condition: str | None = None) -> float:
        """The factor value (id or label, e.g. ``"FFV"``) in percent."""
        fid = self._factor_id(factor)
        for v in self.values:
            if v.factor == fid and v.robot == robot and v.condition == condition:
                return v.percent
        raise InputError(f"no {factor} for robot `{robot}` in `{condition or 'all conditions'}`")

    def ttest(self, factor: str, condition: str | None = None) -> TTest:
        """The t-test of a factor in one condition (None: over all conditions)."""
        fid = self._factor_id(factor)
        for t in self.tests:
            if t.factor == fid and t.condition == condition:
                return t
        raise InputError(f"no t-test of {factor} in `{condition or 'all conditions'}`")

    def to_dict(self) -> dict[str, Any]:
        """A JSON-compatible form."""
        return {
            "questionnaire": self.questionnaire,
            "test": self.test.value,
            "alpha": self.alpha,
            "subjects": self.subjects,
            "robots": list(self.robots),
            "factors": {f.id: f.label for f in self.factors},
            "conditions": [
                {"id": c.id, "answer": c.answer, "touch": c.touch} for c in self.conditions
            ],
            "values": [
                {
                    "factor": v.label,
                    "robot": v.robot,
                    "condition": v.condition,
                    "percent": v.percent,
                    "ratings": v.ratings,
                    "subjects": v.subjects,
                }
                for v in self.values
            ],
            "tests": [
                {
                    "factor": t.label,
                    "condition": t.condition,
                    "robots": list(t.robots),
                    "percents": list(t.percents),
                    "difference": t.difference,
                    "n": list(t.n),
                    "test": t.test.value,
                    "t": t.statistic,
                    "p": t.pvalue,
                    "df": t.df,
                    "significant": t.significant,
                }
                for t in self.tests
            ],
            "skipped": [s.to_dict() for s in self.skipped],
        }


def _percent(q: Questionnaire, scores: Sequence[int]) -> float:
    if not scores:
        return math.nan
    lo, hi = q.scale.min, q.scale.max
    if q.basis is ScoreBasis.OF_RANGE:
        return 100.0 * sum(s - lo for s in scores) / ((hi - lo) * len(scores))
    return 100.0 * sum(scores) / (hi * len(scores))


def _ttest(
    kind: TTestKind,
    first: Mapping[str, float],
    second: Mapping[str, float],
    where: str,
) -> tuple[float | None, float | None, float | None, tuple[int, int]]:
    stats = scipy_stats()
    if kind is TTestKind.PAIRED:
        unpaired = sorted(set(first) ^ set(second), key=natural_key)
        if unpaired:  # only hand-built responses with incomplete blocks get here
            raise InputError(
                f"{where}: a paired t-test needs every subject to rate both robots; "
                f"{', '.join(unpaired)} rated only one (use the Welch test)"
            )
        subjects = sorted(first, key=natural_key)
        a = [first[s] for s in subjects]
        b = [second[s] for s in subjects]
        n = (len(a), len(b))
        if len(a) < 2 or len({x - y for x, y in zip(a, b, strict=True)}) < 2:
            return None, None, None, n
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            result = stats.ttest_rel(a, b)
        return finite_or_none(result.statistic), finite_or_none(result.pvalue), len(a) - 1.0, n
    a = [first[s] for s in sorted(first, key=natural_key)]
    b = [second[s] for s in sorted(second, key=natural_key)]
    n = (len(a), len(b))
    if len(a) < 2 or len(b) < 2 or (len(set(a)) < 2 and len(set(b)) < 2):
        return None, None, None, n
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        result = stats.ttest_ind(a, b, equal_var=False)
    df = getattr(result, "df", None)
    return finite_or_none(result.statistic), finite_or_none(result.pvalue), finite_or_none(df), n


def _line_key(rating: Rating) -> tuple[int, int]:
    return (0, rating.line) if rating.line is not None else (1, 0)


def _pair_blocks(
    responses: Responses,
    ratings: Sequence[Rating],
    pair: tuple[str, str],
    *,
    skip_bad: bool,
) -> tuple[list[Rating], list[SkippedRow]]:
    """The ratings a paired test can use, and the rows left out as unpaired (one per row).

    A block (subject, robot, TC) of one compared robot whose subject has no block of the other
    robot in that TC is an error naming its first line, or, with ``skip_bad``, left out of that
    TC altogether (values and tests alike, so FFV and EFV stay over the same subjects).
    """
    blocks: dict[tuple[str, str], dict[str, list[Rating]]] = {}
    for r in ratings:
        if r.robot in pair:
            blocks.setdefault((r.condition, r.subject), {}).setdefault(r.robot, []).append(r)
    unpaired = sorted(
        (sorted(rows, key=_line_key) for by_robot in blocks.values() if len(by_robot) == 1
         for rows in by_robot.values()),
        key=lambda rows: _line_key(rows[0]),
    )  # fmt: skip
    if not unpaired:
        return list(ratings), []
    source = responses.source
    if not skip_bad:
        first = unpaired[0][0]
        tc = first.condition
        names = sorted({rows[0].subject for rows in unpaired if rows[0].condition == tc},
                       key=natural_key)  # fmt: skip
        at = f"{source}:{first.line}" if first.line is not None else source
        raise InputError(
            f"{at}: a paired t-test needs every subject to rate both robots {pair[0]} and "
            f"{pair[1]} in each TC; in {tc}, {', '.join(names)} rated only one (use the Welch "
            "test, test='welch', or skip_bad=True to leave the unpaired blocks out)"
        )
    left_out: set[tuple[str, str, str]] = set()
    skipped: list[SkippedRow] = []
    for rows in unpaired:
        r = rows[0]
        other = pair[1] if r.robot == pair[0] else pair[0]
        reason = (
            f"unpaired after skipping: the block of subject `{r.subject}` / robot {r.robot} / "
            f"{r.condition} is left out of {r.condition} (values and paired t-test), as "
            f"`{r.subject}` has no usable ratings of robot {other} there"
        )
        skipped.extend(SkippedRow(source, x.line, reason) for x in rows)
        left_out.add((r.subject, r.robot, r.condition))
    return [r for r in ratings if (r.subject, r.robot, r.condition) not in left_out], skipped


def analyse_questionnaire(
    responses: Responses,
    *,
    test: TTestKind | str = TTestKind.PAIRED,
    alpha: float = 0.05,
    robots: tuple[str, str] | None = None,
    skip_bad: bool | None = None,
) -> QuestionnaireReport:
    """FFV/EFV (every factor) per condition and robot and overall, with t-tests between robots.

    ``robots`` picks the two robots compared (default: the questionnaire's first two, or the
    two found in the data). Significance is ``p < alpha``.

    With the paired test, a subject who rated only one of the two robots in a TC is an error,
    or, with ``skip_bad`` (default: as the responses were read), that block is left out of
    that TC, its values and the overall ones, and every row of it is named in ``skipped``.
    """
    kind = _test_kind(test, alpha)
    q = responses.questionnaire
    if not responses.ratings:
        raise InputError(f"{responses.source}: no usable ratings")
    order, pair = _robots(responses, robots)
    ratings: tuple[Rating, ...] = responses.ratings
    unpaired: list[SkippedRow] = []
    if kind is TTestKind.PAIRED:
        ratings, unpaired = _paired(
            responses, pair, skip_bad=responses.skip_bad if skip_bad is None else skip_bad
        )
    found_tcs = {r.condition for r in ratings}
    conditions = tuple(c for c in q.conditions if c.id in found_tcs) + tuple(
        Condition(tc) for tc in sorted(found_tcs - {c.id for c in q.conditions}, key=natural_key)
    )
    scores = _scores_by_subject(q, ratings)
    values: list[FactorValue] = []
    tests: list[TTest] = []
    for factor in q.factors:
        if not q.items_of(factor.id):
            continue
        for cond in [*(c.id for c in conditions), None]:
            tcs = [c.id for c in conditions] if cond is None else [cond]
            per_robot = _per_robot(scores, factor.id, order, tcs)
            values.extend(
                _factor_value(q, factor, robot, cond, subjects)
                for robot, subjects in per_robot.items()
            )
            if pair[0] in per_robot and pair[1] in per_robot:
                first, second = per_robot[pair[0]], per_robot[pair[1]]
                tests.append(_t_test(q, kind, alpha, factor, cond, pair, first, second))
    return QuestionnaireReport(
        questionnaire=q.name,
        factors=tuple(f for f in q.factors if q.items_of(f.id)),
        robots=tuple(order),
        conditions=conditions,
        values=tuple(values),
        tests=tuple(tests),
        alpha=float(alpha),
        test=kind,
        subjects=len({r.subject for r in ratings}),
        skipped=(*responses.skipped, *unpaired),
    )


def _test_kind(test: TTestKind | str, alpha: float) -> TTestKind:
    """The t-test asked for, with a usable significance level."""
    try:
        kind = TTestKind(test) if isinstance(test, str) else test
    except ValueError:
        raise InputError(f"unknown t-test `{test}` (use paired or welch)") from None
    if not (isinstance(alpha, int | float) and 0.0 < float(alpha) < 1.0):
        raise InputError(f"alpha must lie strictly between 0 and 1, not {alpha!r}")
    return kind


def _paired(
    responses: Responses, pair: tuple[str, str], *, skip_bad: bool
) -> tuple[tuple[Rating, ...], list[SkippedRow]]:
    """The ratings a paired t-test can use, and the unpaired blocks left out."""
    keep, unpaired = _pair_blocks(responses, responses.ratings, pair, skip_bad=skip_bad)
    if not any(r.robot == pair[0] for r in keep):
        raise InputError(
            f"{responses.source}: no subject rated both robots {pair[0]} and {pair[1]} in "
            "the same TC, so a paired t-test has nothing to compare (use the Welch test)"
        )
    return tuple(keep), unpaired


Scores = dict[tuple[str, str, str], dict[str, list[int]]]
"""(factor, robot, condition) → subject → that subject's item scores."""


def _robots(
    responses: Responses, robots: tuple[str, str] | None
) -> tuple[list[str], tuple[str, str]]:
    """Every robot in the data (declared first) and the two to compare."""
    found_robots = {r.robot for r in responses.ratings}
    declared = [r.id for r in responses.questionnaire.robots if r.id in found_robots]
    order = declared + sorted(found_robots - set(declared), key=natural_key)
    if robots is None:
        if len(order) != 2:
            raise InputError(
                f"{responses.source}: the data holds {len(order)} robot(s) "
                f"({', '.join(order)}); name the two to compare"
            )
        return order, (order[0], order[1])
    if len(robots) != 2 or robots[0] == robots[1]:
        raise InputError(f"compare two different robots, not {list(robots)}")
    for r in robots:
        if r not in found_robots:
            raise InputError(f"robot `{r}` has no ratings (found: {', '.join(order)})")
    return order, (robots[0], robots[1])


def _scores_by_subject(q: Questionnaire, ratings: Iterable[Rating]) -> Scores:
    by: Scores = {}
    factor_of = {i.id: i.factors for i in q.items}
    for rating in ratings:
        for fid in factor_of[rating.item]:
            by.setdefault((fid, rating.robot, rating.condition), {}).setdefault(
                rating.subject, []
            ).append(rating.score)
    return by


def _per_robot(
    scores: Scores, factor: str, order: list[str], tcs: list[str]
) -> dict[str, dict[str, list[int]]]:
    """Each robot's scores by subject for one factor over the conditions ``tcs``."""
    per_robot: dict[str, dict[str, list[int]]] = {}
    for robot in order:
        subjects: dict[str, list[int]] = {}
        for tc in tcs:
            for s, got in scores.get((factor, robot, tc), {}).items():
                subjects.setdefault(s, []).extend(got)
        if subjects:
            per_robot[robot] = subjects
    return per_robot


def _factor_value(
    q: Questionnaire,
    factor: Factor,
    robot: str,
    cond: str | None,
    subjects: Mapping[str, list[int]],
) -> FactorValue:
    pooled = [x for got in subjects.values() for x in got]
    return FactorValue(
        factor.id, factor.label, robot, cond, _percent(q, pooled), len(pooled), len(subjects)
    )


def _t_test(
    q: Questionnaire,
    kind: TTestKind,
    alpha: float,
    factor: Factor,
    cond: str | None,
    pair: tuple[str, str],
    first: Mapping[str, list[int]],
    second: Mapping[str, list[int]],
) -> TTest:
    """The t-test between the two robots' factor values, subject by subject."""
    statistic, pvalue, df, n = _ttest(
        kind,
        {s: _percent(q, v) for s, v in first.items()},
        {s: _percent(q, v) for s, v in second.items()},
        f"{factor.label} in {cond or 'all conditions'}",
    )
    return TTest(
        factor.id,
        factor.label,
        cond,
        pair,
        (
            _percent(q, [x for v in first.values() for x in v]),
            _percent(q, [x for v in second.values() for x in v]),
        ),
        n,
        kind,
        statistic,
        pvalue,
        df,
        pvalue is not None and pvalue < alpha,
        _cohens_d(kind, {s: _percent(q, v) for s, v in first.items()},
                  {s: _percent(q, v) for s, v in second.items()}),
    )  # fmt: skip


def _cohens_d(
    kind: TTestKind, first: Mapping[str, float], second: Mapping[str, float]
) -> float | None:
    """The t-test's effect size (see :attr:`TTest.cohens_d`)."""
    import statistics  # noqa: PLC0415

    if kind is TTestKind.PAIRED:
        diffs = [first[s] - second[s] for s in first if s in second]
        if len(diffs) < 2 or statistics.stdev(diffs) == 0:
            return None
        return statistics.fmean(diffs) / statistics.stdev(diffs)
    a, b = list(first.values()), list(second.values())
    if len(a) < 2 or len(b) < 2:
        return None
    spread = math.sqrt((statistics.variance(a) + statistics.variance(b)) / 2)
    return None if spread == 0 else (statistics.fmean(a) - statistics.fmean(b)) / spread
