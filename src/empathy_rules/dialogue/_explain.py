"""A trace as numbered steps a person reads: every step of the algorithm, in order, and why.

Rendering is lazy and pure: nothing here runs while the engine decides. The steps are those
of :meth:`~empathy_rules.dialogue.Trace.explain`: 1 utterance, 2 grammar, 3 intention,
4 MEANING(u), 5 MATCH (the part of the utterance that answered, and the is-a chain that made
it match), 6 MEANING(a) (or why no touch was read, and the touches that were ignored),
7 PRIORITY (or why none was used), the two replies with the ``when:`` variant that fired,
and 8 the reply. A step that did not run says so and why.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from typing import TYPE_CHECKING, Protocol

from empathy_rules.dialogue._clarify import Clarifier
from empathy_rules.errors import InputError
from empathy_rules.language import language

if TYPE_CHECKING:
    from empathy_rules.attributes import AnswerAttribute
    from empathy_rules.dialogue._touch import Touch, TouchReading
    from empathy_rules.knowledge import CompiledRuleSet, ConceptHierarchy, ConditionalQuestion
    from empathy_rules.knowledge import Reply as ReplySpec
    from empathy_rules.language import Answer, Meaning

__all__ = ["explain", "is_a_chain"]


class _Cell(Protocol):
    @property
    def table(self) -> str | None: ...
    @property
    def answer(self) -> str: ...
    @property
    def touch(self) -> str: ...
    @property
    def use(self) -> str: ...
    @property
    def case(self) -> int | None: ...
    @property
    def explicit(self) -> bool: ...


class _Renderer(Protocol):
    @property
    def concepts(self) -> ConceptHierarchy: ...
    @property
    def meaning_concepts(self) -> Sequence[str | None]: ...


class Trace(Protocol):
    """What :func:`explain` reads of a :class:`~empathy_rules.dialogue.Trace` (which imports
    this module, so it is described here rather than imported)."""

    @property
    def policy(self) -> str: ...
    @property
    def question(self) -> str: ...
    @property
    def step(self) -> str: ...
    @property
    def utterance(self) -> str | None: ...
    @property
    def late(self) -> bool: ...
    @property
    def meaning(self) -> Meaning | None: ...
    @property
    def answer(self) -> AnswerAttribute | None: ...
    @property
    def touch(self) -> TouchReading | None: ...
    @property
    def cell(self) -> _Cell | None: ...
    @property
    def chosen(self) -> str: ...
    @property
    def variant(self) -> int | None: ...
    @property
    def gir(self) -> bool: ...
    @property
    def reply(self) -> str: ...
    @property
    def action_spec(self) -> ReplySpec | None: ...
    @property
    def utterance_spec(self) -> ReplySpec | None: ...
    @property
    def action_reply(self) -> str | None: ...
    @property
    def utterance_reply(self) -> str | None: ...
    @property
    def renderer(self) -> _Renderer | None: ...
    @property
    def rule_set(self) -> CompiledRuleSet | None: ...
    @property
    def unheeded(self) -> tuple[Touch, ...]: ...


_ANY = "*"


def is_a_chain(concepts: ConceptHierarchy, concept: str, ancestor: str) -> tuple[str, ...] | None:
    """The shortest is-a path from ``concept`` up to ``ancestor`` (None if it is not one)."""
    if concept not in concepts or ancestor not in concepts:
        return None
    if concept == ancestor:
        return (concept,)
    if not concepts.is_a(concept, ancestor):
        return None
    came_from: dict[str, str | None] = {concept: None}
    queue = deque([concept])
    while queue:
        current = queue.popleft()
        for parent in concepts.parents(current):
            if parent in came_from:
                continue
            came_from[parent] = current
            if parent == ancestor:
                chain = [parent]
                step: str | None = current
                while step is not None:
                    chain.append(step)
                    step = came_from[step]
                return tuple(reversed(chain))
            queue.append(parent)
    return None  # pragma: no cover - is_a said it is one


def _chain_text(chain: tuple[str, ...]) -> str:
    return " is-a ".join(chain)


def explain(trace: Trace) -> str:
    """The trace as numbered, human-readable steps, every step of the algorithm in order."""
    kb = trace.rule_set
    question = kb.questions.get(trace.question) if kb is not None else None
    lines = [f"policy {trace.policy}: {trace.step} for {trace.question}"]
    lines += _speech_steps(trace, kb, question)
    lines.append(_touch_step(trace, question))
    lines.append(_priority_step(trace))
    lines += _reply_lines(trace)
    gir = " (GIR's reply)" if trace.gir else ""
    lines.append(f"8. reply ({trace.chosen}{gir}): {trace.reply!r}")
    return "\n".join(lines)


def _speech_steps(
    trace: Trace, kb: CompiledRuleSet | None, question: ConditionalQuestion | None
) -> list[str]:
    """Steps 1-5: the utterance, its reading and MATCH."""
    said = "(silence)" if trace.utterance is None else repr(trace.utterance)
    meaning = trace.meaning
    if meaning is None:
        why = (
            "the experimenter observed the answer"
            if trace.step == "WIZARD"
            else f"policy {trace.policy} does not use speech"
        )
        lines = [f"1. utterance {said}"]
        lines += [f"{n}. {name}: not read ({why})" for n, name in _SKIPPED]
        if trace.answer is not None:
            lines.append(
                f"5. MATCH: observed C_u1 = [{trace.answer.value}, {trace.question}] ({why})"
            )
        else:
            lines.append(f"5. MATCH: not done ({why})")
        return lines
    late = " (after the answer window: read as silence)" if trace.late else ""
    lines = [f"1. utterance {said}{late}"]
    heard = None if trace.late else trace.utterance
    quoted = _quote(heard, meaning.span)
    lines.append(
        f"2. grammar: shape {meaning.shape or '-'}, span {meaning.span}{quoted}, "
        f"confidence {meaning.confidence:.2f}" + (" (partial)" if meaning.partial else "")
    )
    lines.append(f"3. intention: {meaning.intention or '-'}")
    c1, c2 = (c or "NULL" for c in meaning.concepts)
    lines.append(f"4. MEANING(u) = [{c1}, {c2}]" + (", negated" if meaning.negated else ""))
    if trace.answer is not None:
        lines.append(
            f"5. MATCH(C_u, C) → C_u1 = [{trace.answer.value}, {trace.question}]"
            + _why_match(kb, question, meaning, heard)
        )
    return lines


_SKIPPED = ((2, "grammar"), (3, "intention"), (4, "MEANING(u)"))


def _quote(utterance: str | None, span: tuple[int, int] | None) -> str:
    if utterance is None or span is None:
        return ""
    return f" {utterance[span[0] : span[1]]!r}"


def _why_match(
    kb: CompiledRuleSet | None,
    question: ConditionalQuestion | None,
    meaning: Meaning,
    utterance: str | None,
) -> str:
    """The part of the utterance that answered, MATCH's reason, and the is-a chain."""
    if kb is None or question is None:
        return ""
    found, span = _answering_clause(kb, question, meaning, utterance)
    parts: list[str] = []
    concepts = meaning.concepts
    if found is not None:
        if span is not None and utterance is not None:
            parts.append(f"answered by {utterance[span[0] : span[1]]!r} at span {span}")
        parts.append(f"{found.reason}, confidence {found.confidence:.2f}")
        if found.clause is not None and found.clause < len(meaning.clauses):
            concepts = meaning.clauses[found.clause].concepts
    because = _because(kb.concepts, question, concepts)
    if because:
        parts.append(because)
    return (": " + "; ".join(parts)) if parts else ""


