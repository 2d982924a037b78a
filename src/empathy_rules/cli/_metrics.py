"""``empathy-rules metrics``: FFV/EFV, IC ... LTE, RRT/RRV and ANOVA from study records."""

from __future__ import annotations

import argparse
import csv
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO, TypeAlias

from empathy_rules.cli._common import SEED, bounded_int, finite_float
from empathy_rules.errors import InputError
from empathy_rules.experiments import (
    EXAMPLE_LABEL,
    EXAMPLE_MEASURES,
    EXAMPLES,
    TEMPLATE_COLUMNS,
    analyse_questionnaire,
    analyse_survey,
    annotation_template,
    box_plots,
    example_file,
    example_reference,
    measure_interactions,
    measure_recognition,
    plot_report,
    plot_survey,
    read_annotations,
    read_interaction_logs,
    read_responses,
    read_survey,
    read_trials,
    render,
    simulate_study,
    study_report,
)

NAME = "metrics"
HELP = "measure a study: questionnaire (FFV/EFV), interactions, recognition, anova"

_FILES = {
    "questionnaire": ("questionnaire/responses.csv", None),
    "interactions": ("interactions/sessions.jsonl", "interactions/annotations.csv"),
    "recognition": ("recognition/sessions.jsonl", "recognition/annotations.csv"),
    "anova": ("trials.csv", None),
    "survey": ("survey.csv", None),
}


def _common(sub: argparse.ArgumentParser) -> None:
    sub.add_argument(
        "--format",
        choices=("text", "json", "csv", "markdown"),
        default="text",
        help="output format (default: text)",
    )
    sub.add_argument("--plot", metavar="DIR", help="also write PNG plots into DIR")
    sub.add_argument(
        "--skip-bad",
        action="store_true",
        help="leave bad rows out and name every one, instead of failing on the first",
    )
    sub.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="a progress bar on stderr (default: when stderr is a terminal)",
    )
    sub.add_argument("--rules", metavar="PATH", help="rule set (default: the bundled one)")


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the measures as sub-commands."""
    measures = parser.add_subparsers(
        dest="measure", metavar="MEASURE", required=True, parser_class=type(parser)
    )
    _add_questionnaire(measures)
    _add_log_measures(measures)
    _add_anova(measures)
    v = measures.add_parser(
        "survey", help="answers to a closing survey: counts per group, exact and chi-square tests"
    )
    v.add_argument("answers", nargs="?", help="CSV: participant, feedback, question, answer")
    v.add_argument("--survey", default="paper-001", help="survey name (default: paper-001)")
    for name, sub in measures.choices.items():
        _common(sub)
        sub.add_argument(
            "--example",
            choices=[e for e in EXAMPLES if name in EXAMPLE_MEASURES[e]],
            help="run on a bundled example data set (constructed, not the paper's data)",
        )
    n = measures.add_parser(
        "annotate", help="write the annotation CSV template (a row per component) from logs"
    )
    n.add_argument("logs", nargs="+", metavar="LOG", help="interaction logs, or folders of them")
    n.add_argument("-o", "--output", metavar="CSV", help="write here (default: standard output)")
    n.add_argument("--skip-bad", action="store_true", help="leave bad log lines out, named")


Measures: TypeAlias = "argparse._SubParsersAction[argparse.ArgumentParser]"
"""The table of sub-commands that ``add_subparsers`` returns."""


def _add_questionnaire(measures: Measures) -> None:
    """``metrics questionnaire``: FFV/EFV t-tests of a semantic-differential questionnaire."""
    q = measures.add_parser(
        "questionnaire", help="FFV/EFV per TC_n and robot with t-tests (Tables 7-9)"
    )
    q.add_argument("responses", nargs="?", help="CSV: subject, robot, tc, item, rating")
    q.add_argument("--questionnaire", default="paper-000-sd", help="questionnaire name")
    q.add_argument("--test", choices=("paired", "welch"), default="paired", help="t-test")
    q.add_argument(
        "--alpha", type=finite_float(1e-6, 0.5), default=0.05, help="significance level (0.05)"
    )
    q.add_argument(
        "--compare",
        nargs=2,
        metavar=("ROBOT", "ROBOT"),
        help="the two robots to compare (default: the two in the data)",
    )


def _add_log_measures(measures: Measures) -> None:
    """``metrics interactions`` and ``metrics recognition``: measures read from logs."""
    for name, text in (
        ("interactions", "IC, CC, IE, CE, LTE and F(X, Y) per set TI/DI (Tables 11-12)"),
        ("recognition", "RRT and RRV from logs with the truth annotated (Table 13)"),
    ):
        sub = measures.add_parser(name, help=text)
        sub.add_argument(
            "logs",
            nargs="*",
            metavar="LOG",
            help="interaction logs (JSON Lines), or folders of them",
        )
        sub.add_argument("--annotations", metavar="CSV", help="the annotation file")
        if name == "interactions":
            sub.add_argument(
                "--sequence",
                choices=("set", "session"),
                default="set",
                help="i_(m-1) is the previous component of the set (the paper's) or session",
            )
            sub.add_argument(
                "--ce-min-level",
                type=int,
                choices=(0, 1, 2),
                default=1,
                help="CE counts an unchanged ER at this level or above (default 1)",
            )


def _add_anova(measures: Measures) -> None:
    """``metrics anova``: the emotion study's ANOVA, on trials or simulated participants."""
    a = measures.add_parser(
        "anova", help="one-way and mixed ANOVA of emotion-game scores; plots (Figures 5-7)"
    )
    a.add_argument("trials", nargs="?", help="CSV: participant, feedback, behaviour, trial, score")
    a.add_argument(
        "--simulate", action="store_true", help="rehearse on simulated participants instead"
    )
    a.add_argument(
        "--participants",
        type=bounded_int(2, 10_000),
        default=16,
        help="simulated participants (16)",
    )
    a.add_argument(
        "--trials-per-behaviour", type=bounded_int(1, 1_000), default=3, help="trials each (3)"
    )
    a.add_argument(
        "--seconds",
        type=finite_float(0.1, 86_400.0),
        default=None,
        help="seconds per trial (the game's)",
    )
    a.add_argument("--seed", type=SEED, default=0, help="seed of the simulation (0)")
    a.add_argument(
        "--learner",
        default="default",
        help="simulated participants who learn (an emotion-participants entry; default: "
        "default), or `none` for participants who aim from the start",
    )


