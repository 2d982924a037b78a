"""The emotion experiment of paper 001 §4.2: trial scores, ANOVA, box plots, and rehearsal.

The design is 4 x 4 mixed factorial: the feedback condition (between participants: motion;
motion + face; motion + score; motion + face + score) and the desired behaviour (within:
low, medium, high variance, either pitch or motion), 3 one-minute trials per behaviour.

* :func:`one_way_anova` pools the trials by one factor (the paper's "analysis of variance"
  of each main effect: F(3, 188) = 1.92 gives its p = 0.127 for 192 trials).
* :func:`mixed_anova` is the split-plot two-way ANOVA of the design (participants' mean score
  per behaviour; feedback tested against participants within groups, behaviour and the
  interaction against behaviour x participants within groups).
* :func:`simulate_study` runs the design on the emotion engine's games with simulated
  participants, so a researcher can rehearse the analysis before recruiting anyone.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from empathy_rules.errors import InputError
from empathy_rules.experiments._common import (
    Problems,
    SkippedRow,
    Source,
    Trial,
    finite_or_none,
    natural_key,
    read_csv,
    scipy_stats,
)
from empathy_rules.experiments._tables import ReportFormat, _skipped, _table, note_line

if TYPE_CHECKING:
    from empathy_rules.emotion import OnePlayerRules
    from empathy_rules.knowledge import CompiledRuleSet

__all__ = [
    "DEFAULT_FEEDBACK",
    "AnovaReport",
    "AnovaRow",
    "Trial",
    "box_plots",
    "mixed_anova",
    "one_way_anova",
    "one_way_sums",
    "read_trials",
    "simulate_study",
    "study_report",
]

DEFAULT_FEEDBACK: Mapping[str, float] = {
    "motion": 1.0,
    "motion+face": 0.8,
    "motion+score": 0.85,
    "motion+face+score": 0.7,
}
"""Rehearsal assumption: feedback condition -> factor on the simulated participant's spread.

