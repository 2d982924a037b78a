"""``empathy-rules respond``: run one turn of the Conversation Algorithm and show the reply."""

from __future__ import annotations

import argparse
import json
from typing import TextIO

from empathy_rules.cli._common import (
    SEED,
    add_answer_window_option,
    add_rules_option,
    finite_float,
    load_rules,
)
from empathy_rules.cli._touch_events import (
    add_touch_recording_option,
    read_touch_recording,
    touch_profile,
)
from empathy_rules.dialogue import Conversation, Touch, tick_clock

NAME = "respond"
HELP = "run one conversation turn: the robot asks, the person answers and touches"


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    add_rules_option(parser)
    parser.add_argument(
        "--question",
        required=True,
        metavar="ID",
        help="the conditional question, e.g. REQUEST/TOUCH/HEAD",
    )
    parser.add_argument("--utterance", metavar="TEXT", help="what the person says (omit: silence)")
    parser.add_argument(
        "--touch",
        action="append",
        default=[],
        metavar="POSITION",
        help="a touched position (head, left-hand, ...); repeat for several",
    )
    parser.add_argument(
        "--policy", default="combined", help="response policy: combined (default), tbc or dbc"
    )
    parser.add_argument("--seed", type=SEED, default=0, help="seed for choosing SPEECH variants")
    add_answer_window_option(parser)
    parser.add_argument(
        "--answered-after",
        type=finite_float(low=0),
        default=None,
        metavar="SECONDS",
        help="the person answers (and touches) this long after the question (default: at once)",
    )
    parser.add_argument(
        "--speech-order",
        choices=("random", "cycle"),
        default="random",
        help="SPEECH variants: random (default) or cycle (the first, in the order written)",
    )
    add_touch_recording_option(parser)
    parser.add_argument("--json", action="store_true", help="print the turn as JSON")
    parser.add_argument("--explain", action="store_true", help="print the decision trace")


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Ask, answer, print."""
    kb = load_rules(args)
    conversation = Conversation(
        kb,
        policy=args.policy,
        seed=args.seed,
        clock=tick_clock(),
        speech_order=args.speech_order,
        answer_window=args.answer_window,
    )
    turn = conversation.ask(args.question)
    said = None if args.answered_after is None else turn.asked_at + args.answered_after
    onset = said if said is not None else None
    touches = [Touch(p, onset=onset) for p in args.touch]
    if args.touch_recording:  # the recording starts when the question is asked
        profile = touch_profile(kb.devices)
        recorded = read_touch_recording(args.touch_recording, profile)
        touches += [e.as_touch(turn.asked_at) for e in recorded]
    response = conversation.respond(turn, args.utterance, touches, said_at=said)
    if args.json:
        json.dump(response.to_json(), out, ensure_ascii=False, indent=2)
        out.write("\n")
        return 0
    out.write(f"robot: {turn.speech}\n")
    said = "(silence)" if args.utterance is None else args.utterance
    named = [*args.touch, *(_at(t, turn.asked_at) for t in touches[len(args.touch) :])]
    touched = f"  [touches: {', '.join(named)}]" if named else ""
    out.write(f"you:   {said}{touched}\n")
    out.write(f"robot: {response.text}\n")
    attrs = [
        f"answer {response.answer.value}" if response.answer else "",
        f"touch {response.touch.value}" if response.touch else "",
    ]
    out.write("       (" + ", ".join(a for a in attrs if a) + f"; policy {response.policy})\n")
    if response.trace.late:
        out.write(
            f"       (late: answered {args.answered_after:g} s after the question; the answer "
            f"window is {turn.seconds:g} s: read as silence)\n"
        )
    if args.explain:
        out.write(response.trace.explain() + "\n")
    return 0


def _at(touch: Touch, asked_at: float) -> str:
    """A recorded touch as ``head@0.5s`` (seconds after the question)."""
    return f"{touch.position}@{(touch.onset or asked_at) - asked_at:g}s"
