"""A constructed trial-score data set for paper 001 §4.2: built to its ANOVA, not its raw data.

The paper reports, for 16 participants × 12 one-minute trials (192 scores): feedback
condition F = 1.92, p = 0.127; desired behaviour F = 8.86, p = 0.003; medium variance the
hardest behaviour, low variance and "either pitch or motion" the easiest (Figures 5-6). The
scores built here are integers a one-player game could give (0 to 1,800: at most +3 per step,
10 steps/s) whose one-way ANOVAs per factor give F(3, 188) = 1.92 and 8.86 to the printed
digits, and the paper's p = 0.127 for feedback; no data set can give 0.003 with
F = 8.86 on (3, 188) degrees of freedom (that p is about 1.6e-5), which the report shows
beside the paper's figure. The bundled ``paper-001/trials.csv`` is this function's output (a
test keeps it in step).

Construction: score = base + a(feedback) + c(behaviour) + e. The residual e is seeded noise
with its mean removed in every feedback group and every behaviour, so the three parts are
orthogonal and the sums of squares add; the effect sizes then follow from the two F values
by a 2 × 2 linear system.
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from typing import Any

from empathy_rules.experiments._construct import to_csv
from empathy_rules.experiments._study import DEFAULT_FEEDBACK, one_way_sums

__all__ = [
    "PAPER_001_ANOVA",
    "STUDY_COLUMNS",
    "construct_study",
    "one_way_f",
    "study_example_files",
]

PAPER_001_ANOVA: Mapping[str, Mapping[str, float]] = {
    "feedback": {"F": 1.92, "p": 0.127},
    "behaviour": {"F": 8.86, "p": 0.003},
}
"""The paper's "analysis of variance" of each main effect: effect -> {"F", "p"}, as printed."""

STUDY_COLUMNS = ("participant", "feedback", "behaviour", "trial", "score")

FEEDBACK = tuple(DEFAULT_FEEDBACK)  # the rehearsal's four conditions, in its order
MAX_SCORE = 1800  # a one-minute trial at 10 steps/s and at most +3 a step
BEHAVIOURS = ("low", "medium", "high", "either")
PARTICIPANTS = 16
TRIALS = 3
BASE = 1300.0
NOISE_SD = 160.0
SEED = 1

# the shapes of the effects (scaled to the F values): medium hardest, low and either easiest
_BEHAVIOUR_SHAPE = {"low": 1.0, "medium": -1.7, "high": -0.2, "either": 0.9}
_FEEDBACK_SHAPE = {"motion": -1.0, "motion+face": 0.5, "motion+score": -0.3,
                   "motion+face+score": 0.8}  # fmt: skip


def _centred(shape: Mapping[str, float]) -> dict[str, float]:
    mean = sum(shape.values()) / len(shape)
    return {k: v - mean for k, v in shape.items()}


F_FEEDBACK = 1.923
"""The F built for feedback: it prints as the paper's 1.92 and its p as 0.127 (F = 1.920
itself gives p = 0.1278; F in [1.9218, 1.925) prints as both)."""

F_BEHAVIOUR = 8.86
_TOLERANCE = 2e-4
_MOVES = 200


def construct_study(
    f_feedback: float = F_FEEDBACK, f_behaviour: float = F_BEHAVIOUR
) -> list[dict[str, Any]]:
    """192 trial rows (participant, feedback, behaviour, trial, score) with these one-way F
    values to within 0.001.

    Rounding the scores to whole points moves each F by a few thousandths; single scores,
    one per feedback x behaviour cell, are then moved by one point at a time while that brings
    both F values closer (each move shifts an F by well under 0.001).
    """

    def error(rows: Sequence[Mapping[str, Any]]) -> float:
        return max(
            abs(one_way_f(rows, "feedback") - f_feedback),
            abs(one_way_f(rows, "behaviour") - f_behaviour),
        )

    best = _build(f_feedback, f_behaviour)
    first_of_cell: dict[tuple[str, str], int] = {}
    for index, row in enumerate(best):
        first_of_cell.setdefault((row["feedback"], row["behaviour"]), index)
    current = error(best)
    for _ in range(_MOVES):
        if current < _TOLERANCE:
            break
        moves: list[tuple[float, int, int]] = []
        for index in first_of_cell.values():
            for step in (1, -1):
                score = best[index]["score"] + step
                if 0 <= score <= MAX_SCORE:
                    best[index]["score"] = score
                    moves.append((error(best), index, step))
                    best[index]["score"] = score - step
        if min(moves)[0] >= current:
            break
        current, index, step = min(moves)
        best[index]["score"] += step
    return best


def one_way_f(rows: Sequence[Mapping[str, Any]], factor: str) -> float:
    """The one-way ANOVA F of the rows' scores grouped by ``factor`` (no scipy needed)."""
    groups: dict[str, list[float]] = {}
    for row in rows:
        groups.setdefault(str(row[factor]), []).append(float(row["score"]))
    between, df_between, within, df_within = one_way_sums(groups.values())
    return (between / df_between) / (within / df_within)


def _build(f_feedback: float, f_behaviour: float) -> list[dict[str, Any]]:
    people = [f"P{i + 1:02d}" for i in range(PARTICIPANTS)]
    group = {p: FEEDBACK[i % len(FEEDBACK)] for i, p in enumerate(people)}
    rng = random.Random(SEED)
    noise = {(p, b, t): rng.gauss(0.0, 1.0) for p in people for b in BEHAVIOURS
             for t in range(1, TRIALS + 1)}  # fmt: skip
    for level, key in ((FEEDBACK, lambda k: group[k[0]]), (BEHAVIOURS, lambda k: k[1])):
        for name in level:
            cells = [k for k in noise if key(k) == name]
            mean = sum(noise[k] for k in cells) / len(cells)
            for k in cells:
                noise[k] -= mean
    n = len(noise)
    scale = NOISE_SD / math.sqrt(sum(v * v for v in noise.values()) / (n - 1))
    noise = {k: v * scale for k, v in noise.items()}
    ss_e = sum(v * v for v in noise.values())
    # F_f = (SS_f / 3) / ((SS_b + SS_e) / 188) and likewise for F_b: solve for SS_f, SS_b
    ratio = (n - len(FEEDBACK)) / (len(FEEDBACK) - 1)
    det = ratio * ratio - f_feedback * f_behaviour
    ss_f = ss_e * (ratio * f_feedback + f_feedback * f_behaviour) / det
    ss_b = ss_e * (ratio * f_behaviour + f_feedback * f_behaviour) / det
    per_level = n / len(FEEDBACK)  # 48 trials in each feedback group and each behaviour
    a = _centred(_FEEDBACK_SHAPE)
    c = _centred(_BEHAVIOUR_SHAPE)
    a_scale = math.sqrt(ss_f / (per_level * sum(v * v for v in a.values())))
    c_scale = math.sqrt(ss_b / (per_level * sum(v * v for v in c.values())))
    rows: list[dict[str, Any]] = []
    for p in people:
        for b in BEHAVIOURS:
            for t in range(1, TRIALS + 1):
                value = BASE + a_scale * a[group[p]] + c_scale * c[b] + noise[(p, b, t)]
                score = min(MAX_SCORE, max(0, round(value)))
                rows.append({"participant": p, "feedback": group[p], "behaviour": b,
                             "trial": t, "score": score})  # fmt: skip
    return rows


def study_example_files(rows: Sequence[dict[str, Any]] | None = None) -> dict[str, str]:
    """The bundled ``paper-001`` example files (relative path -> text), built afresh."""
    return {"trials.csv": to_csv(construct_study() if rows is None else rows, STUDY_COLUMNS)}