class _Bar:
    """A tiny progress bar on a text stream: ``[#####.....] 5/10 files``."""

    def __init__(self, stream: TextIO, unit: str, enabled: bool) -> None:
        self.stream, self.unit, self.enabled = stream, unit, enabled
        self.drawn = -1

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled or total <= 1:
            return
        filled = round(30 * done / total)
        if filled == self.drawn and done < total:
            return  # redraw only when the bar grows
        self.drawn = filled
        self.stream.write(f"\r[{'#' * filled}{'.' * (30 - filled)}] {done}/{total} {self.unit}")
        if done >= total:
            self.stream.write("\n")
        self.stream.flush()


def _bar(args: argparse.Namespace, err: TextIO, unit: str) -> Callable[[int, int], None]:
    enabled = (
        args.progress
        if args.progress is not None
        else bool(getattr(err, "isatty", lambda: False)())
    )
    return _Bar(err, unit, enabled)


def _kb(args: argparse.Namespace) -> Any:
    from empathy_rules import load, load_default  # noqa: PLC0415

    return load(args.rules) if args.rules else load_default()


def _usage(err: TextIO, message: str) -> int:
    err.write(f"empathy-rules metrics: error: {message}\n")
    return 2


def _annotate(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """``metrics annotate``: the CSV an observer fills in, one row per logged component."""
    log = read_interaction_logs(list(args.logs), skip_bad=args.skip_bad)
    for row in log.skipped:
        err.write(f"left out: {row}\n")
    rows = annotation_template(log)
    if args.output:
        try:
            with Path(args.output).open("w", encoding="utf-8", newline="") as stream:
                _write_template(stream, rows)
        except OSError as exc:
            raise InputError(f"cannot write {args.output}: {exc.strerror}") from None
        err.write(f"wrote {len(rows)} component{'s' * (len(rows) != 1)} to {args.output}\n")
    else:
        _write_template(out, rows)
    return 0


def _write_template(stream: TextIO, rows: list[dict[str, str]]) -> None:
    writer = csv.DictWriter(stream, TEMPLATE_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)


def _survey(args: argparse.Namespace, example: str | None) -> Any:
    if (args.answers is None) == (example is None):
        raise InputError("give a survey answers CSV or --example, not both")
    surveys = _kb(args).surveys
    if args.survey not in surveys:
        raise InputError(f"unknown survey `{args.survey}` (the rule set has "
                         f"{', '.join(sorted(surveys)) or 'none'})")  # fmt: skip
    source = example_file(example, _FILES["survey"][0]) if example else args.answers
    answers, skipped = read_survey(source, surveys[args.survey], skip_bad=args.skip_bad)
    return analyse_survey(answers, surveys[args.survey], skipped=skipped)


class _Usage(Exception):
    """A combination of options that does not make sense (exit 2)."""


def _questionnaire(args: argparse.Namespace, example: str | None) -> Any:
    if (args.responses is None) == (example is None):
        raise _Usage("give a responses CSV or --example, not both")
    source = example_file(example, _FILES["questionnaire"][0]) if example else args.responses
    questionnaires = _kb(args).questionnaires
    if args.questionnaire not in questionnaires:
        raise InputError(
            f"unknown questionnaire `{args.questionnaire}` (the rule set has "
            f"{', '.join(sorted(questionnaires)) or 'none'})"
        )
    responses = read_responses(source, questionnaires[args.questionnaire], skip_bad=args.skip_bad)
    return analyse_questionnaire(
        responses,
        test=args.test,
        alpha=args.alpha,
        robots=tuple(args.compare) if args.compare else None,
    )


def _logged(args: argparse.Namespace, example: str | None, err: TextIO) -> Any:
    """The interactions or recognition report of logs and annotations."""
    if example is not None:
        if args.logs or args.annotations:
            raise _Usage("--example replaces the LOG files and --annotations")
        log_name, notes_name = _FILES[args.measure]
        logs: list[Any] = [example_file(example, log_name)]
        annotations: Any = example_file(example, str(notes_name))
    else:
        if not args.logs or not args.annotations:
            raise _Usage("give LOG files and --annotations, or --example")
        logs, annotations = list(args.logs), args.annotations
    log = read_interaction_logs(logs, skip_bad=args.skip_bad, progress=_bar(args, err, "files"))
    notes = read_annotations(annotations, skip_bad=args.skip_bad)
    if args.measure == "recognition":
        return measure_recognition(log, notes, skip_bad=args.skip_bad)
    return measure_interactions(
        log,
        notes,
        sequence=args.sequence,
        ce_min_level=args.ce_min_level,
        skip_bad=args.skip_bad,
    )


def _anova(args: argparse.Namespace, example: str | None, err: TextIO) -> tuple[Any, str]:
    """The study report of trials (a CSV, simulated participants or an example) and its note."""
    given = [x for x in (args.trials, args.simulate or None, example) if x is not None]
    if len(given) != 1:
        raise _Usage("give one of a trials CSV, --simulate or --example")
    note = ""
    if args.simulate:
        trials = simulate_study(
            _kb(args),
            participants=args.participants,
            trials_per_behaviour=args.trials_per_behaviour,
            seconds=args.seconds,
            seed=args.seed,
            progress=_bar(args, err, "trials"),
            learner=None if args.learner == "none" else args.learner,
        )
        skipped: list[Any] = []
        note = "simulated participants: a rehearsal of the analysis, not data"
        if args.learner != "none":
            note = f"simulated participants who learn (`{args.learner}`): a rehearsal, not data"
    else:
        source = example_file(example, _FILES["anova"][0]) if example else args.trials
        trials, skipped = read_trials(source, skip_bad=args.skip_bad)
    report = study_report(trials, skipped=skipped, simulated=args.simulate)
    if args.plot:
        source = ("constructed example data, not the paper's" if example else
                  "simulated participants: a rehearsal" if args.simulate else "")  # fmt: skip
        for path in box_plots(trials, args.plot, source=source):
            err.write(f"wrote {os.fspath(path)}\n")
    return report, note


def _report(args: argparse.Namespace, example: str | None, err: TextIO) -> tuple[Any, str]:
    """The report of the chosen measure, and a note of where its data came from."""
    if args.measure == "questionnaire":
        return _questionnaire(args, example), ""
    if args.measure == "survey":
        return _survey(args, example), ""
    if args.measure in ("interactions", "recognition"):
        return _logged(args, example, err), ""
    return _anova(args, example, err)


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run one measure and print its report."""
    if args.measure == "annotate":
        return _annotate(args, out, err)
    example = getattr(args, "example", None)
    try:
        report, note = _report(args, example, err)
    except _Usage as usage:
        return _usage(err, str(usage))
    if example is not None:
        note = f"example data {example}: {EXAMPLE_LABEL}"
    reference = example_reference(example, args.measure) if example else None
    out.write(render(report, args.format, note=note, reference=reference))
    if args.plot and args.measure == "survey":
        source = "constructed example data, not the paper's" if example else ""
        for path in plot_survey(report, args.plot, source=source):
            err.write(f"wrote {os.fspath(path)}\n")
    if args.plot and args.measure not in ("anova", "survey"):
        for path in plot_report(report, args.plot):
            err.write(f"wrote {os.fspath(path)}\n")
    return 0
