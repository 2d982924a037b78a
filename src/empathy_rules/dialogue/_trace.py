"""One trace per turn: grammar match → intention → concepts → MATCH → touch → PRIORITY → reply.

The :class:`Trace` is the turn's one decision record: the conversation builds it as it
decides, the :class:`~empathy_rules.dialogue.Response` carries it, and ``explain``, the
logs, ``--json`` and the rule tests all read it. Rendering the reply not chosen happens
only when someone asks for it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

from empathy_rules.attributes import AnswerAttribute
from empathy_rules.dialogue._touch import TouchReading
from empathy_rules.knowledge import Cell, ConceptHierarchy, Reply

if TYPE_CHECKING:
    from empathy_rules.language import Meaning

__all__ = ["CellChoice", "Renderer", "Trace"]


class Renderer(NamedTuple):
    """Turns a REPLY into text for one turn: picks the variant, fills placeholders, or GIR."""

    concepts: ConceptHierarchy
    meaning_concepts: tuple[str | None, str | None]
    values: Mapping[str, str]
    meaning: Meaning | None

    def __call__(self, reply: Reply) -> tuple[str, int, bool]:
        """(text, variant index, whether GIR's reply was used)."""
        rule = reply.select(self.meaning_concepts, self.concepts)
        index = reply.rules.index(rule)
        meaning = self.meaning
        if rule.gir and meaning is not None and meaning.reply:
            return meaning.reply, index, True
        return rule.template.render(self.values), index, False


@dataclass(frozen=True, slots=True)
class CellChoice:
    """The PRIORITY cell a touch request's turn landed in, and whose reply it chose."""

    table: str | None
    answer: str
    touch: str
    use: str
    case: int | None
    explicit: bool

    def to_json(self) -> dict[str, Any]:
        """The log's shape of the cell."""
        return {
            "table": self.table,
            "answer": self.answer,
            "touch": self.touch,
            "use": self.use,
            "case": self.case,
            "explicit": self.explicit,
        }


class Trace(NamedTuple):
    """Everything that decided one reply, in the order the algorithm decided it.

    A NamedTuple, not a dataclass: it is built on every turn, and a tuple is built in a
    fifth of the time a frozen dataclass's ``__init__`` takes for its eighteen fields.
    """

    policy: str
    question: str
    step: str
    """``DBC`` (Step 3), ``TBC`` (Steps 4-5), ``TOUCH-ONLY`` or ``WIZARD``."""
    utterance: str | None
    late: bool
    meaning: Meaning | None
    answer: AnswerAttribute | None
    touch: TouchReading | None
    priority_cell: Cell | None
    """The question's PRIORITY cell the turn landed in (see :attr:`cell`)."""
    table: str | None
    """The PRIORITY table the question uses."""
    chosen: str
    """``action``, ``utterance`` or ``policy`` (a touch-only policy's own reply)."""
    variant: int | None
    gir: bool
    reply: str
    action_spec: Reply | None = None
    utterance_spec: Reply | None = None
    policy_text: str | None = None
    renderer: Renderer | None = None

    def __repr__(self) -> str:
        shown = ("policy", "question", "step", "utterance", "answer", "chosen", "reply")
        return "Trace(" + ", ".join(f"{k}={getattr(self, k)!r}" for k in shown) + ")"

    @property
    def cell(self) -> CellChoice | None:
        """The PRIORITY cell the turn landed in and whose reply it chose (touch requests)."""
        c = self.priority_cell
        if c is None:
            return None
        return CellChoice(self.table, c.answer, c.touch, c.use.value, c.case, c.explicit)

    @property
    def action_reply(self) -> str | None:
        """REPLY(C_a1) as it would be spoken (None is NULL or not applicable)."""
        if self.policy_text is not None:
            return self.policy_text
        return self._render(self.action_spec)

    @property
    def utterance_reply(self) -> str | None:
        """REPLY(C_u1) as it would be spoken (None when speech was not used)."""
        return self._render(self.utterance_spec)

    def _render(self, reply: Reply | None) -> str | None:
        if reply is None or self.renderer is None:
            return None
        return self.renderer(reply)[0]

    def to_json(self) -> dict[str, Any]:
        """A JSON-compatible record of every step."""
        meaning = self.meaning
        return {
            "step": self.step,
            "policy": self.policy,
            "question": self.question,
            "utterance": self.utterance,
            "late": self.late,
            "grammar": None
            if meaning is None
            else {
                "shape": meaning.shape,
                "span": meaning.span,
                "partial": meaning.partial,
                "confidence": meaning.confidence,
            },
            "intention": None if meaning is None else meaning.intention,
            "concepts": None if meaning is None else list(meaning.concepts),
            "negated": None if meaning is None else meaning.negated,
            "answer": None if self.answer is None else self.answer.value,
            "touch": None
            if self.touch is None
            else {
                "attribute": self.touch.attribute.value,
                "meaning": list(self.touch.concepts),
                "touched": self.touch.touched,
                "considered": [t.to_json() for t in self.touch.considered],
                "ignored": [t.to_json() for t in self.touch.ignored],
            },
            "cell": None if self.cell is None else self.cell.to_json(),
            "replies": {"action": self.action_reply, "utterance": self.utterance_reply},
            "chosen": self.chosen,
            "variant": self.variant,
            "gir": self.gir,
            "reply": self.reply,
        }

    def explain(self) -> str:
        """The trace as numbered, human-readable steps."""
        lines = [f"policy {self.policy}: {self.step} for {self.question}"]
        meaning = self.meaning
        if meaning is not None:
            said = "(silence)" if self.utterance is None else repr(self.utterance)
            late = " (after the answer window: read as silence)" if self.late else ""
            lines.append(f"1. utterance {said}{late}")
            lines.append(
                f"2. grammar: shape {meaning.shape or '-'}, span {meaning.span}, "
                f"confidence {meaning.confidence:.2f}" + (" (partial)" if meaning.partial else "")
            )
            lines.append(f"3. intention: {meaning.intention or '-'}")
            c1, c2 = (c or "NULL" for c in meaning.concepts)
            lines.append(f"4. MEANING(u) = [{c1}, {c2}]" + (", negated" if meaning.negated else ""))
            if self.answer is not None:
                lines.append(f"5. MATCH(C_u, C) → C_u1 = [{self.answer.value}, {self.question}]")
        if self.touch is not None:
            a1, a2 = (c or "NULL" for c in self.touch.concepts)
            ignored = (
                f", {len(self.touch.ignored)} outside the window" if self.touch.ignored else ""
            )
            lines.append(
                f"6. MEANING(a) = [{a1}, {a2}] from {len(self.touch.considered)} touch(es)"
                f"{ignored} → C_a1 = [{self.touch.attribute.value}, {self.question}]"
            )
        cell = self.cell
        if cell is not None:
            case = f", case {cell.case}" if cell.case else ""
            source = "the question's own choice" if cell.explicit else f"{cell.table}"
            lines.append(f"7. PRIORITY({cell.answer}, {cell.touch}) = {cell.use} ({source}{case})")
        lines.append(f"   REPLY(C_a1) = {_show(self.action_reply)}")
        lines.append(f"   REPLY(C_u1) = {_show(self.utterance_reply)}")
        gir = " (GIR's reply)" if self.gir else ""
        lines.append(f"8. reply ({self.chosen}{gir}): {self.reply!r}")
        return "\n".join(lines)


def _show(text: str | None) -> str:
    return "NULL" if text is None else repr(text)
