"""The Wizard-of-Oz console of paper 000 §4.1: the experimenter observes, the robot replies.

The robot asks (SPEECH(c_qi)); the experimenter types the attributes they observed, one line
per turn::

    affirmative touched                 answer and touch attribute
    nothing mis-touched left-hand       MIS-TOUCHED names the position touched
    negative                            a question that is no touch request
    TC5                                 a test condition of the questionnaire (Table 5)
    others non-touched -- I am tired    optional: what the subject said, after ``--``

and the robot plays the reply of its policy. Every turn is logged like an automatic one by
the conversation engine, marked ``"wizard": true``. Commands: ``:question ID`` (ask this
next), ``:help``, ``:quit``. Short forms: a/yes, neg/no, -/nothing/silence, o/other;
t/touched, m/mis, x/non.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, TextIO

from empathy_rules._untrusted import LineTooLong, read_capped_line, repaired_text
from empathy_rules.errors import InputError
from empathy_rules.experiments._questionnaire import Condition

if TYPE_CHECKING:
    from empathy_rules.dialogue import Conversation

__all__ = ["WizardConsole", "WizardEntry", "parse_wizard_line"]

_MAX_ENTRY = 64 * 1024
"""Longest line the console reads (an observation entry is a few words)."""

_ANSWERS = {
    "a": "AFFIRMATIVE", "yes": "AFFIRMATIVE", "affirmative": "AFFIRMATIVE",
    "neg": "NEGATIVE", "no": "NEGATIVE", "negative": "NEGATIVE",
    "-": "NOTHING", "nothing": "NOTHING", "silence": "NOTHING", "none": "NOTHING",
    "o": "OTHERS", "other": "OTHERS", "others": "OTHERS",
}  # fmt: skip
_TOUCHES = {
    "t": "TOUCHED", "touched": "TOUCHED",
    "m": "MIS-TOUCHED", "mis": "MIS-TOUCHED", "mis-touched": "MIS-TOUCHED",
    "x": "NON-TOUCHED", "non": "NON-TOUCHED", "non-touched": "NON-TOUCHED",
}  # fmt: skip
HELP = (
    "enter: ANSWER [TOUCH [POSITION]] [-- what was said], or a TC id; ANSWER: affirmative, "
    "negative, nothing, others; TOUCH: touched, mis-touched POSITION, non-touched; "
    "commands: :question ID, :help, :quit"
)


@dataclass(frozen=True)
class WizardEntry:
    """What the experimenter observed for one turn."""

    answer: str
    touch: str | None = None
    touched: str | None = None
    utterance: str | None = None


def parse_wizard_line(
    line: str,
    *,
    conditions: Mapping[str, Condition] | None = None,
    mis_touch_position: str | None = None,
) -> WizardEntry:
    """Parse one experimenter line (see the module docstring); raises :class:`InputError`."""
    text, _, said = line.partition("--")
    words = text.split()
    utterance = said.strip() or None
    if not words:
        raise InputError("empty entry; " + HELP)
    table = {k.upper().replace("_", ""): v for k, v in (conditions or {}).items()}
    condition = table.get(words[0].upper().replace("_", ""))
    if condition is not None:
        return _condition_entry(condition, words, utterance, mis_touch_position)
    return _attribute_entry(text, words, utterance, mis_touch_position)


def _condition_entry(
    condition: Condition, words: list[str], utterance: str | None, mis_touch_position: str | None
) -> WizardEntry:
    """``TC3 [POSITION]``: a test condition's answer and touch attributes."""
    if condition.answer is None:
        raise InputError(f"condition `{condition.id}` sets no answer attribute")
    touched = words[1].upper() if len(words) > 1 else None
    if condition.touch == "MIS-TOUCHED" and touched is None:
        touched = mis_touch_position
    if condition.touch == "MIS-TOUCHED" and touched is None:
        raise InputError(f"{condition.id} is MIS-TOUCHED: name the position touched")
    return WizardEntry(condition.answer, condition.touch, touched, utterance)


