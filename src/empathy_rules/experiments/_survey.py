"""Paper 001's closing survey: a ``survey`` kind, its responses and their analysis.

"We also performed a survey asking which was the hardest and which was the easiest condition.
The survey also asked which type of feedback was the most useful, and what feedback would they
like to see." Each question offers the survey's conditions or feedback channels (or its own
options); the analysis counts the answers per feedback group, tests the most named answer
against chance (exact binomial), the groups against each other (chi-square of independence)
and, for the paper's face claim, having the face against naming it (Fisher's exact test).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from empathy_rules.diagnostics import SourceLocation
from empathy_rules.errors import InputError
from empathy_rules.experiments._common import Problems, SkippedRow, Source, read_csv, scipy_stats
from empathy_rules.experiments._tables import ReportFormat, _skipped, _table
from empathy_rules.knowledge import CompileContext, Document

__all__ = [
    "SECTION",
    "Survey",
    "SurveyQuestion",
    "SurveyReport",
    "analyse_survey",
    "compile_surveys",
    "read_survey",
]

SECTION = "surveys"


@dataclass(frozen=True)
class SurveyQuestion:
    """One question: its text, the answers it offers, whether several may be given."""

    id: str
    text: str
    options: tuple[str, ...]
    multiple: bool = False


@dataclass(frozen=True)
class Survey:
    """A survey: the feedback groups it is given to and its questions."""

    name: str
    groups: tuple[str, ...]
    questions: tuple[SurveyQuestion, ...]
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)

    def question(self, qid: str) -> SurveyQuestion:
        """The question ``qid`` or an InputError naming the survey's questions."""
        for q in self.questions:
            if q.id == qid:
                return q
        raise InputError(
            f"survey `{self.name}` has no question `{qid}` ("
            + ", ".join(q.id for q in self.questions)
            + ")"
        )


def compile_surveys(doc: Document, ctx: CompileContext) -> None:
    """Define each survey of a ``survey`` document (E721: a question's options unresolved)."""
    for name, body in doc.data.get("surveys", {}).items():
        lists = {"conditions": tuple(body.get("conditions", ())),
                 "channels": tuple(body.get("channels", ()))}  # fmt: skip
        questions: list[SurveyQuestion] = []
        ok = True
        for qid, raw in body["questions"].items():
            options = raw["options"]
            if isinstance(options, str):
                if not lists.get(options):
                    ctx.error("E721", f"survey `{name}`: question `{qid}` offers the survey's "
                              f"{options}, but the survey lists none",
                              doc.loc("surveys", name, "questions", qid, "options"),
                              hint=f"add `{options}: [...]` to the survey")  # fmt: skip
                    ok = False
                    continue
                options = lists[options]
            questions.append(SurveyQuestion(qid, str(raw["text"]), tuple(map(str, options)),
                                            bool(raw.get("multiple", False))))  # fmt: skip
        if not ok:
            continue
        survey = Survey(name, tuple(body["groups"]), tuple(questions),
                        str(body.get("description", "")), doc.key_loc("surveys", name))  # fmt: skip
        ctx.define(SECTION, name, survey, doc.key_loc("surveys", name),
                   override=bool(body.get("override")), what="survey")  # fmt: skip


@dataclass(frozen=True)
class SurveyAnswer:
    """One answer of one participant (a multiple-choice question has one row per choice)."""

    participant: str
    group: str
    question: str
    answer: str


def read_survey(
    source: Source, survey: Survey, *, skip_bad: bool = False
) -> tuple[list[SurveyAnswer], list[SkippedRow]]:
    """Answers from CSV (participant, feedback, question, answer), checked against ``survey``."""
    name, rows = read_csv(source, ("participant", "feedback", "question", "answer"))
    problems = Problems(skip_bad=skip_bad)
    answers: list[SurveyAnswer] = []
    seen: dict[tuple[str, str], int] = {}
    for line, row in rows:
        if "\0" in row:
            problems.bad(name, line, row["\0"])
            continue
        problem = _problem(survey, row, seen)
        if problem:
            problems.bad(name, line, problem)
            continue
        seen[(row["participant"], row["question"])] = line
        answers.append(SurveyAnswer(row["participant"], row["feedback"], row["question"],
                                    row["answer"]))  # fmt: skip
    if not answers:
        raise InputError(f"{name}: no answers")
    return answers, list(problems.skipped)


