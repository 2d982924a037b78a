"""``empathy-rules metrics``: FFV/EFV, IC ... LTE, RRT/RRV and ANOVA from study records."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from typing import Any, TextIO

from empathy_rules.cli._common import SEED, bounded_int, finite_float
from empathy_rules.errors import InputError
from empathy_rules.experiments import (
    EXAMPLE_LABEL,
    EXAMPLE_MEASURES,
    EXAMPLES,
    analyse_questionnaire,
    box_plots,
    example_file,
    example_reference,
    measure_interactions,
    measure_recognition,
    plot_report,
    read_annotations,
    read_interaction_logs,
    read_responses,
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
    a.add_argument("--seconds", type=float, default=None, help="seconds per trial (the game's)")
    a.add_argument("--seed", type=SEED, default=0, help="seed of the simulation (0)")
    for name, sub in measures.choices.items():
        _common(sub)
        sub.add_argument(
            "--example",
            choices=[e for e in EXAMPLES if name in EXAMPLE_MEASURES[e]],
            help="run on a bundled example data set (constructed, not the paper's data)",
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


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run one measure and print its report."""
    note = ""
    example = getattr(args, "example", None)
    if example is not None:
        note = f"example data {example}: {EXAMPLE_LABEL}"
    report: Any
    if args.measure == "questionnaire":
        if (args.responses is None) == (example is None):
            return _usage(err, "give a responses CSV or --example, not both")
        source = example_file(example, _FILES["questionnaire"][0]) if example else args.responses
        questionnaires = _kb(args).questionnaires
        if args.questionnaire not in questionnaires:
            raise InputError(
                f"unknown questionnaire `{args.questionnaire}` (the rule set has "
                f"{', '.join(sorted(questionnaires)) or 'none'})"
            )
        responses = read_responses(
            source, questionnaires[args.questionnaire], skip_bad=args.skip_bad
        )
        report = analyse_questionnaire(
            responses,
            test=args.test,
            alpha=args.alpha,
            robots=tuple(args.compare) if args.compare else None,
        )
    elif args.measure in ("interactions", "recognition"):
        if example is not None:
            if args.logs or args.annotations:
                return _usage(err, "--example replaces the LOG files and --annotations")
            log_name, notes_name = _FILES[args.measure]
            logs: list[Any] = [example_file(example, log_name)]
            annotations: Any = example_file(example, str(notes_name))
        else:
            if not args.logs or not args.annotations:
                return _usage(err, "give LOG files and --annotations, or --example")
            logs, annotations = list(args.logs), args.annotations
        log = read_interaction_logs(logs, skip_bad=args.skip_bad, progress=_bar(args, err, "files"))
        notes = read_annotations(annotations, skip_bad=args.skip_bad)
        if args.measure == "interactions":
            report = measure_interactions(
                log,
                notes,
                sequence=args.sequence,
                ce_min_level=args.ce_min_level,
                skip_bad=args.skip_bad,
            )
        else:
            report = measure_recognition(log, notes, skip_bad=args.skip_bad)
    else:
        given = [x for x in (args.trials, args.simulate or None, example) if x is not None]
        if len(given) != 1:
            return _usage(err, "give one of a trials CSV, --simulate or --example")
        if args.simulate:
            trials = simulate_study(
                _kb(args),
                participants=args.participants,
                trials_per_behaviour=args.trials_per_behaviour,
                seconds=args.seconds,
                seed=args.seed,
                progress=_bar(args, err, "trials"),
            )
            skipped: list[Any] = []
            note = "simulated participants: a rehearsal of the analysis, not data"
        else:
            source = example_file(example, _FILES["anova"][0]) if example else args.trials
            trials, skipped = read_trials(source, skip_bad=args.skip_bad)
        report = study_report(trials, skipped=skipped, simulated=args.simulate)
        if args.plot:
            for path in box_plots(trials, args.plot):
                err.write(f"wrote {os.fspath(path)}\n")
    reference = example_reference(example, args.measure) if example else None
    out.write(render(report, args.format, note=note, reference=reference))
    if args.plot and args.measure != "anova":
        for path in plot_report(report, args.plot):
            err.write(f"wrote {os.fspath(path)}\n")
    return 0