def _answering_clause(
    kb: CompiledRuleSet,
    question: ConditionalQuestion,
    meaning: Meaning,
    utterance: str | None,
) -> tuple[Answer | None, tuple[int, int] | None]:
    """The relevance layer's answer and the character span of the clause that decided it."""
    found = Clarifier(kb).match(question, meaning)
    if found is None or found.clause is None or utterance is None:
        return found, None
    if found.clause >= len(meaning.clauses):
        return found, None
    lo, hi = meaning.clauses[found.clause].span
    if lo < 0:
        return found, meaning.span
    try:
        spans = language(kb, meaning.language or None).engine.tokenize(utterance).spans
    except InputError:
        return found, None
    if hi >= len(spans):
        return found, None
    return found, (spans[lo][0], spans[hi][1])


def _because(
    concepts: ConceptHierarchy, question: ConditionalQuestion, pair: tuple[str | None, str | None]
) -> str:
    """Why the concepts relate to the question: an is-a chain or a contrast with its focus,
    else the answer's own polarity (is-a AFFIRMATIVE / NEGATIVE)."""
    focus = question.focus
    first, second = pair
    for concept in (second, first):
        if concept is None or concept not in concepts:
            continue
        if concepts.contrasts(concept, focus) or concepts.contrasts(focus, concept):
            return f"{concept} contrasts {focus} (the question's focus)"
        chain = is_a_chain(concepts, concept, focus)
        if chain is not None:
            if len(chain) == 1:
                return f"{concept} is the question's focus"
            return f"{_chain_text(chain)} (the question's focus)"
    if first is not None:
        for polar in ("NEGATIVE", "AFFIRMATIVE"):
            chain = is_a_chain(concepts, first, polar)
            if chain is not None and len(chain) > 1:
                return _chain_text(chain)
    return ""