Richer feedback is modelled as a steadier aim (smaller log-normal spread). This is a guess
for rehearsing the analysis, not a finding of the paper; pass your own mapping.
"""


@dataclass(frozen=True)
class AnovaRow:
    """One effect of an ANOVA table."""

    effect: str
    ss: float
    df: float
    ms: float
    f: float | None
    p: float | None
    error: str | None = None
    eta_squared: float | None = None
    """η² = SS_effect / SS_total (an effect size; None for an error row)."""
    partial_eta_squared: float | None = None
    """Partial η² = SS_effect / (SS_effect + SS_error term)."""


@dataclass(frozen=True)
class AnovaReport:
    """One-way ANOVAs of each factor and the mixed two-way ANOVA, with cell means."""

    one_way: tuple[AnovaRow, ...]
    mixed: tuple[AnovaRow, ...]
    means: Mapping[str, Mapping[str, float]] = field(compare=False)
    trials: int = 0
    participants: int = 0
    skipped: tuple[SkippedRow, ...] = ()
    simulated: bool = False

    def effect(self, name: str, *, design: str = "one-way") -> AnovaRow:
        """The row of one effect (``feedback``, ``behaviour``, ``feedback x behaviour``)."""
        rows = self.one_way if design == "one-way" else self.mixed
        for r in rows:
            if r.effect == name:
                return r
        raise InputError(f"no `{name}` effect in the {design} ANOVA")

    def to_dict(self) -> dict[str, Any]:
        """A JSON-compatible form."""

        def row(r: AnovaRow) -> dict[str, Any]:
            return {"effect": r.effect, "ss": finite_or_none(r.ss), "df": r.df,
                    "ms": finite_or_none(r.ms), "F": r.f, "p": r.p, "error": r.error,
                    "eta_squared": r.eta_squared,
                    "partial_eta_squared": r.partial_eta_squared}  # fmt: skip

        return {
            "simulated": self.simulated,
            "trials": self.trials,
            "participants": self.participants,
            "one_way": [row(r) for r in self.one_way],
            "mixed": [row(r) for r in self.mixed],
            "means": {k: dict(v) for k, v in self.means.items()},
            "skipped": [s.to_dict() for s in self.skipped],
        }

    def render(
        self,
        fmt: str,
        *,
        note: str = "",
        reference: Mapping[str, Mapping[str, float]] | None = None,
    ) -> str:
        """Text, Markdown or CSV tables (see :func:`empathy_rules.experiments.render`);
        ``reference`` holds printed values (effect -> {"F", "p"}) to show beside the one-way
        ANOVA."""
        form = ReportFormat(fmt)
        if form is ReportFormat.CSV:
            headers = [*_HEADERS[:6], "eta_squared", "partial_eta_squared", *_HEADERS[8:]]
            rows = [["one-way", *_cells(r)] for r in self.one_way]
            rows += [["mixed", *_cells(r)] for r in self.mixed]
            said = f"# {note}\n" if note else ""  # constructed or simulated data says so
            return said + _table(["design", *headers], rows, form)
        head = "### " if form is ReportFormat.MARKDOWN else ""
        text = note_line(note, form) + "\n" if note else ""
        text += f"{head}One-way ANOVA per factor ({self.trials} trials pooled)\n\n"
        text += _one_way_table(self.one_way, form, reference)
        text += f"\n{head}Mixed two-way ANOVA ({self.participants} participants; "
        text += "feedback between, behaviour within)\n\n"
        text += _table(_HEADERS, [_cells(r) for r in self.mixed], form)
        text += f"\n{head}Mean score per behaviour and feedback\n\n"
        text += self._means_table(form)
        return text + _skipped(self.skipped, form, group=True)

    def _means_table(self, form: ReportFormat) -> str:
        """The mean score per behaviour (rows) and feedback condition (columns), then overall."""
        feedbacks = sorted(
            {f for v in self.means.values() for f in v if f != "all"}, key=natural_key
        )
        rows = [
            [b, *(f"{v.get(f, math.nan):.2f}" for f in feedbacks), f"{v['all']:.2f}"]
            for b, v in self.means.items()
        ]
        return _table(["behaviour", *feedbacks, "all"], rows, form)


_HEADERS = ("effect", "SS", "df", "MS", "F", "p", "η²", "partial η²", "error term")
"""The columns of an ANOVA table (CSV spells the two effect sizes out)."""


def _cells(r: AnovaRow) -> list[str]:
    """One ANOVA row as the table shows it."""
    return [r.effect, f"{r.ss:.4g}", f"{r.df:g}", f"{r.ms:.4g}",
            "-" if r.f is None else f"{r.f:.3f}", "-" if r.p is None else f"{r.p:.3g}",
            _es(r.eta_squared), _es(r.partial_eta_squared), r.error or ""]  # fmt: skip


def _one_way_table(
    rows: Sequence[AnovaRow],
    form: ReportFormat,
    printed: Mapping[str, Mapping[str, float]] | None,
) -> str:
    """The one-way ANOVA, with the paper's printed F and p beside ours when ``printed``."""
    if not printed:
        return _table(_HEADERS, [_cells(r) for r in rows], form)

    def with_paper(r: AnovaRow) -> list[str]:
        found = printed.get(r.effect)
        if found is None:
            return [*_cells(r), "", ""]
        shown = f"F {found['F']:g}, p {found['p']:g}"
        rounded = "" if r.f is None or r.p is None else f"F {r.f:.2f}, p {r.p:.3f}"
        return [*_cells(r), rounded, shown]

    return _table([*_HEADERS, "rounded as the paper", "paper"], [with_paper(r) for r in rows], form)


_COLUMNS = ("participant", "feedback", "behaviour", "trial", "score")
MAX_SCORE = 1e12
"""Largest magnitude of a trial number or score: sums of squares of larger ones overflow."""


