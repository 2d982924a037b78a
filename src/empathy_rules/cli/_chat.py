"""``empathy-rules chat``: an interactive session in the terminal (or scripted on stdin).

The robot asks; type an answer. Commands: ``:touch POSITION`` (before answering; several
allowed), ``:silence`` (no answer), ``:explain`` (the last turn's trace), ``:quit``.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from typing import TextIO

from empathy_rules.cli._common import add_session_options, load_rules
from empathy_rules.dialogue import Conversation, InteractionLog, Response, Touch
from empathy_rules.dialogue._touch import normalise_touches
from empathy_rules.errors import InputError

NAME = "chat"
HELP = "talk with the robot in the terminal (scripted input works too)"
COMMANDS = ":touch POSITION, :silence, :explain, :quit"


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    add_session_options(parser)


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run the session until :quit or end of input."""
    kb = load_rules(args)
    stdin: TextIO = getattr(args, "stdin", None) or sys.stdin
    interactive = stdin.isatty()
    if interactive:
        with contextlib.suppress(ImportError):  # line editing and history when available
            import readline  # noqa: F401, PLC0415
    questions = [kb.question(q).id for q in args.question] or sorted(kb.questions)
    if not questions:
        err.write("the rule set has no conditional questions\n")
        return 1
    log = InteractionLog(args.log) if args.log else None
    conversation = Conversation(kb, policy=args.policy, seed=args.seed, log=log)
    out.write(f"(answer the robot; commands: {COMMANDS})\n")
    last: Response | None = None
    number = 0
    try:
        while True:
            turn = conversation.ask(questions[number % len(questions)])
            number += 1
            out.write(f"robot: {turn.speech}\n")
            touches: list[Touch] = []
            while True:
                if interactive:
                    out.write("> ")
                out.flush()
                line = stdin.readline()
                if not line:
                    return 0
                text = line.strip()
                if text == ":quit":
                    return 0
                if text == ":explain":
                    out.write((last.trace.explain() if last else "(no turn yet)") + "\n")
                    continue
                if text.startswith(":touch"):
                    position = text[len(":touch") :].strip()
                    if not position:
                        out.write("usage: :touch POSITION\n")
                        continue
                    try:
                        [conversation_touch] = normalise_touches([Touch(position)], kb.concepts)
                    except InputError as exc:
                        out.write(f"error: {exc}\n")
                        continue
                    touches.append(conversation_touch)
                    continue
                if text.startswith(":") and text != ":silence":
                    out.write(f"unknown command {text}; commands: {COMMANDS}\n")
                    continue
                utterance = None if text in (":silence", "") else line.rstrip("\r\n")
                try:
                    last = conversation.respond(turn, utterance, touches)
                except InputError as exc:
                    out.write(f"error: {exc}\n")
                    continue
                attrs = ", ".join(
                    a
                    for a in (last.answer and last.answer.value, last.touch and last.touch.value)
                    if a
                )
                out.write(f"robot: {last.text}  ({attrs})\n")
                break
    finally:
        if log is not None:
            log.close()
