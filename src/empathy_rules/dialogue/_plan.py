"""What a question's turns keep deriving, derived once per question and shared by sessions.

A turn's decision (the step, the PRIORITY cell, the reply variant and its text) is a pure
function of the question, the policy, the answer and touch attributes, the touched position
and the meaning's concepts; the reply's placeholders a function of the touched position;
whether a touch is at the requested position a function of the position. A
:class:`QuestionPlan` remembers these per question of one compiled rule set: a bounded table
of derived data keyed by the question's identity (the plan holds its question and rule set,
so the key stays those objects'), like the language's shared MATCH judges. Every value in it
is immutable and computed from immutable knowledge, so sessions and threads share it safely.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, TypeVar

from empathy_rules.dialogue._policies import TouchSelection
from empathy_rules.dialogue._touch import Touch, TouchReading, is_plain, read_touches

if TYPE_CHECKING:
    from empathy_rules.dialogue._policies import Policy
    from empathy_rules.knowledge import Cell, CompiledRuleSet, ConditionalQuestion, Reply

__all__ = ["ENTRIES_LIMIT", "Decision", "QuestionPlan", "plan_of"]

Decision = tuple[
    str, "Cell | None", str, "int | None", bool, str, "Reply | None", "Reply | None", "str | None"
]
"""(step, cell, chosen, variant, gir, text, REPLY(C_a1), REPLY(C_u1), the policy's text)."""

_PLANS_LIMIT = 512
"""Questions with a plan (then the table starts again)."""
ENTRIES_LIMIT = 4096
"""Decisions, labels or positions one plan remembers (then that memo starts again)."""

K = TypeVar("K")
V = TypeVar("V")


class QuestionPlan:
    """One question's derived data: decisions per policy, reply labels, requested positions."""

    __slots__ = ("_decisions", "_requested", "kb", "labels", "question", "readings", "requested")

    def __init__(self, kb: CompiledRuleSet, question: ConditionalQuestion) -> None:
        self.kb = kb
        self.question = question
        self.requested = question.touch_position
        """The position the question requests a touch at (None: not a touch request)."""
        self._decisions: dict[str, tuple[Policy, dict[tuple[Any, ...], Decision]]] = {}
        self.labels: dict[str | None, dict[str, str]] = {}
        """:meth:`values` by touched position (read directly on a turn's hot path)."""
        self._requested: dict[str, bool] = {}
        self.readings: dict[Touch | str, TouchReading] = {}
        """:meth:`reading` by its key (read directly on a turn's hot path)."""

    def decisions(self, policy: Policy) -> dict[tuple[Any, ...], Decision]:
        """The decisions made under ``policy`` (a memo the conversation fills and reads)."""
        found = self._decisions.get(policy.name)
        if found is None or found[0] is not policy:
            found = self._decisions[policy.name] = (policy, {})
        made = found[1]
        if len(made) >= ENTRIES_LIMIT:
            made.clear()
        return made

    def values(self, touched: str | None) -> dict[str, str]:
        """The reply placeholders: ``requested`` and ``touched`` (the requested position's
        label when nothing else was touched); empty when the question requests no touch."""
        found = self.labels.get(touched)
        if found is None:
            requested = self.question.touch_position
            if requested is None:
                found = {}
            else:
                label = self.kb.concepts.label
                wanted = label(requested)
                found = {"requested": wanted, "touched": label(touched) if touched else wanted}
            _keep(self.labels, touched, found)
        return found

    def is_requested(self, position: str) -> bool:
        """True when a touch at ``position`` is-a the requested position (a touch request)."""
        found = self._requested.get(position)
        if found is None:
            requested = self.question.touch_position
            assert requested is not None  # only a touch request reads touches
            found = _keep(self._requested, position, self.kb.concepts.is_a(position, requested))
        return found

    def reading(self, touch: Touch) -> TouchReading:
        """MEANING(a) and MATCH of one touch without an onset (any selection picks it)."""
        key = touch.position if is_plain(touch) else touch  # hashes faster, means the same
        found = self.readings.get(key)
        if found is None:
            requested = self.question.touch_position
            assert requested is not None  # only a touch request reads touches
            reading = read_touches(
                (touch,),
                requested,
                self.kb.concepts,
                window=None,
                selection=TouchSelection.REQUESTED,
                is_requested=self.is_requested,
            )
            found = _keep(self.readings, key, reading)
        return found


def _keep(table: dict[K, V], key: K, value: V) -> V:
    """``value`` remembered under ``key``; a table at its limit is emptied first (bounded)."""
    if len(table) >= ENTRIES_LIMIT:
        table.clear()
    table[key] = value
    return value


_plans: dict[int, QuestionPlan] = {}


def plan_of(kb: CompiledRuleSet, question: ConditionalQuestion) -> QuestionPlan:
    """The shared plan of ``question`` in ``kb``."""
    plan = _plans.get(id(question))
    if plan is None or plan.question is not question or plan.kb is not kb:
        if len(_plans) >= _PLANS_LIMIT:
            _plans.clear()
        plan = _plans[id(question)] = QuestionPlan(kb, question)
    return plan