def read_trials(source: Source, *, skip_bad: bool = False) -> tuple[list[Trial], list[SkippedRow]]:
    """Trial scores from CSV (participant, feedback, behaviour, trial, score)."""
    name, rows = read_csv(source, _COLUMNS)
    problems = Problems(skip_bad=skip_bad)
    trials: list[Trial] = []
    group: dict[str, tuple[str, int]] = {}
    seen: dict[tuple[str, str, int], int] = {}
    for line, row in rows:
        if "\0" in row:
            problems.bad(name, line, row["\0"])
            continue
        empty = [c for c in _COLUMNS if not row.get(c)]
        if empty:
            problems.bad(name, line, f"empty {', '.join(empty)}")
            continue
        try:
            number = int(row["trial"])
            score = float(row["score"])
        except ValueError:
            problems.bad(name, line, f"trial `{row['trial']}` / score `{row['score']}` not numbers")
            continue
        if not math.isfinite(score):
            problems.bad(name, line, f"score `{row['score']}` is not finite")
            continue
        if abs(score) > MAX_SCORE or abs(number) > MAX_SCORE:  # 1e200 squared overflows
            problems.bad(name, line, f"trial/score beyond ±{MAX_SCORE:g} (the readable range)")
            continue
        who = row["participant"]
        if who in group and group[who][0] != row["feedback"]:
            problems.bad(
                name,
                line,
                f"participant `{who}` is in feedback group `{group[who][0]}` (line "
                f"{group[who][1]}) and `{row['feedback']}`: feedback is a between factor",
            )
            continue
        key = (who, row["behaviour"], number)
        if key in seen:
            problems.bad(name, line, f"trial {number} of `{who}` in `{key[1]}` appears twice "
                                     f"(first on line {seen[key]})")  # fmt: skip
            continue
        seen[key] = line
        group.setdefault(who, (row["feedback"], line))
        trials.append(Trial(who, row["feedback"], row["behaviour"], number, score))
    if not trials:
        raise InputError(f"{name}: no trials")
    return trials, list(problems.skipped)


def _es(value: float | None) -> str:
    return "-" if value is None else f"{value:.3f}"


def _f_row(effect: str, ss: float, df: float, error_ss: float, error_df: float,
           error: str) -> AnovaRow:  # fmt: skip
    ms = ss / df if df > 0 else math.nan
    ms_error = error_ss / error_df if error_df > 0 else math.nan
    if df <= 0 or error_df <= 0 or not ms_error > 0:
        return AnovaRow(effect, ss, df, ms, None, None, error)
    f = ms / ms_error
    p = float(scipy_stats().f.sf(f, df, error_df))
    partial = ss / (ss + error_ss) if ss + error_ss > 0 else None
    return AnovaRow(effect, ss, df, ms, f, p, error, partial, partial)


def _with_eta_squared(rows: tuple[AnovaRow, ...]) -> tuple[AnovaRow, ...]:
    """η² of each effect row over the table's total sum of squares."""
    total = sum(r.ss for r in rows)
    return tuple(
        dataclasses.replace(r, eta_squared=r.ss / total) if r.f is not None and total > 0 else r
        for r in rows
    )


def one_way_sums(groups: Iterable[Sequence[float]]) -> tuple[float, int, float, int]:
    """(SS between, its df, SS within, its df) of scores in groups (no scipy needed)."""
    listed = [list(g) for g in groups]
    scores = [s for g in listed for s in g]
    grand = sum(scores) / len(scores)
    means = [sum(g) / len(g) for g in listed]
    ss_between = sum(len(g) * (m - grand) ** 2 for g, m in zip(listed, means, strict=True))
    ss_within = sum((s - m) ** 2 for g, m in zip(listed, means, strict=True) for s in g)
    return ss_between, len(listed) - 1, ss_within, len(scores) - len(listed)


def one_way_anova(trials: Sequence[Trial], factor: str) -> tuple[AnovaRow, AnovaRow]:
    """One-way ANOVA of the scores grouped by ``factor`` (``feedback`` or ``behaviour``)."""
    if factor not in ("feedback", "behaviour"):
        raise InputError(f"factor must be feedback or behaviour, not `{factor}`")
    groups: dict[str, list[float]] = {}
    for t in trials:
        groups.setdefault(getattr(t, factor), []).append(t.score)
    if len(groups) < 2:
        raise InputError(f"a one-way ANOVA of {factor} needs two levels or more")
    ss_between, df_b, ss_within, df_w = one_way_sums(groups.values())
    row = _f_row(factor, ss_between, df_b, ss_within, df_w, "residual")
    return row, AnovaRow("residual", ss_within, df_w, ss_within / df_w if df_w else math.nan,
                         None, None)  # fmt: skip


