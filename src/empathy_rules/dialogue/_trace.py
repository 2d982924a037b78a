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
from empathy_rules.dialogue._explain import explain
from empathy_rules.dialogue._touch import Touch, TouchReading
from empathy_rules.knowledge import Cell, ConceptHierarchy, Reply

if TYPE_CHECKING:
    from empathy_rules.knowledge import CompiledRuleSet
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
    rule_set: CompiledRuleSet | None = None
    """The knowledge base that decided (read only when the trace is explained)."""
    unheeded: tuple[Touch, ...] = ()
    """Touches given on a turn that reads none (a question that requests no touch, or a
    speech-only policy): ignored, and shown as such."""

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
            "unheeded": [t.to_json() for t in self.unheeded],
            "cell": None if self.cell is None else self.cell.to_json(),
            "replies": {"action": self.action_reply, "utterance": self.utterance_reply},
            "chosen": self.chosen,
            "variant": self.variant,
            "gir": self.gir,
            "reply": self.reply,
        }

    def explain(self) -> str:
        """The trace as numbered, human-readable steps: every step in order, and why."""
        return explain(self)
