"""``empathy-rules chat``: an interactive session in the terminal (or scripted on stdin).

The robot asks; type an answer. Commands: ``:touch POSITION`` (before answering; several
allowed), ``:silence`` (no answer), ``:explain`` (the last turn's trace), ``:help``, ``:quit``.
An answer (or touch) typed after the answer window (``--answer-window``, default the
question's) is read as silence (or ignored), and chat says so at once.

At a terminal, answers are read with :func:`input`, so ``readline`` gives line editing and
history (kept in ``--history FILE``, by default ``$XDG_CACHE_HOME/empathy_rules/chat_history``;
``--history off`` keeps none; a history file that cannot be read or written is skipped
silently). When stdin is not a terminal, each line of it is one answer (scripted input),
echoed after ``you:`` so the transcript reads as a dialogue.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TextIO

from empathy_rules.cli._common import add_answer_window_option, add_session_options, load_rules
from empathy_rules.cli._touch_events import (
    RecordedTouch,
    add_touch_recording_option,
    read_touch_recording,
    touch_profile,
)
from empathy_rules.dialogue import Conversation, InteractionLogWriter, Response, Touch, Turn
from empathy_rules.errors import InputError
from empathy_rules.language import MAX_UTTERANCE
from empathy_rules.text import LineTooLong, read_capped_line, repaired_text

NAME = "chat"
HELP = "talk with the robot in the terminal (scripted input works too)"
COMMANDS = ":touch POSITION, :silence, :explain, :help, :quit"
HELP_TEXT = """\
  type an answer and press Enter; an empty line or :silence is no answer
  :touch POSITION   touch the robot before answering (head, left-hand, ...; repeatable)
  :silence          answer nothing
  :explain          the last turn's decision trace
  :help             this list
  :quit             end the session (end of input does too)
"""
PROMPT = "> "
HISTORY_LENGTH = 1000
OFF = ("", "off", "none", "no")

CLOCK: Callable[[], float] = time.monotonic
"""The session's clock (seconds); tests replace it to type an answer late without waiting."""

Reader = Callable[[], str | None]
"""Reads one answer line (without its newline), or None at the end of input."""


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    add_session_options(parser)
    parser.add_argument(
        "--session",
        default=None,
        help="session id in the log (default: a unique name: robot, UTC time, process, suffix)",
    )
    add_answer_window_option(parser)
    add_touch_recording_option(parser)
    parser.add_argument(
        "--history",
        metavar="FILE",
        default=None,
        help="readline history at a terminal (default: "
        "$XDG_CACHE_HOME/empathy_rules/chat_history; `off`: none)",
    )


