"""The public surface of empathy_rules.experiments changes only on purpose."""

from __future__ import annotations

import io
from pathlib import Path

import empathy_rules.experiments as ex
from empathy_rules.experiments import plot_report

PINNED = [
    "KINDS", "EXAMPLE_MEASURES", "WizardConsole", "plot_report",
    "DEFAULT_FEEDBACK", "ELEMENTS", "EXAMPLES", "EXAMPLE_LABEL", "LOG_SCHEMA", "Annotation",
    "Annotations", "AnovaReport", "AnovaRow", "Condition", "Factor", "FactorValue",
    "InteractionComponent", "InteractionLog", "InteractionReport", "InteractionSet", "Item",
    "Measure", "MeasureResult", "MissingExtraError", "Questionnaire", "QuestionnaireReport",
    "Rating", "RecognitionReport", "ReportFormat", "Responses", "Robot", "Scale", "ScaleHigh",
    "ScoreBasis", "SequenceMode", "SkippedRow", "TTest", "TTestKind", "Trial",
    "analyse_questionnaire", "box_plots", "example_file", "example_reference", "f_measure",
    "indicators",
    "measure_interactions", "measure_recognition", "mixed_anova", "normalise_utterance",
    "one_way_anova", "paper_rounding", "read_annotations", "read_interaction_logs",
    "read_responses", "read_trials", "render", "simulate_study", "study_report", "transitions",
    "Survey", "SurveyQuestion", "SurveyReport", "analyse_survey", "plot_survey", "read_survey",
    "TEMPLATE_COLUMNS", "annotation_template",  # metrics annotate
]  # fmt: skip


def test_all_is_pinned_and_importable() -> None:
    assert sorted(ex.__all__) == sorted(PINNED)
    assert not [name for name in ex.__all__ if not hasattr(ex, name)]


def test_log_schema_is_the_conversation_engines() -> None:
    from empathy_rules.dialogue import LOG_SCHEMA

    assert ex.LOG_SCHEMA == LOG_SCHEMA


def test_interaction_and_recognition_plots(tmp_path: Path) -> None:
    for measure in ("interactions", "recognition"):
        log = ex.read_interaction_logs(ex.example_file("paper-000", f"{measure}/sessions.jsonl"))
        notes = ex.read_annotations(ex.example_file("paper-000", f"{measure}/annotations.csv"))
        report = (
            ex.measure_interactions(log, notes)
            if measure == "interactions"
            else ex.measure_recognition(log, notes)
        )
        [path] = plot_report(report, tmp_path / measure)
        assert path.read_bytes()[:4] == b"\x89PNG"
        assert ex.render(report, "markdown").count("|") > 10
    assert ex.render(report, "text", note="n").startswith("(n)\n")
    out = io.StringIO(ex.render(report, "json"))
    assert '"RRT"' in out.getvalue()