def _attribute_entry(
    text: str, words: list[str], utterance: str | None, mis_touch_position: str | None
) -> WizardEntry:
    """``ANSWER [TOUCH [POSITION]]``: the attributes written out."""
    answer = _ANSWERS.get(words[0].lower())
    if answer is None:
        raise InputError(f"unknown answer `{words[0]}`; " + HELP)
    touch = touched = None
    if len(words) > 1:
        touch = _TOUCHES.get(words[1].lower())
        if touch is None:
            raise InputError(f"unknown touch attribute `{words[1]}`; " + HELP)
    if len(words) > 2:
        if touch != "MIS-TOUCHED":
            raise InputError(f"only MIS-TOUCHED takes a position (got `{' '.join(words[2:])}`)")
        touched = words[2].upper()
    if len(words) > 3:
        raise InputError(f"too many words: `{text.strip()}`; " + HELP)
    if touch == "MIS-TOUCHED" and touched is None:
        touched = mis_touch_position
        if touched is None:
            raise InputError("MIS-TOUCHED needs the position that was touched")
    return WizardEntry(answer, touch, touched, utterance)


class WizardConsole:
    """The experimenter's loop over a :class:`~empathy_rules.dialogue.Conversation`.

    Reads one line per turn from ``stdin`` and writes the robot's speech and reply to
    ``stdout``; a line that cannot be used is answered with a message and asked again.
    ``mis_touch_position`` is the position a MIS-TOUCHED entry that names none means; it must
    be one the conversation's :attr:`~empathy_rules.dialogue.Conversation.touch_positions`
    accept (checked here, once).
    """

    def __init__(
        self,
        conversation: Conversation,
        questions: Sequence[str],
        *,
        stdin: TextIO,
        stdout: TextIO,
        conditions: Sequence[Condition] = (),
        mis_touch_position: str | None = None,
        prompt: bool = False,
    ) -> None:
        if not questions:
            raise InputError("the wizard needs at least one question to ask")
        if mis_touch_position is not None:
            try:
                conversation.touch_positions.resolve(mis_touch_position)
            except InputError as exc:
                raise InputError(f"mis-touch position: {exc}") from None
        self.conversation = conversation
        self.questions = list(questions)
        self.stdin, self.stdout = stdin, stdout
        self.conditions = {c.id: c for c in conditions}
        self.mis_touch_position = mis_touch_position
        self.prompt = prompt

    def run(self, *, turns: int | None = None) -> int:
        """Run until ``:quit``, end of input or ``turns`` turns; returns the turns completed."""
        done = 0
        following: str | None = None
        out = self.stdout
        out.write(f"(wizard of Oz, policy {self.conversation.policy.name}; {HELP})\n")
        while turns is None or done < turns:
            question = following or self.questions[done % len(self.questions)]
            following = None
            turn = self.conversation.ask(question)
            out.write(f"robot: {turn.speech}\n")
            while True:
                if self.prompt:
                    out.write("observed> ")
                out.flush()
                try:  # capped as it is read: an endless line is never held whole
                    line = read_capped_line(self.stdin, _MAX_ENTRY)
                except LineTooLong as exc:
                    out.write(f"?? {exc}\n")
                    continue
                if not line:
                    return done
                text = repaired_text(line).strip()
                if not text:
                    continue
                if text == ":quit":
                    return done
                if text == ":help":
                    out.write(HELP + "\n")
                    continue
                if text.startswith(":question"):
                    wanted = text[len(":question") :].strip()
                    try:
                        following = self.conversation.kb.question(wanted).id
                    except InputError as exc:
                        out.write(f"?? {exc}\n")
                        continue
                    out.write(f"(next question: {following})\n")
                    continue
                try:
                    entry = parse_wizard_line(
                        text, conditions=self.conditions, mis_touch_position=self.mis_touch_position
                    )
                    touch_request = turn.question.is_touch_request
                    response = self.conversation.respond_attributes(
                        turn,
                        answer=entry.answer,
                        touch=entry.touch if touch_request else None,
                        touched=entry.touched if touch_request else None,
                        utterance=entry.utterance,
                    )
                except InputError as exc:
                    out.write(f"?? {exc}\n")
                    continue
                if entry.touch is not None and not touch_request:
                    out.write(f"(touch ignored: `{turn.question.id}` is no touch request)\n")
                out.write(f"robot: {response.text}\n")
                done += 1
                break
        return done