def default_history() -> Path:
    """Where a terminal session keeps its answer history unless ``--history`` says otherwise."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "empathy_rules" / "chat_history"


def history_file(choice: str | None) -> Path | None:
    """The history file ``--history`` chooses (None: keep no history)."""
    if choice is None:
        return default_history()
    if choice.strip().lower() in OFF:
        return None
    return Path(choice).expanduser()


def terminal_reader(history: Path | None) -> tuple[Reader, Callable[[], None]]:
    """Read with :func:`input` (readline editing and history); returns (read, save history)."""
    try:
        import readline  # noqa: PLC0415 - line editing only for a terminal session
    except ImportError:  # no readline on this platform: plain input()
        readline = None  # type: ignore[assignment]
    if readline is not None and history is not None:
        readline.set_history_length(HISTORY_LENGTH)
        with contextlib.suppress(OSError, ValueError):
            readline.read_history_file(history)

    def read() -> str | None:
        try:
            return repaired_text(input(PROMPT))
        except EOFError:
            return None

    def save() -> None:
        if readline is None or history is None:
            return
        with contextlib.suppress(OSError, ValueError):
            history.parent.mkdir(parents=True, exist_ok=True)
            readline.write_history_file(history)

    return read, save


def stream_reader(stdin: TextIO) -> Reader:
    """Read scripted answers, one line of ``stdin`` each; a line is capped as it is read (at
    the engine's utterance limit), so a 300 MB line is never held whole: it is an error."""

    def read() -> str | None:
        try:
            line = read_capped_line(stdin, MAX_UTTERANCE + 1)  # room for a CR LF
        except LineTooLong as exc:
            raise InputError(str(exc)) from None
        return repaired_text(line.rstrip("\r\n")) if line else None

    return read


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run the session until :quit or end of input."""
    kb = load_rules(args)
    stdin: TextIO = getattr(args, "stdin", None) or sys.stdin
    questions = [kb.question(q).id for q in args.question] or sorted(kb.questions)
    if not questions:
        err.write("the rule set has no conditional questions\n")
        return 1
    log = InteractionLogWriter(args.log) if args.log else None
    save_history: Callable[[], None] = _keep_no_history
    try:
        conversation = Conversation(
            kb,
            policy=args.policy,
            seed=args.seed,
            log=log,
            session=args.session,
            speech_order=args.speech_order,
            answer_window=args.answer_window,
            clock=CLOCK,
        )
        # input() is what readline hooks: use it when the session's stdin is the terminal
        if stdin is sys.stdin and _isatty(stdin):
            read, save_history = terminal_reader(history_file(args.history))
        else:
            read = _echoed(stream_reader(stdin), out)
        recorded = (
            read_touch_recording(args.touch_recording, touch_profile(kb.devices))
            if args.touch_recording
            else []
        )
        out.write(f"(answer the robot; commands: {COMMANDS})\n")
        return _session(conversation, questions, read, out, _Replay(recorded))
    finally:
        save_history()
        if log is not None:
            log.close()


def _echoed(read: Reader, out: TextIO) -> Reader:
    """Scripted input shown after ``you:``, as a person at a terminal would see it."""

    def echo() -> str | None:
        line = read()
        if line is not None:
            out.write(f"you: {line}\n")
        return line

    return echo


def _keep_no_history() -> None:
    """Scripted input keeps no history."""


def _isatty(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


def _reply(
    conversation: Conversation,
    last: Response | None,
    turn: Turn,
    utterance: str | None,
    touches: list[Touch],
    said: float,
) -> Response:
    """The robot's reply, or, after it asked "was that a yes?", the clarified one."""
    if last is not None and last.needs_clarification and last.turn is turn:
        return conversation.clarify(last, utterance)
    return conversation.respond(turn, utterance, touches, said_at=said)


class _Replay:
    """A touch recording played along the session: its t = 0 is when the first question is
    asked, and each contact goes to the turn it happened in (onset in the turn, by the time
    the person answers), once."""

    def __init__(self, recorded: list[RecordedTouch]) -> None:
        self.pending = sorted(recorded, key=lambda e: e.onset)
        self.start: float | None = None

    def asked(self, turn: Turn) -> None:
        if self.start is None:
            self.start = turn.asked_at

    def touches(self, turn: Turn, said: float) -> list[Touch]:
        """The recorded contacts between the question and the answer (then used up)."""
        if self.start is None or not self.pending:
            return []
        begin, now = turn.asked_at - self.start, said - self.start
        self.pending = [e for e in self.pending if e.onset >= begin]
        taken = [e for e in self.pending if e.onset <= now]
        self.pending = self.pending[len(taken) :]
        return [e.as_touch(self.start) for e in taken]


def _session(
    conversation: Conversation,
    questions: list[str],
    read: Reader,
    out: TextIO,
    replay: _Replay,
) -> int:
    last: Response | None = None
    number = 0
    while True:
        turn = conversation.ask(questions[number % len(questions)])
        replay.asked(turn)
        number += 1
        out.write(f"robot: {turn.speech}\n")
        touches: list[Touch] = []
        while True:
            out.flush()
            line = read()
            if line is None:
                return 0
            text = line.strip()
            if text == ":quit":
                return 0
            if text in (":help", ":?"):
                out.write(HELP_TEXT)
                continue
            if text == ":explain":
                out.write((last.trace.explain() if last else "(no turn yet)") + "\n")
                continue
            if text.startswith(":touch"):
                position = text[len(":touch") :].strip()
                if not position:
                    out.write("usage: :touch POSITION\n")
                    continue
                try:
                    where = conversation.touch_positions.resolve(position)
                    touches.append(Touch(where, onset=conversation.clock()))
                except InputError as exc:
                    out.write(f"error: {exc}\n")
                continue
            if text.startswith(":") and text != ":silence":
                out.write(f"unknown command {text}; commands: {COMMANDS}\n")
                continue
            utterance = None if text in (":silence", "") else line
            said = conversation.clock()
            touches += replay.touches(turn, said)
            try:
                last = _reply(conversation, last, turn, utterance, touches, said)
            except InputError as exc:
                out.write(f"error: {exc}\n")
                continue
            if last.needs_clarification:
                out.write(f"robot: {last.text}\n")
                continue
            _say_if_late(turn, last, said, out)
            attrs = ", ".join(
                a for a in (last.answer and last.answer.value, last.touch and last.touch.value) if a
            )
            out.write(f"robot: {last.text}  ({attrs})\n")
            break


def _say_if_late(turn: Turn, response: Response, said: float, out: TextIO) -> None:
    """Lateness is shown when it happens, not only in ``:explain``."""
    end = turn.window[1]
    ignored = response.trace.touch is not None and bool(response.trace.touch.ignored)
    if not response.trace.late and not ignored:
        return
    what = "your answer was read as silence" if response.trace.late else "touches ignored"
    if response.trace.late and ignored:
        what += ", touches ignored"
    out.write(
        f"(late: {said - turn.asked_at:.1f} s after the question; the answer window is "
        f"{turn.seconds:g} s ({said - end:.1f} s over): {what})\n"
    )
