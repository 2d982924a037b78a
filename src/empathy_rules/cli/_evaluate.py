"""``empathy-rules evaluate ANSWERS.tsv``: MATCH accuracy on labelled answers (like
``rasa test nlu``), backed by :func:`empathy_rules.language.evaluate`."""

from __future__ import annotations

import argparse
import json
from typing import TextIO

from empathy_rules import load
from empathy_rules.cli._common import finite_float
from empathy_rules.language import Evaluation, evaluate, read_answers

NAME = "evaluate"
HELP = "accuracy, confusion and calibration of MATCH on a labelled TSV of answers"


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    parser.add_argument(
        "answers", metavar="ANSWERS.tsv", help="question, utterance, expected answer[, intention]"
    )
    parser.add_argument(
        "--rules", metavar="PATH", default=None, help="rule set to use (default: the bundled one)"
    )
    parser.add_argument("--format", choices=("text", "json"), default="text")
    parser.add_argument(
        "--min-accuracy",
        metavar="X",
        type=finite_float(0.0, 1.0),
        default=None,
        help="exit 1 when the accuracy is below X (0-1)",
    )


def _text(found: Evaluation, out: TextIO) -> None:
    out.write(
        f"accuracy: {found.correct}/{found.total} = {found.accuracy:.2%}; "
        f"yes/no flips: {found.flips}/{found.yes_no} = {found.flip_rate:.2%}\n"
    )
    out.write("per label:\n")
    for label, (right, total) in found.per_label.items():
        out.write(f"  {label:12s} {right}/{total} = {right / total:.2%}\n")
    out.write("per question:\n")
    for question, (right, total) in found.per_question.items():
        out.write(f"  {question:28s} {right}/{total} = {right / total:.2%}\n")
    out.write("confusion (expected -> got):\n")
    for (expected, got), count in sorted(found.confusion.items()):
        out.write(f"  {expected:12s} -> {got:12s} {count}\n")
    out.write("calibration (confidence band: right/total):\n")
    for lo, hi, right, total in found.calibration:
        share = f"{right / total:.2%}" if total else "-"
        out.write(
            f"  [{lo:.1f}, {min(hi, 1.0):.1f}{']' if hi > 1 else ')'} {right}/{total} {share}\n"
        )
    out.write(f"misses ({len(found.misses)}):\n")
    for miss in found.misses:
        row = miss.row
        out.write(
            f"  line {row.line}: {row.question} {row.utterance!r}: expected {row.expected}, "
            f"got {miss.got} — {miss.trace}\n"
        )


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Print the evaluation; 1 below ``--min-accuracy`` (or on a malformed TSV)."""
    if args.min_accuracy is not None and not 0.0 <= args.min_accuracy <= 1.0:
        err.write("--min-accuracy must be between 0 and 1\n")
        return 2
    kb = load(args.rules)
    found = evaluate(kb, read_answers(args.answers))
    if args.format == "json":
        json.dump(found.to_json(), out, ensure_ascii=False, indent=2)
        out.write("\n")
    else:
        _text(found, out)
    if args.min_accuracy is not None and found.accuracy < args.min_accuracy:
        err.write(
            f"accuracy {found.accuracy:.2%} is below --min-accuracy {args.min_accuracy:.2%}\n"
        )
        return 1
    return 0
