"""Paper 001's study tools: learning participants and the closing survey."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules.emotion import Channel, LearningParticipant, play_one_player
from empathy_rules.errors import InputError
from empathy_rules.experiments import (
    analyse_survey,
    example_file,
    read_survey,
    simulate_study,
    study_report,
)
from tests.conftest import RunCli


@pytest.fixture(scope="module")
def kb() -> er.KnowledgeBase:
    return er.load_default()


def test_the_learner_is_data(kb: er.KnowledgeBase) -> None:
    learner = kb.section("emotion-learners")["default"]
    assert list(learner.conditions) == ["motion", "motion+face", "motion+score",
                                        "motion+face+score"]  # fmt: skip
    assert learner.shows("motion+face") == (Channel.MOTION, Channel.FACE)
    with pytest.raises(InputError, match="unknown feedback condition `faces`"):
        learner.shows("faces")


def test_a_learner_adapts_towards_what_the_robot_likes(kb: er.KnowledgeBase) -> None:
    """From an unliked natural behaviour, trials get better as the participant learns."""
    learner = kb.section("emotion-learners")["default"]
    model = kb.section("emotion-models")["default"]
    rules = kb.section("emotion-games")["one-player"]
    spec = model.with_tree(kb.section("decision-trees")["low-variance"])
    gains = []
    for seed in range(12):
        person = LearningParticipant(learner, "motion+face", seed=seed, rate=model.rate)
        scores = [play_one_player(spec, rules, person, observer=person.observe).score
                  for _ in range(3)]  # fmt: skip
        gains.append(scores[-1] - scores[0])
    assert sum(gains) > 0


def test_the_learners_see_only_their_condition(kb: er.KnowledgeBase) -> None:
    """Same seed, different condition: different feedback read, different behaviour."""
    learner = kb.section("emotion-learners")["default"]
    model = kb.section("emotion-models")["default"]
    rules = kb.section("emotion-games")["one-player"]
    spec = model.with_tree(kb.section("decision-trees")["medium-variance"])
    aims = set()
    for condition in learner.conditions:
        person = LearningParticipant(learner, condition, seed=7, rate=model.rate)
        play_one_player(spec, rules, person, observer=person.observe)
        aims.add(person.aim)
    assert len(aims) > 1


def test_a_learning_study_is_seeded(kb: er.KnowledgeBase) -> None:
    first = simulate_study(
        kb, participants=4, trials_per_behaviour=1, seconds=10, learner="default"
    )
    again = simulate_study(
        kb, participants=4, trials_per_behaviour=1, seconds=10, learner="default"
    )
    assert first == again and len(first) == 16
    assert {t.feedback for t in first} == {"motion", "motion+face", "motion+score",
                                           "motion+face+score"}  # fmt: skip
    assert study_report(first, simulated=True).simulated
    with pytest.raises(InputError, match="unknown learner"):
        simulate_study(kb, learner="nobody")


def test_simulate_participants_feedback(cli: RunCli) -> None:
    code, out, err = cli("simulate", "--participants", "2", "--feedback", "motion+face",
                         "--seconds", "5", "--trials", "2", "--behavior", "either")  # fmt: skip
    assert code == 0, err
    assert "simulated participants who learn" in out and "rehearsal, not data" in out
    assert "motion+face" in out and "n=2" in out
    code, _, err = cli("simulate", "--feedback", "motion")
    assert code == 1 and "--participants" in err


def test_anova_simulate_uses_the_learners(cli: RunCli) -> None:
    code, out, err = cli("metrics", "anova", "--simulate", "--participants", "4",
                         "--trials-per-behaviour", "1", "--seconds", "5")  # fmt: skip
    assert code == 0, err
    assert "simulated participants who learn (`default`)" in out


# -- the survey ----------------------------------------------------------------------------------
def test_the_constructed_survey_reproduces_the_papers_sentences(kb: er.KnowledgeBase) -> None:
    survey = kb.section("surveys")["paper-001"]
    answers, skipped = read_survey(example_file("paper-001", "survey.csv"), survey)
    report = analyse_survey(answers, survey)
    assert not skipped
    hardest = report.results[0]
    assert hardest.question.id == "hardest" and hardest.counts["all"] == {"medium": 16}
    assert hardest.mode == "medium" and hardest.mode_p is not None and hardest.mode_p < 1e-6
    easiest = report.results[1]
    assert set(easiest.counts["all"]) == {"low", "either"}
    assert report.face is not None
    assert report.face["most_useful"]["with_face"] == 8
    assert report.face["would_like"]["without_face"] == 8
    assert report.face["most_useful"]["p"] < 0.001  # against scipy's own Fisher test
    text = er.experiments.render(report, "text", note="constructed")
    assert "(constructed)" in text and "Fisher" in text


def test_bad_survey_rows(kb: er.KnowledgeBase) -> None:
    survey = kb.section("surveys")["paper-001"]
    bad = io.StringIO(
        "participant,feedback,question,answer\nP1,motion,hardest,loud\n"
        "P1,motion,hardest,low\nP1,motion,hardest,medium\nP2,psychic,easiest,low\n"
    )
    answers, skipped = read_survey(bad, survey, skip_bad=True)
    assert len(answers) == 1
    assert [s.line for s in skipped] == [2, 4, 5]
    with pytest.raises(InputError, match="not an answer"):
        read_survey(io.StringIO("participant,feedback,question,answer\nP1,motion,hardest,x\n"),
                    survey)  # fmt: skip


def test_metrics_survey_cli(cli: RunCli, tmp_path: Path) -> None:
    code, out, err = cli("metrics", "survey", "--example", "paper-001", "--format", "csv")
    assert code == 0, err
    assert out.startswith("# example data paper-001: constructed")
    code, _, err = cli("metrics", "survey", "--example", "paper-001", "--plot", str(tmp_path))
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.glob("survey-*.png")) == [
        "survey-easiest.png", "survey-hardest.png", "survey-most_useful.png",
        "survey-would_like.png",
    ]  # fmt: skip
    code, _, err = cli("metrics", "survey", "--example", "paper-001", "--survey", "nope")
    assert code == 1 and "unknown survey" in err


def test_a_survey_question_must_resolve(tmp_path: Path) -> None:
    root = tmp_path / "rules"
    root.mkdir()
    (root / "survey.yaml").write_text(
        "kind: survey\nversion: 1\nsurveys:\n  s:\n    groups: [a]\n    questions:\n"
        "      hardest: {text: Which?, options: conditions}\n",
        encoding="utf-8",
    )
    result = er.check(root)
    codes = [d.code for d in result]
    assert "E721" in codes
    found = next(d for d in result if d.code == "E721")
    assert found.location is not None and found.location.line == 7