def mixed_anova(trials: Sequence[Trial]) -> tuple[AnovaRow, ...]:
    """Split-plot ANOVA: feedback between participants, behaviour within (trials averaged)."""
    cells: dict[tuple[str, str], list[float]] = {}
    group: dict[str, str] = {}
    for t in trials:
        cells.setdefault((t.participant, t.behaviour), []).append(t.score)
        group[t.participant] = t.feedback
    behaviours = sorted({t.behaviour for t in trials}, key=natural_key)
    feedbacks = sorted(set(group.values()), key=natural_key)
    people = sorted(group, key=natural_key)
    for who in people:
        lacking = [b for b in behaviours if (who, b) not in cells]
        if lacking:
            raise InputError(
                f"participant `{who}` has no trial in {', '.join(lacking)}: a mixed ANOVA "
                "needs every participant in every behaviour"
            )
    y = {(p, b): sum(v) / len(v) for (p, b), v in cells.items()}
    a, b_levels, n_people = len(feedbacks), len(behaviours), len(people)
    members = {f: [p for p in people if group[p] == f] for f in feedbacks}
    if a < 2 or b_levels < 2 or any(len(m) < 1 for m in members.values()):
        raise InputError("a mixed ANOVA needs two feedback groups and two behaviours or more")
    grand = sum(y.values()) / len(y)
    person = {p: sum(y[(p, k)] for k in behaviours) / b_levels for p in people}
    group_mean = {f: sum(person[p] for p in m) / len(m) for f, m in members.items()}
    level = {k: sum(y[(p, k)] for p in people) / n_people for k in behaviours}
    cell = {(f, k): sum(y[(p, k)] for p in m) / len(m) for f, m in members.items()
            for k in behaviours}  # fmt: skip
    ss_total = sum((v - grand) ** 2 for v in y.values())
    ss_a = b_levels * sum(len(m) * (group_mean[f] - grand) ** 2 for f, m in members.items())
    ss_sa = b_levels * sum((person[p] - group_mean[group[p]]) ** 2 for p in people)
    ss_b = n_people * sum((level[k] - grand) ** 2 for k in behaviours)
    ss_cells = sum(len(m) * (cell[(f, k)] - grand) ** 2 for f, m in members.items()
                   for k in behaviours)  # fmt: skip
    ss_ab = ss_cells - ss_a - ss_b
    ss_bsa = ss_total - ss_a - ss_sa - ss_b - ss_ab
    df_a, df_sa = a - 1, n_people - a
    df_b, df_ab, df_bsa = b_levels - 1, (a - 1) * (b_levels - 1), (n_people - a) * (b_levels - 1)
    within = "behaviour x participants(feedback)"
    return _with_eta_squared((
        _f_row("feedback", ss_a, df_a, ss_sa, df_sa, "participants(feedback)"),
        AnovaRow(
            "participants(feedback)", ss_sa, df_sa, ss_sa / df_sa if df_sa else math.nan, None, None
        ),
        _f_row("behaviour", ss_b, df_b, ss_bsa, df_bsa, within),
        _f_row("feedback x behaviour", ss_ab, df_ab, ss_bsa, df_bsa, within),
        AnovaRow(within, ss_bsa, df_bsa, ss_bsa / df_bsa if df_bsa else math.nan, None, None),
    ))  # fmt: skip


def study_report(
    trials: Sequence[Trial], *, skipped: Iterable[SkippedRow] = (), simulated: bool = False
) -> AnovaReport:
    """Both ANOVAs and the mean score per behaviour and feedback condition."""
    if not trials:
        raise InputError("no trials to analyse")
    pooled = (*one_way_anova(trials, "feedback"), *one_way_anova(trials, "behaviour"))
    one = tuple(r for r in pooled if r.effect != "residual") + tuple(
        replace(r, effect=f"residual ({f})")
        for r, f in ((pooled[1], "feedback"), (pooled[3], "behaviour"))
    )
    means: dict[str, dict[str, float]] = {}
    for b in sorted({t.behaviour for t in trials}, key=natural_key):
        rows = [t for t in trials if t.behaviour == b]
        means[b] = {"all": sum(t.score for t in rows) / len(rows)}
        for f in sorted({t.feedback for t in rows}, key=natural_key):
            scores = [t.score for t in rows if t.feedback == f]
            means[b][f] = sum(scores) / len(scores)
    return AnovaReport(
        one_way=one,
        mixed=mixed_anova(trials),
        means=means,
        trials=len(trials),
        participants=len({t.participant for t in trials}),
        skipped=tuple(skipped),
        simulated=simulated,
    )


