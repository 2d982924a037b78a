"""The measuring side of the papers' experiments: questionnaires, interaction metrics, ANOVA.

::

    q = kb.questionnaires["paper-000-sd"]
    report = analyse_questionnaire(read_responses("responses.csv", q))   # FFV, EFV, t-tests
    log = read_interaction_logs(["s1.jsonl", "s2.jsonl"])
    table = measure_interactions(log, read_annotations("annotations.csv"))  # IC ... LTE, F(X, Y)
    rr = measure_recognition(log, read_annotations("truth.csv"))            # RRT, RRV
    print(render(table, "text"))

This layer reads logs and records; it never drives the engines, except in
:func:`simulate_study` (rehearsing paper 001's study) and the Wizard-of-Oz console.

Names are imported on first use (the questionnaire kind needs only its compiler).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from empathy_rules._lazy import lazy_exports

if TYPE_CHECKING:
    from empathy_rules.experiments._common import MissingExtraError, SkippedRow
    from empathy_rules.experiments._examples import (
        EXAMPLE_LABEL,
        EXAMPLE_MEASURES,
        EXAMPLES,
        example_file,
        example_reference,
    )
    from empathy_rules.experiments._interactions import (
        TEMPLATE_COLUMNS,
        Annotation,
        Annotations,
        InteractionReport,
        InteractionSet,
        Measure,
        MeasureResult,
        RecognitionReport,
        SequenceMode,
        annotation_template,
        f_measure,
        indicators,
        measure_interactions,
        measure_recognition,
        normalise_utterance,
        read_annotations,
        transitions,
    )
    from empathy_rules.experiments._kinds import KINDS
    from empathy_rules.experiments._logs import (
        ELEMENTS,
        LOG_SCHEMA,
        InteractionComponent,
        InteractionLog,
        read_interaction_logs,
    )
    from empathy_rules.experiments._plots import plot_report
    from empathy_rules.experiments._questionnaire import (
        Condition,
        Factor,
        Item,
        Questionnaire,
        Robot,
        Scale,
        ScaleHigh,
        ScoreBasis,
    )
    from empathy_rules.experiments._report import render
    from empathy_rules.experiments._sd import (
        FactorValue,
        QuestionnaireReport,
        Rating,
        Responses,
        TTest,
        TTestKind,
        analyse_questionnaire,
        read_responses,
    )
    from empathy_rules.experiments._study import (
        DEFAULT_FEEDBACK,
        AnovaReport,
        AnovaRow,
        Trial,
        box_plots,
        mixed_anova,
        one_way_anova,
        read_trials,
        simulate_study,
        study_report,
    )
    from empathy_rules.experiments._survey import (
        Survey,
        SurveyQuestion,
        SurveyReport,
        analyse_survey,
        plot_survey,
        read_survey,
    )
    from empathy_rules.experiments._tables import ReportFormat, paper_rounding
    from empathy_rules.experiments._wizard import WizardConsole

__all__ = [
    "DEFAULT_FEEDBACK",
    "ELEMENTS",
    "EXAMPLES",
    "EXAMPLE_LABEL",
    "EXAMPLE_MEASURES",
    "KINDS",
    "LOG_SCHEMA",
    "TEMPLATE_COLUMNS",
    "Annotation",
    "Annotations",
    "AnovaReport",
    "AnovaRow",
    "Condition",
    "Factor",
    "FactorValue",
    "InteractionComponent",
    "InteractionLog",
    "InteractionReport",
    "InteractionSet",
    "Item",
    "Measure",
    "MeasureResult",
    "MissingExtraError",
    "Questionnaire",
    "QuestionnaireReport",
    "Rating",
    "RecognitionReport",
    "ReportFormat",
    "Responses",
    "Robot",
    "Scale",
    "ScaleHigh",
    "ScoreBasis",
    "SequenceMode",
    "SkippedRow",
    "Survey",
    "SurveyQuestion",
    "SurveyReport",
    "TTest",
    "TTestKind",
    "Trial",
    "WizardConsole",
    "analyse_questionnaire",
    "analyse_survey",
    "annotation_template",
    "box_plots",
    "example_file",
    "example_reference",
    "f_measure",
    "indicators",
    "measure_interactions",
    "measure_recognition",
    "mixed_anova",
    "normalise_utterance",
    "one_way_anova",
    "paper_rounding",
    "plot_report",
    "plot_survey",
    "read_annotations",
    "read_interaction_logs",
    "read_responses",
    "read_survey",
    "read_trials",
    "render",
    "simulate_study",
    "study_report",
    "transitions",
]

_WHERE: dict[str, tuple[str, str]] = {
    "KINDS": ("_kinds", "KINDS"),
    "Annotation": ("_interactions", "Annotation"),
    "Annotations": ("_interactions", "Annotations"),
    "AnovaReport": ("_study", "AnovaReport"),
    "AnovaRow": ("_study", "AnovaRow"),
    "Condition": ("_questionnaire", "Condition"),
    "DEFAULT_FEEDBACK": ("_study", "DEFAULT_FEEDBACK"),
    "ELEMENTS": ("_logs", "ELEMENTS"),
    "EXAMPLES": ("_examples", "EXAMPLES"),
    "EXAMPLE_LABEL": ("_examples", "EXAMPLE_LABEL"),
    "EXAMPLE_MEASURES": ("_examples", "EXAMPLE_MEASURES"),
    "WizardConsole": ("_wizard", "WizardConsole"),
    "Survey": ("_survey", "Survey"),
    "SurveyQuestion": ("_survey", "SurveyQuestion"),
    "SurveyReport": ("_survey", "SurveyReport"),
    "analyse_survey": ("_survey", "analyse_survey"),
    "plot_survey": ("_survey", "plot_survey"),
    "read_survey": ("_survey", "read_survey"),
    "plot_report": ("_plots", "plot_report"),
    "Factor": ("_questionnaire", "Factor"),
    "FactorValue": ("_sd", "FactorValue"),
    "InteractionComponent": ("_logs", "InteractionComponent"),
    "InteractionLog": ("_logs", "InteractionLog"),
    "InteractionReport": ("_interactions", "InteractionReport"),
    "InteractionSet": ("_interactions", "InteractionSet"),
    "Item": ("_questionnaire", "Item"),
    "LOG_SCHEMA": ("_logs", "LOG_SCHEMA"),
    "Measure": ("_interactions", "Measure"),
    "MeasureResult": ("_interactions", "MeasureResult"),
    "MissingExtraError": ("_common", "MissingExtraError"),
    "Questionnaire": ("_questionnaire", "Questionnaire"),
    "QuestionnaireReport": ("_sd", "QuestionnaireReport"),
    "Rating": ("_sd", "Rating"),
    "RecognitionReport": ("_interactions", "RecognitionReport"),
    "ReportFormat": ("_tables", "ReportFormat"),
    "Responses": ("_sd", "Responses"),
    "Robot": ("_questionnaire", "Robot"),
    "Scale": ("_questionnaire", "Scale"),
    "ScaleHigh": ("_questionnaire", "ScaleHigh"),
    "ScoreBasis": ("_questionnaire", "ScoreBasis"),
    "SequenceMode": ("_interactions", "SequenceMode"),
    "SkippedRow": ("_common", "SkippedRow"),
    "TTest": ("_sd", "TTest"),
    "TTestKind": ("_sd", "TTestKind"),
    "Trial": ("_study", "Trial"),
    "analyse_questionnaire": ("_sd", "analyse_questionnaire"),
    "box_plots": ("_study", "box_plots"),
    "example_file": ("_examples", "example_file"),
    "example_reference": ("_examples", "example_reference"),
    "annotation_template": ("_interactions", "annotation_template"),
    "TEMPLATE_COLUMNS": ("_interactions", "TEMPLATE_COLUMNS"),
    "f_measure": ("_interactions", "f_measure"),
    "indicators": ("_interactions", "indicators"),
    "measure_interactions": ("_interactions", "measure_interactions"),
    "measure_recognition": ("_interactions", "measure_recognition"),
    "mixed_anova": ("_study", "mixed_anova"),
    "normalise_utterance": ("_interactions", "normalise_utterance"),
    "one_way_anova": ("_study", "one_way_anova"),
    "paper_rounding": ("_tables", "paper_rounding"),
    "read_annotations": ("_interactions", "read_annotations"),
    "read_interaction_logs": ("_logs", "read_interaction_logs"),
    "read_responses": ("_sd", "read_responses"),
    "read_trials": ("_study", "read_trials"),
    "render": ("_report", "render"),
    "simulate_study": ("_study", "simulate_study"),
    "study_report": ("_study", "study_report"),
    "transitions": ("_interactions", "transitions"),
}


__getattr__, __dir__ = lazy_exports(__name__, _WHERE, __all__)