def _problem(survey: Survey, row: Mapping[str, str], seen: Mapping[tuple[str, str], int]) -> str:
    empty = [c for c in ("participant", "feedback", "question", "answer") if not row.get(c)]
    if empty:
        return f"empty {', '.join(empty)}"
    if row["feedback"] not in survey.groups:
        return f"feedback `{row['feedback']}` is not one of {', '.join(survey.groups)}"
    try:
        question = survey.question(row["question"])
    except InputError as exc:
        return str(exc)
    if row["answer"] not in question.options:
        return (
            f"`{row['answer']}` is not an answer to `{question.id}` ({', '.join(question.options)})"
        )
    key = (row["participant"], question.id)
    if key in seen and not question.multiple:
        return f"`{key[0]}` answers `{key[1]}` twice (first on line {seen[key]})"
    return ""


@dataclass(frozen=True)
class QuestionResult:
    """The counts of one question, overall and per group, with their tests."""

    question: SurveyQuestion
    counts: Mapping[str, Mapping[str, int]]
    """group -> answer -> count (and ``"all"``)."""
    respondents: int
    mode: str
    mode_p: float | None
    """Exact binomial test: the most named answer against chance (1 / options)."""
    chi2: float | None
    chi2_p: float | None
    """Chi-square test of independence, groups x answers (None when a margin is empty)."""