def simulate_study(
    kb: CompiledRuleSet,
    *,
    participants: int = 16,
    trials_per_behaviour: int = 3,
    seconds: float | None = None,
    feedback: Mapping[str, float] = DEFAULT_FEEDBACK,
    behaviours: Sequence[str] | None = None,
    game: str = "one-player",
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
    learner: str | None = None,
    conditions: Sequence[str] | None = None,
) -> list[Trial]:
    """Run the 4 x 4 design on simulated participants (paper 001 §4.2) and return the scores.

    With ``learner`` (an ``emotion-participants`` entry, e.g. ``"default"``) the participants
    learn from the feedback their condition shows (``conditions``: default all of the
    learner's), see :mod:`empathy_rules.experiments._learning`; ``feedback`` is then unused.
    Without it they aim at each behaviour's bands from the start, as follows.

    Participants are dealt round-robin to the feedback groups; each plays
    ``trials_per_behaviour`` one-player trials per behaviour, behaviours in a seeded random
    order. ``feedback`` maps each condition to a factor on the participant's spread
    (:data:`DEFAULT_FEEDBACK` is a rehearsal assumption). Same seed, same scores.
    """
    _check_design(participants, trials_per_behaviour, seed)
    if learner is not None:
        from empathy_rules.experiments._learning import design, learning_study  # noqa: PLC0415

        plan = design(kb, learner=learner, participants=participants, seconds=seconds,
                      trials_per_behaviour=trials_per_behaviour, conditions=conditions,
                      behaviours=behaviours, game=game, seed=seed)  # fmt: skip
        return learning_study(kb, plan, progress=progress)
    if not feedback or any(not (isinstance(v, int | float) and v > 0) for v in feedback.values()):
        raise InputError("feedback maps each condition to a positive spread factor")
    rules = _one_player_rules(kb, game, seconds)
    known = kb.section("emotion-behaviours")
    names = list(behaviours) if behaviours is not None else sorted(known, key=natural_key)
    for name in names:
        if name not in known:
            raise InputError(f"unknown behaviour `{name}` (the rule set has {', '.join(known)})")
    return _play_design(kb, rules, names, participants, trials_per_behaviour, feedback, seed,
                        progress)  # fmt: skip


def _one_player_rules(kb: CompiledRuleSet, game: str, seconds: float | None) -> OnePlayerRules:
    """The rule set's one-player ``game``, its trials ``seconds`` long when given."""
    from empathy_rules.emotion import OnePlayerRules  # noqa: PLC0415 - numpy, on first use

    rules: OnePlayerRules | None = kb.section("emotion-games").get(game)
    if not isinstance(rules, OnePlayerRules):
        raise InputError(f"`{game}` is not a one-player game of the rule set")
    if seconds is not None:
        if not seconds > 0:
            raise InputError(f"seconds must be positive, not {seconds}")
        rules = replace(rules, seconds=float(seconds))
    return rules


def _play_design(
    kb: CompiledRuleSet,
    rules: OnePlayerRules,
    names: Sequence[str],
    participants: int,
    trials_per_behaviour: int,
    feedback: Mapping[str, float],
    seed: int,
    progress: Callable[[int, int], None] | None,
) -> list[Trial]:
    """Every participant's trials: groups dealt round-robin, behaviours in a seeded order."""
    import random  # noqa: PLC0415

    from empathy_rules.emotion import StochasticParticipant, play_one_player  # noqa: PLC0415

    known = kb.section("emotion-behaviours")
    model = kb.section("emotion-models")[rules.model]
    trees = kb.section("decision-trees")
    conditions = list(feedback)
    order_rng = random.Random(seed)
    total = participants * len(names) * trials_per_behaviour
    done = 0
    out: list[Trial] = []
    for i in range(participants):
        who = f"P{i + 1:02d}"
        condition = conditions[i % len(conditions)]
        order = list(names)
        order_rng.shuffle(order)
        for name in order:
            behaviour = known[name]
            spec = model.with_tree(trees[behaviour.tree])
            profile = replace(
                behaviour.participant, spread=behaviour.participant.spread * feedback[condition]
            )
            for k in range(1, trials_per_behaviour + 1):
                player = StochasticParticipant(profile, seed=seed * 1_000_003 + done)
                trial = play_one_player(spec, rules, player)
                out.append(Trial(who, condition, name, k, float(trial.score)))
                done += 1
                if progress is not None:
                    progress(done, total)
    return out


def _check_design(participants: int, trials_per_behaviour: int, seed: int) -> None:
    """The study's size and seed are whole numbers in range, or :class:`InputError`."""
    if isinstance(participants, bool) or not isinstance(participants, int) or participants < 2:
        raise InputError(f"participants must be a whole number >= 2, not {participants!r}")
    if not isinstance(trials_per_behaviour, int) or trials_per_behaviour < 1:
        raise InputError(f"trials_per_behaviour must be >= 1, not {trials_per_behaviour!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed must be a whole number >= 0, not {seed!r}")