def _touch_step(trace: Trace, question: ConditionalQuestion | None) -> str:
    """Step 6: MEANING(a) and MATCH for the touches, or why no touch was read."""
    reading = trace.touch
    unheeded = trace.unheeded
    if reading is not None:
        a1, a2 = (c or "NULL" for c in reading.concepts)
        ignored = ""
        if reading.ignored:
            where = ", ".join(t.position for t in reading.ignored)
            ignored = f", {len(reading.ignored)} outside the window ({where})"
        source = (
            "observed by the experimenter"
            if trace.step == "WIZARD"
            else f"from {len(reading.considered)} touch(es){ignored}"
        )
        return (
            f"6. MEANING(a) = [{a1}, {a2}] {source}"
            f" → C_a1 = [{reading.attribute.value}, {trace.question}]"
        )
    if question is not None and not question.is_touch_request:
        why = f"`{trace.question}` is no touch request (Step 2 → Step 3)"
    elif trace.step == "WIZARD":
        why = "the experimenter observed no touch"
    else:
        why = f"policy {trace.policy} does not use touch"
    if unheeded:
        where = ", ".join(t.position for t in unheeded)
        return f"6. MEANING(a): not read, {why}; touch ignored: {where}"
    return f"6. MEANING(a): not read, {why}"


def _priority_step(trace: Trace) -> str:
    """Step 7: the PRIORITY cell, or why none decided."""
    cell = trace.cell
    if cell is not None:
        case = f", case {cell.case}" if cell.case else ""
        source = "the question's own choice" if cell.explicit else f"{cell.table}"
        return f"7. PRIORITY({cell.answer}, {cell.touch}) = {cell.use} ({source}{case})"
    if trace.chosen == "policy":
        return f"7. PRIORITY: not used, policy {trace.policy} speaks its own touch reply"
    return "7. PRIORITY: not used, Step 3 speaks the question's REPLY(C_u1)"


def _reply_lines(trace: Trace) -> list[str]:
    """REPLY(C_a1) and REPLY(C_u1) as they would be spoken, the chosen one with its variant."""
    action = _show(trace.action_reply)
    spoken = _show(trace.utterance_reply)
    if trace.chosen == "action":
        action += _variant(trace, trace.action_spec)
    elif trace.chosen == "utterance":
        spoken += _variant(trace, trace.utterance_spec)
    return [f"   REPLY(C_a1) = {action}", f"   REPLY(C_u1) = {spoken}"]


def _variant(trace: Trace, spec: ReplySpec | None) -> str:
    """Which variant of a reply was spoken and, for a ``when:`` variant, why it fired."""
    index = trace.variant
    if spec is None or index is None or not 0 <= index < len(spec.rules):
        return ""
    count = len(spec.rules)
    rule = spec.rules[index]
    where = f"variant {index + 1} of {count}"
    if rule.when is None:
        return f" ({where}, the default)" if count > 1 else ""
    wanted = ", ".join("NULL" if w is None else w for w in rule.when)
    renderer = trace.renderer
    reasons: list[str] = []
    if renderer is not None:
        got = (*renderer.meaning_concepts, None, None)
        for want, have in zip(rule.when, got, strict=False):
            if want is None or want == _ANY or have is None:
                continue
            chain = is_a_chain(renderer.concepts, have, want)
            if chain is not None and len(chain) > 1:
                reasons.append(_chain_text(chain))
    because = f": {'; '.join(reasons)}" if reasons else ""
    return f" ({where}, when: [{wanted}]{because})"


def _show(text: str | None) -> str:
    return "NULL" if text is None else repr(text)
