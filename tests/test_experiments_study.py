"""The emotion experiment of paper 001 §4.2: trial records, ANOVA, box plots, rehearsal."""

from __future__ import annotations

import io
import random
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

import empathy_rules as er
from empathy_rules.experiments import (
    Trial,
    box_plots,
    mixed_anova,
    one_way_anova,
    read_trials,
    render,
    simulate_study,
    study_report,
)

FEEDBACK = ("motion", "face", "score", "both")
BEHAVIOURS = ("low", "medium", "high", "either")


def _design(seed: int, per_group: int = 2, trials: int = 3) -> list[Trial]:
    rng = random.Random(seed)
    out = []
    for g, f in enumerate(FEEDBACK):
        for i in range(per_group):
            who = f"{f}-{i}"
            skill = rng.gauss(0, 20)
            for b, behaviour in enumerate(BEHAVIOURS):
                for k in range(1, trials + 1):
                    score = 300 + 10 * g - 40 * b + skill + rng.gauss(0, 15)
                    out.append(Trial(who, f, behaviour, k, score))
    return out


def test_one_way_is_scipys_f_oneway() -> None:
    trials = _design(1)
    for factor in ("feedback", "behaviour"):
        row, residual = one_way_anova(trials, factor)
        groups = [[t.score for t in trials if getattr(t, factor) == g] for g in
                  (FEEDBACK if factor == "feedback" else BEHAVIOURS)]  # fmt: skip
        expected = stats.f_oneway(*groups)
        assert row.f == pytest.approx(expected.statistic)
        assert row.p == pytest.approx(expected.pvalue)
        assert (row.df, residual.df) == (3, len(trials) - 4)


def test_paper_main_effect_p_from_f() -> None:
    # F(3, 188) = 1.92 for 192 pooled trials gives the paper's p = 0.127
    assert stats.f.sf(1.92, 3, 188) == pytest.approx(0.127, abs=0.001)


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 10_000), st.integers(2, 4))
def test_mixed_anova_decomposes_and_matches_subject_means(seed: int, per_group: int) -> None:
    trials = _design(seed, per_group)
    rows = {r.effect: r for r in mixed_anova(trials)}
    cells: dict[tuple[str, str], list[float]] = {}
    for t in trials:
        cells.setdefault((t.participant, t.behaviour), []).append(t.score)
    y = [sum(v) / len(v) for v in cells.values()]
    grand = sum(y) / len(y)
    total = sum((v - grand) ** 2 for v in y)
    assert sum(r.ss for r in rows.values()) == pytest.approx(total)
    people = len({t.participant for t in trials})
    assert sum(r.df for r in rows.values()) == people * 4 - 1
    # the between-participants test equals a one-way ANOVA of the participants' means
    means: dict[str, float] = {}
    for (p, _), scores in cells.items():
        means[p] = means.get(p, 0.0) + sum(scores) / len(scores) / 4
    groups = [[m for p, m in means.items() if p.startswith(f"{f}-")] for f in FEEDBACK]
    expected = stats.f_oneway(*groups)
    assert rows["feedback"].f == pytest.approx(expected.statistic)
    assert rows["feedback"].p == pytest.approx(expected.pvalue)
    assert rows["behaviour"].f is not None and rows["behaviour"].f > 0


def test_mixed_anova_needs_complete_participants() -> None:
    trials = [t for t in _design(2) if not (t.participant == "face-1" and t.behaviour == "high")]
    with pytest.raises(er.InputError, match="`face-1` has no trial in high"):
        mixed_anova(trials)


def test_read_trials_and_bad_rows(tmp_path: Path) -> None:
    text = "participant,feedback,behaviour,trial,score\nP1,motion,low,1,10\nP1,face,low,2,12\n"
    stream = io.StringIO(text)
    stream.name = "trials.csv"
    with pytest.raises(er.InputError, match=r"trials\.csv:3: participant `P1` is in feedback"):
        read_trials(stream)
    trials, skipped = read_trials(io.StringIO(text + "P2,face,low,1,nan\n"), skip_bad=True)
    assert len(trials) == 1 and len(skipped) == 2
    with pytest.raises(er.InputError, match="appears twice"):
        read_trials(io.StringIO(text.replace("face,low,2", "motion,low,1")))


def test_report_renders_and_plots(tmp_path: Path) -> None:
    trials = _design(3)
    report = study_report(trials)
    text = render(report, "text")
    assert "Mixed two-way ANOVA (8 participants" in text
    assert "feedback x behaviour" in text
    assert render(report, "csv").startswith(
        "design,effect,SS,df,MS,F,p,eta_squared,partial_eta_squared,error term\n"
    )
    assert '"mixed"' in render(report, "json")
    paths = box_plots(trials, tmp_path / "plots")
    lowest = min(report.means, key=lambda b: report.means[b]["all"])
    assert [p.name for p in paths] == [
        "figure-5-score-by-behaviour.png",
        "figure-6-score-by-feedback.png",
        f"figure-7-{lowest}-by-participant.png",
    ]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in paths)
    chosen = next(b for b in report.means if b != lowest)
    assert box_plots(trials, tmp_path, detail=chosen)[-1].name == (
        f"figure-7-{chosen}-by-participant.png"
    )
    with pytest.raises(er.InputError, match="no trials in behaviour `nope`"):
        box_plots(trials, tmp_path, detail="nope")


@pytest.fixture(scope="module")
def kb() -> er.KnowledgeBase:
    return er.load_default()


def test_simulated_study_is_seeded_and_balanced(kb: er.KnowledgeBase) -> None:
    ticks: list[tuple[int, int]] = []
    first = simulate_study(kb, participants=8, trials_per_behaviour=1, seconds=5, seed=3,
                           progress=lambda d, t: ticks.append((d, t)))  # fmt: skip
    again = simulate_study(kb, participants=8, trials_per_behaviour=1, seconds=5, seed=3)
    assert first == again
    assert len(first) == 8 * 4 and ticks[-1] == (32, 32)
    groups: dict[str, set[str]] = {}
    for t in first:
        groups.setdefault(t.feedback, set()).add(t.participant)
    assert [len(v) for v in groups.values()] == [2, 2, 2, 2]
    report = study_report(first, simulated=True)
    assert report.effect("behaviour", design="mixed").df == 3
    with pytest.raises(er.InputError, match="participants"):
        simulate_study(kb, participants=1)
    with pytest.raises(er.InputError, match="unknown behaviour"):
        simulate_study(kb, behaviours=["wobbly"])