@dataclass(frozen=True)
class SurveyReport:
    """Per question: counts per group, tests; and the face claim as a 2 x 2 exact test."""

    survey: str
    results: tuple[QuestionResult, ...]
    face: Mapping[str, Any] | None
    skipped: tuple[SkippedRow, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """A JSON-compatible form."""
        return {
            "survey": self.survey,
            "questions": [
                {
                    "id": r.question.id,
                    "text": r.question.text,
                    "respondents": r.respondents,
                    "counts": {g: dict(c) for g, c in r.counts.items()},
                    "mode": r.mode,
                    "mode_p": r.mode_p,
                    "chi2": r.chi2,
                    "chi2_p": r.chi2_p,
                }
                for r in self.results
            ],
            "face": dict(self.face) if self.face else None,
            "skipped": [s.to_dict() for s in self.skipped],
        }

    def render(self, fmt: str, note: str = "") -> str:
        """Text, Markdown or CSV tables of the counts and tests."""
        form = ReportFormat(fmt)
        if form is ReportFormat.CSV:
            rows = [[r.question.id, g, a, str(n)] for r in self.results
                    for g, c in r.counts.items() for a, n in c.items()]  # fmt: skip
            text = f"# {note}\n" if note else ""
            return text + _table(["question", "group", "answer", "count"], rows, form)
        md = form is ReportFormat.MARKDOWN
        text = (f"_{note}_\n\n" if md else f"({note})\n\n") if note else ""
        for r in self.results:
            text += f"{'### ' if md else ''}{r.question.id}: {r.question.text}\n\n"
            groups = [g for g in r.counts if g != "all"] + ["all"]
            rows = [[a, *(str(r.counts[g].get(a, 0)) for g in groups)] for a in r.question.options]
            text += _table(["answer", *groups], rows, form)
            text += (
                f"\nmost named: {r.mode} (exact binomial vs chance p = {_p(r.mode_p)}); groups "
                f"x answers chi-square = {_num(r.chi2)}, p = {_p(r.chi2_p)}\n\n"
            )
        if self.face:
            f, u, w = self.face, self.face["most_useful"], self.face["would_like"]
            text += (f"face claim (Fisher's exact tests, with / without the face): named it the "
                     f"most useful {u['with_face']}/{f['with_face']} vs {u['without_face']}/"
                     f"{f['without_face']}, p = {_p(u['p'])}; asked for it {w['with_face']}/"
                     f"{f['with_face']} vs {w['without_face']}/{f['without_face']}, "
                     f"p = {_p(w['p'])}\n")  # fmt: skip
        return text + _skipped(self.skipped, form, group=True)


def _p(p: float | None) -> str:
    return "-" if p is None else f"{p:.3g}"


def _num(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"


def _counts(q: SurveyQuestion, answers: Sequence[SurveyAnswer], groups: Sequence[str]) -> Any:
    counts: dict[str, dict[str, int]] = {g: {} for g in [*groups, "all"]}
    for a in answers:
        if a.question == q.id:
            for g in (a.group, "all"):
                counts[g][a.answer] = counts[g].get(a.answer, 0) + 1
    return counts


def _question(q: SurveyQuestion, answers: Sequence[SurveyAnswer], groups: Sequence[str]) -> Any:
    stats = scipy_stats()
    counts = _counts(q, answers, groups)
    people = len({a.participant for a in answers if a.question == q.id})
    total = counts["all"]
    mode = max(q.options, key=lambda o: (total.get(o, 0), -q.options.index(o)))
    n = sum(total.values())
    mode_p = None
    if n and not q.multiple:
        mode_p = float(stats.binomtest(total.get(mode, 0), n, 1 / len(q.options),
                                       alternative="greater").pvalue)  # fmt: skip
    used = [o for o in q.options if total.get(o, 0)]
    present = [g for g in groups if counts[g]]
    chi2 = chi2_p = None
    if len(used) > 1 and len(present) > 1:
        table = [[counts[g].get(o, 0) for o in used] for g in present]
        result = stats.chi2_contingency(table)
        chi2, chi2_p = float(result[0]), float(result[1])
        if not math.isfinite(chi2):
            chi2 = chi2_p = None
    return QuestionResult(q, counts, people, mode, mode_p, chi2, chi2_p)


def _face(survey: Survey, answers: Sequence[SurveyAnswer]) -> dict[str, Any] | None:
    """The paper's claim, two 2 x 2 Fisher's exact tests over the groups with and without the
    face: who named it the most useful, and who asked for it."""
    ids = {q.id for q in survey.questions}
    if not {"most_useful", "would_like"} <= ids:
        return None
    group = {a.participant: a.group for a in answers}
    has = {p for p, g in group.items() if "face" in g.split("+")}
    lacks = set(group) - has
    out: dict[str, Any] = {"with_face": len(has), "without_face": len(lacks)}
    for qid in ("most_useful", "would_like"):
        named = {a.participant for a in answers if a.question == qid and a.answer == "face"}
        a, b = len(named & has), len(named & lacks)
        table = [[a, len(has) - a], [b, len(lacks) - b]]
        p = float(scipy_stats().fisher_exact(table)[1]) if has and lacks else None
        out[qid] = {"with_face": a, "without_face": b, "p": p}
    return out


def analyse_survey(
    answers: Sequence[SurveyAnswer], survey: Survey, *, skipped: Sequence[SkippedRow] = ()
) -> SurveyReport:
    """Counts per group and question, the exact and chi-square tests, the face claim."""
    if not answers:
        raise InputError("no survey answers to analyse")
    groups = [g for g in survey.groups if any(a.group == g for a in answers)]
    results = tuple(_question(q, answers, groups) for q in survey.questions)
    return SurveyReport(survey.name, results, _face(survey, answers), tuple(skipped))


def plot_survey(report: SurveyReport, folder: Any, *, source: str = "") -> list[Any]:
    """One bar chart per question (answers per feedback group) as PNGs in ``folder``;
    ``source`` (e.g. "constructed example data") ends each title."""
    from empathy_rules.experiments._plots import _folder, _pyplot  # noqa: PLC0415 - matplotlib

    plt = _pyplot()
    target = _folder(folder)
    paths = []
    for r in report.results:
        groups = [g for g in r.counts if g != "all"]
        fig, ax = plt.subplots(figsize=(7, 4))
        width = 0.8 / max(len(groups), 1)
        for k, group in enumerate(groups):
            xs = [x + (k - (len(groups) - 1) / 2) * width for x in range(len(r.question.options))]
            ax.bar(xs, [r.counts[group].get(o, 0) for o in r.question.options], width,
                   label=group)  # fmt: skip
        ax.set_xticks(range(len(r.question.options)), r.question.options)
        ax.set_ylabel("participants")
        ax.set_title(f"{report.survey}: {r.question.text}" + (f"\n{source}" if source else ""),
                     fontsize="medium")  # fmt: skip
        ax.legend(fontsize="small")
        fig.tight_layout()
        paths.append(target / f"survey-{r.question.id}.png")
        fig.savefig(paths[-1], dpi=100)
        plt.close(fig)
    return paths