def box_plots(
    report_trials: Sequence[Trial],
    folder: str | os.PathLike[str],
    *,
    detail: str | None = None,
    source: str = "",
) -> list[Path]:
    """Figures 5-7 as PNGs in ``folder``: score by behaviour; by feedback per behaviour; and
    each participant's trials in the ``detail`` behaviour, one panel per feedback condition
    (default: the behaviour with the lowest mean score, as the paper's Figure 7 shows its
    hardest, medium variance). ``source`` (e.g. "simulated participants") ends each title."""
    tail = f"\n{source}" if source else ""
    from empathy_rules.experiments._plots import _folder, _pyplot  # noqa: PLC0415 - matplotlib

    plt = _pyplot()
    target = _folder(folder)
    behaviours = sorted({t.behaviour for t in report_trials}, key=natural_key)
    feedbacks = list(dict.fromkeys(t.feedback for t in report_trials))
    paths: list[Path] = []
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.boxplot([[t.score for t in report_trials if t.behaviour == b] for b in behaviours])
    ax.set_xticks(range(1, len(behaviours) + 1), behaviours)
    ax.set_xlabel("desired behaviour")
    ax.set_ylabel("score")
    ax.set_title("Score by desired behaviour (paper 001, Figure 5)" + tail, fontsize="medium")
    fig.tight_layout()
    paths.append(target / "figure-5-score-by-behaviour.png")
    fig.savefig(paths[-1], dpi=100)
    plt.close(fig)
    fig, axes = plt.subplots(1, len(behaviours), figsize=(3 * len(behaviours), 4), sharey=True,
                             squeeze=False)  # fmt: skip
    for ax, b in zip(axes[0], behaviours, strict=True):
        ax.boxplot([[t.score for t in report_trials if t.behaviour == b and t.feedback == f]
                    or [math.nan] for f in feedbacks])  # fmt: skip
        ax.set_xticks(range(1, len(feedbacks) + 1), feedbacks, rotation=45, ha="right")
        ax.set_title(b)
    axes[0][0].set_ylabel("score")
    fig.suptitle("Score by feedback within each behaviour (paper 001, Figure 6)" + tail)
    fig.tight_layout()
    paths.append(target / "figure-6-score-by-feedback.png")
    fig.savefig(paths[-1], dpi=100)
    plt.close(fig)
    paths.append(_participant_plot(plt, report_trials, behaviours, feedbacks, target, detail, tail))
    return paths


def _participant_plot(
    plt: Any,
    trials: Sequence[Trial],
    behaviours: Sequence[str],
    feedbacks: Sequence[str],
    target: Path,
    detail: str | None,
    tail: str = "",
) -> Path:
    """Figure 7: each participant's score per trial in one behaviour, a panel per feedback."""
    if detail is None:
        scores = {b: [t.score for t in trials if t.behaviour == b] for b in behaviours}
        detail = min(behaviours, key=lambda b: (sum(scores[b]) / len(scores[b]), natural_key(b)))
    elif detail not in behaviours:
        raise InputError(f"no trials in behaviour `{detail}` (behaviours: {', '.join(behaviours)})")
    columns = math.ceil(math.sqrt(len(feedbacks)))
    rows = math.ceil(len(feedbacks) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(4 * columns, 3 * rows), sharey=True,
                             squeeze=False)  # fmt: skip
    numbers = sorted({t.trial for t in trials if t.behaviour == detail})
    for ax, f in zip(axes.flat, feedbacks, strict=False):
        chosen = [t for t in trials if t.behaviour == detail and t.feedback == f]
        ax.set_xticks(numbers)
        for who in sorted({t.participant for t in chosen}, key=natural_key):
            mine = sorted((t.trial, t.score) for t in chosen if t.participant == who)
            ax.plot([n for n, _ in mine], [v for _, v in mine], marker="o", label=who)
        ax.set_title(f)
        ax.set_xlabel("trial")
        ax.legend(fontsize="small")
    for ax in axes.flat[len(feedbacks) :]:
        ax.set_visible(False)
    for row in axes:
        row[0].set_ylabel("score")
    fig.suptitle(f"Each participant's trials, {detail} (paper 001, Figure 7){tail}")
    fig.tight_layout()
    path = target / f"figure-7-{detail}-by-participant.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
