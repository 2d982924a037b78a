"""``empathy-rules wizard``: the Wizard-of-Oz experimenter console (paper 000 §4.1)."""

from __future__ import annotations

import argparse
import sys
from typing import TextIO

from empathy_rules.cli._common import add_answer_window_option, add_session_options, load_rules
from empathy_rules.dialogue import Conversation, InteractionLogWriter
from empathy_rules.errors import InputError
from empathy_rules.experiments import WizardConsole

NAME = "wizard"
HELP = "Wizard-of-Oz console: type the observed answer/touch attributes, the robot replies"


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    add_session_options(parser)
    parser.add_argument(
        "--session", default=None, help="session id in the log (default: a unique name)"
    )
    add_answer_window_option(parser)
    parser.add_argument("--turns", type=int, default=None, help="stop after this many turns")
    parser.add_argument(
        "--questionnaire",
        default="paper-000-sd",
        help="questionnaire whose test conditions (TC1 ...) may be typed as entries",
    )
    parser.add_argument(
        "--mis-touch-position",
        default=None,
        metavar="POSITION",
        help="position assumed for MIS-TOUCHED entries that name none (e.g. LEFT-HAND)",
    )


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run the console until :quit, end of input or --turns."""
    if args.turns is not None and args.turns < 1:
        raise InputError(f"--turns must be 1 or more, not {args.turns}")
    kb = load_rules(args)
    questions = [kb.question(q).id for q in args.question] or sorted(kb.questions)
    questionnaire = kb.questionnaires.get(args.questionnaire)
    conditions = questionnaire.conditions if questionnaire is not None else ()
    stdin: TextIO = getattr(args, "stdin", None) or sys.stdin
    log = InteractionLogWriter(args.log) if args.log else None
    try:
        conversation = Conversation(
            kb,
            policy=args.policy,
            seed=args.seed,
            log=log,
            session=args.session,
            wizard=True,
            speech_order=args.speech_order,
            answer_window=args.answer_window,
        )
        console = WizardConsole(
            conversation,
            questions,
            stdin=stdin,
            stdout=out,
            conditions=conditions,
            mis_touch_position=args.mis_touch_position,
            prompt=stdin.isatty(),
        )
        done = console.run(turns=args.turns)
    finally:
        if log is not None:
            log.close()
    where = f"logged to {args.log} as wizard-controlled" if args.log else "(no --log: not logged)"
    err.write(f"{done} turn{'s' * (done != 1)} {where}\n")
    return 0
