"""MATCH with relevance: which clause of an answer answers the question, and how surely.

MEANING(u) keeps every clause of an utterance (:attr:`Meaning.clauses`). For a conditional
question c_qi this module judges each clause as the paper's MATCH does — the polarity of
c_u1 (is-a AFFIRMATIVE / NEGATIVE) times its relation to the question (is-a the focus, or
contrasting it) — and then lets *relevance* decide, from the vocabulary's ``relevance:``
data (``docs/language.md``):

1. A clause about someone else (its subject is-a one of ``others``) or about the past (a
   word or marker is-a ``past`` and none is-a ``present``) does not answer, unless the
   question's settings allow it (``others_answer`` / ``past_answers``). A question back to
   the robot (``asking``: its shape, its intention, or a short clause ended by "?") answers
   only through what it presupposes ("could you turn the heating up?").
2. A clause about the question's own topic decides (relation ≠ 0: the focus, its contrast,
   or a concept ``relations`` / ``acts`` list for the focus or the question's speech act);
   of several, the last one (after "but", the later, present clause answers "now"). A
   topic clause of at most ``echo`` words beside an explicit yes/no only echoes the
   question ("Cold, no.").
3. Otherwise an explicit yes/no decides (the last one); a yes/no about an unrelated object
   ("I hate music" to "do you like chocolates?") is not one.
4. Otherwise OTHERS: GIR understands it. A clause left unfinished by unknown words never
   decides, so an unknown word cannot make a yes.

The confidence says how sure the reading is: the share of known words, a partial parse,
corrected spellings, hedges and clauses that disagree all lower it. A question whose
``clarify`` threshold the confidence is below asks once ("Sorry — was that a yes?").
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import TYPE_CHECKING, Any, NamedTuple

from empathy_rules.attributes import AnswerAttribute

if TYPE_CHECKING:
    from empathy_rules.knowledge import ConceptHierarchy, ConditionalQuestion
    from empathy_rules.language._model import (
        ClauseMeaning,
        Meaning,
        QuestionRelevance,
        Relevance,
    )

__all__ = ["Answer", "AnswerMatcher", "answer"]

_AFFIRMATIVE = AnswerAttribute.AFFIRMATIVE.value
_NEGATIVE = AnswerAttribute.NEGATIVE.value
_NOTHING = AnswerAttribute.NOTHING.value
_NONE: frozenset[str] = frozenset()
_NO_ANSWER = (_NOTHING, None)
_NOTHING_ATTR = AnswerAttribute.NOTHING
_OTHERS_ATTR = AnswerAttribute.OTHERS
_new = tuple.__new__
_MIN_COVERAGE = 0.4  # fewer known words than this: not understood (another language, noise)


class Answer(NamedTuple):
    """MATCH's answer attribute C_u1 with its confidence and the clause that decided it.

    ``clause`` indexes :attr:`Meaning.clauses` (None: no clause decided); ``reason`` says
    in a few words why (``topic``, ``yes/no``, ``others``, ``nothing``, ``not understood``).
    A per-turn record: an immutable named tuple.
    """

    attribute: AnswerAttribute
    confidence: float
    clause: int | None
    reason: str

    def summary(self) -> str:
        """One line for traces and ``evaluate``'s misses."""
        at = "" if self.clause is None else f" (clause {self.clause + 1})"
        return f"{self.attribute.value} {self.confidence:.2f}: {self.reason}{at}"


_Info = tuple[int, int, int, int, bool, int]
"""What one concept is to one question: (polarity, relation to the focus, to the wider path,
to the speech act, off-topic as an object, flags ``_OTHER | _PAST | _PRESENT | _HEDGE |
_VISIT | _LATER | _FOREIGN | _CONCEDE``)."""
_OTHER, _PAST, _PRESENT, _HEDGE, _VISIT, _LATER, _FOREIGN, _CONCEDE = 1, 2, 4, 8, 16, 32, 64, 128
_UNKNOWN: _Info = (0, 0, 0, 0, False, 0)
_Verdict = tuple[int, int, int]
"""What one clause is to one question: (polarity, relation, marks); marks are the bits
``_SILENT | _PROMISE`` and, from bit 4 on, its words of another language."""
_SILENT, _PROMISE = 1, 8


class _Judge:
    """The question-dependent half of MATCH for one question.

    Everything it asks of a concept is one lookup in a table filled on the concept's first
    use (:meth:`info`): a pure function of the hierarchy, the question and the relevance
    data, bounded by the hierarchy's size. A judge is shared by every matcher that answers
    the same question of the same knowledge base (see :func:`_judge_of`).
    """

    def __init__(
        self, concepts: ConceptHierarchy, question: ConditionalQuestion, relevance: Relevance
    ) -> None:
        self.concepts = concepts
        self.question = question
        self.relevance = relevance
        self.settings: QuestionRelevance = relevance.of(question.id)
        self.focus = question.focus
        self.path = tuple(c for c in question.path if c in concepts.ancestors)
        polar = [self.settings.relations.get(c) for c in self.path[1:]]
        self.own = [p for c, p in zip(self.path[1:], polar, strict=True) if c == self.focus and p]
        self.wider = [p for c, p in zip(self.path[1:], polar, strict=True) if c != self.focus and p]
        act = relevance.acts.get(self.path[0]) if self.path else None
        self.act = [act] if act else []
        # a request is answered by accepting or refusing it: the robot's own body part
        # ("my feet are cold too") is not what it asks about
        self.by_act = bool(act)
        self.topics = frozenset(self.path[1:])
        self._flagged = frozenset().union(  # every concept group a flag stands for
            relevance.others, relevance.past, relevance.present, relevance.hedges,
            relevance.visits, relevance.later, relevance.foreign, relevance.concession,
        )  # fmt: skip
        self._info: dict[str, _Info] = {}  # concept → what it is to this question
        self._is: dict[tuple[str, frozenset[str]], bool] = {}
        self._presupposed: dict[str, int] = {}
        self._verdicts: dict[tuple[Any, ...], _Verdict] = {}
        self._hedged: dict[tuple[str, ...], bool] = {}

    def info(self, concept: str) -> _Info:
        """What ``concept`` is to this question (computed once per concept)."""
        found = self._info.get(concept)
        if found is None:
            found = self._info[concept] = self._describe(concept)
        return found

    def _describe(self, concept: str) -> _Info:
        if concept not in self.concepts.ancestors:
            return _UNKNOWN
        ancestors = self.concepts.ancestors[concept]
        rel = self.relevance
        focus = self.focus_relation(concept)
        wider, act = self._polar(ancestors, self.wider), self._polar(ancestors, self.act)
        # someone else's visit is about the person only where it answers ("never visit")
        visit = (focus or wider) and not ancestors.isdisjoint(rel.visits)
        flags = (
            0
            if ancestors.isdisjoint(self._flagged)
            else (
                (_OTHER if not ancestors.isdisjoint(rel.others) else 0)
                | (_PAST if not ancestors.isdisjoint(rel.past) else 0)
                | (_PRESENT if not ancestors.isdisjoint(rel.present) else 0)
                | (_HEDGE if not ancestors.isdisjoint(rel.hedges) else 0)
                | (_VISIT if visit else 0)
                | (_LATER if not ancestors.isdisjoint(rel.later) else 0)
                | (_FOREIGN if not ancestors.isdisjoint(rel.foreign) else 0)
                | (_CONCEDE if not ancestors.isdisjoint(rel.concession) else 0)
            )
        )
        off = not (
            self.by_act
            or focus
            or not ancestors.isdisjoint(self.topics)
            or not ancestors.isdisjoint(rel.free)
        )
        polarity = -1 if _NEGATIVE in ancestors else 1 if _AFFIRMATIVE in ancestors else 0
        return (polarity, focus, wider, act, off, flags)

    def presupposed(self, concept: str) -> int:
        """The answer a question back presupposes through ``concept``: a ``relations`` entry
        that is-a ``asking: presupposing:`` (a need) off the question's own path ("could you
        turn the heating up?" presupposes cold; "is the heating on?" nothing). Memoised."""
        found = self._presupposed.get(concept)
        if found is None:
            ancestors = self.concepts.ancestors.get(concept, _NONE)
            found = self._presupposed[concept] = (
                0
                if ancestors.isdisjoint(self.relevance.presupposing)
                or not ancestors.isdisjoint(self.topics)
                else self._polar(ancestors, self.own) or self.info(concept)[2]
            )
        return found

    def is_any(self, concept: str, group: frozenset[str]) -> bool:
        """True if ``concept`` is-a any concept of ``group`` (memoised)."""
        key = (concept, group)
        found = self._is.get(key)
        if found is None:
            found = self._is[key] = not self.concepts.ancestors.get(concept, _NONE).isdisjoint(
                group
            )
        return found

    def relations(self, concept: str) -> tuple[int, int, int]:
        """(to the focus, to the wider path, to the speech act) of ``concept``."""
        _, focus, wider, act, _, _ = self.info(concept)
        return focus, wider, act

    def focus_relation(self, concept: str) -> int:
        """+1 is-a the focus, -1 contrasts it, else what the focus's relations say."""
        hierarchy = self.concepts
        if concept not in hierarchy.ancestors:
            return 0
        focus = self.focus
        if not self.by_act:
            if hierarchy.contrasts(concept, focus) or hierarchy.contrasts(focus, concept):
                return -1
            if hierarchy.is_a(concept, focus) or concept in hierarchy.parents(focus):
                return 1
        return self._polar(hierarchy.ancestors[concept], self.own)

    @staticmethod
    def _polar(
        ancestors: frozenset[str], tables: list[tuple[frozenset[str], frozenset[str]]]
    ) -> int:
        for yes, no in tables:
            if not ancestors.isdisjoint(no):
                return -1
            if not ancestors.isdisjoint(yes):
                return 1
        return 0

    def polarity(self, concept: str | None) -> int:
        """+1 is-a AFFIRMATIVE, -1 is-a NEGATIVE, else 0."""
        return 0 if concept is None else self.info(concept)[0]

    def off_topic(self, obj: str | None) -> bool:
        """The clause's object is a thing the question is not about ("music" for chocolate)."""
        return obj is not None and self.info(obj)[4]

    def asks(self, clause: ClauseMeaning) -> bool:
        """The clause is a question back to the robot: an asking shape ("are you cold"), a
        question mark, or an intention whose first concept asks (``relevance: asking:``)."""
        first = clause.concepts[0]
        rel = self.relevance
        lo, hi = clause.span
        if (
            first is not None
            and self.is_any(first, rel.asking_requests)
            and not self.ability(clause)
        ):
            return False  # "can you play some jazz?" is a request, and answers as one
        return (
            clause.shape in rel.asking_shapes
            or (first is not None and self.is_any(first, rel.asking))
            or (
                hi - lo < rel.asking_words
                and any(self.is_any(m, rel.asking_marks) for m in clause.markers)
                and not any(self.is_any(m, rel.asked_answers) for m in clause.mentions)
            )
        )

    def ability(self, clause: ClauseMeaning) -> bool:
        """An asked request that only asks what the robot can do: an ``abilities`` modal
        first, every word a concept, the last one its verb or a ``skills`` object ("can you
        sing?", "can you play the piano?"; not "can you sing for me?", "can you play some
        jazz?")."""
        mentions = clause.mentions
        words = len(mentions) - len(clause.markers)
        lo, hi = clause.span
        rel = self.relevance
        return (
            words == hi - lo + 1 > 2
            and clause.shape in rel.asking_shapes
            and self.is_any(mentions[0], rel.abilities)
            and self.is_any(mentions[words - 1], rel.skills)
        )

    def postponed(self, clauses: tuple[ClauseMeaning, ...], index: int) -> bool:
        """The clause (a promise, ``promises``: "I'll eat") is followed in its part by a
        ``later`` word ("I'll eat later", "I'll go to bed at ten"): about then, not now."""
        if index + 1 >= len(clauses):
            return False
        after = clauses[index + 1]
        return after.segment == clauses[index].segment and self.puts_off(after)

    def puts_off(self, clause: ClauseMeaning) -> bool:
        """A word of ``clause`` is-a ``later`` ("later", "another time")."""
        info = self.info
        return any(info(m)[5] & _LATER for m in clause.mentions)

    def foreign(self, clause: ClauseMeaning) -> int:
        """How many words of another language (``foreign``) a clause is: such a clause does
        not answer, and an answer at least half of them is not English ("me gusta el
        chocolate"; "ja ja, I'm freezing" is)."""
        mentions = clause.mentions
        if mentions and self.info(mentions[0])[5] & _FOREIGN:
            return clause.span[1] - clause.span[0] + 1
        return 0

    def _asked(self, clause: ClauseMeaning) -> int:
        """What a question back still answers: a relation it presupposes, or its intention's
        reading when its words do not name the question's topic ("could you bring me my
        tablets?" is read as pain; "is it cold?" only asks)."""
        first, second = clause.concepts
        for concept in (second, *clause.mentions, first):
            if concept is not None and self.presupposed(concept):
                return self.presupposed(concept)
        words = clause.mentions[: len(clause.mentions) - len(clause.markers)]
        if first is not None and not any(self.is_any(w, self.topics) for w in words):
            return self.info(first)[1]
        return 0

    def judge(self, clause: ClauseMeaning) -> tuple[int, int]:
        """(polarity of c_u1, relation to the question) of one clause."""
        info = self.info
        first, second = clause.concepts
        if self.asks(clause):
            return 0, self._asked(clause)
        polarity = 0 if first is None else info(first)[0]
        mentions = clause.mentions
        # the object is another thing, unless the clause also names the question's focus: a
        # word before the noun ("loud music", "milk chocolate") is not what it is about
        off = second is not None and info(second)[4] and not any(info(m)[1] > 0 for m in mentions)
        if off:
            polarity = 0
        elif not polarity:  # "yes" read as a part of a larger clause still says yes
            for word in mentions[: len(mentions) - len(clause.markers)]:
                polarity = info(word)[0]
                if polarity:
                    break
        for concept in (second, *mentions, first):
            if concept is None:
                continue
            found = info(concept)
            if polarity and found[0]:  # a yes/no word gives the polarity, not a relation
                continue
            related = found[1] or (0 if off else found[2])
            if related:
                return polarity, related
            if found[3]:  # an excuse or an acceptance is the answer itself
                return 0, found[3]
        return polarity, 0

    def verdict(self, clause: ClauseMeaning) -> _Verdict:
        """:meth:`judge` of a clause that may answer ((0, 0) for a :meth:`silent` one) and its
        marks (silent, a promise, its foreign words); kept per clause content (the fields they
        read), as the answers of many utterances share it."""
        lo, hi = clause.span
        key = (
            clause.concepts, clause.mentions, clause.markers, clause.unfinished, clause.subject,
            clause.shape, hi - lo,
        )  # fmt: skip
        verdicts = self._verdicts
        found = verdicts.get(key, _UNSEEN)  # one lookup (the key hashes its tuples each time)
        if found is not _UNSEEN:
            return found  # type: ignore[no-any-return]
        if len(verdicts) >= _VERDICTS_LIMIT:
            verdicts.clear()
        marks = _PROMISE if clause.shape in self.relevance.promises else 0
        if self.silent(clause) is not None:
            found = verdicts[key] = (0, 0, marks | _SILENT | self.foreign(clause) << 4)
        else:
            found = verdicts[key] = (*self.judge(clause), marks)
        return found

    def silent(self, clause: ClauseMeaning) -> str | None:
        """Why a clause cannot answer this question (None: it can)."""
        if clause.unfinished:
            return "unfinished"
        if self.foreign(clause):
            return "another language"
        settings = self.settings
        flags = 0
        for concept in clause.mentions:
            flags |= self.info(concept)[5]
        if (
            not settings.others_answer
            and clause.subject is not None
            and self.info(clause.subject)[5] & _OTHER
            and not flags & _VISIT  # "my children never visit" is about the person
            and not (
                clause.shape in self.relevance.thing_shapes
                and self.is_any(clause.subject, settings.things)
            )
        ):
            return "someone else"
        if flags & _PAST and not flags & _PRESENT and not settings.past_answers:
            return "the past"
        return None

    def concedes(self, clause: ClauseMeaning) -> bool:
        """True if a concession marker ("though", "mind you") opens ``clause`` or one of its
        words concedes ("yes, but I shouldn't eat too many")."""
        info = self.info
        return any(info(m)[5] & _CONCEDE for m in clause.mentions)

    def hedged(self, clause: ClauseMeaning) -> bool:
        """True if a word or marker of ``clause`` is-a hedge."""
        mentions = clause.mentions
        found = self._hedged.get(mentions)
        if found is None:
            if len(self._hedged) >= _VERDICTS_LIMIT:
                self._hedged.clear()
            found = self._hedged[mentions] = any(self.info(c)[5] & _HEDGE for c in mentions)
        return found


_SHARED_LIMIT = 512
_VERDICTS_LIMIT = 8192
"""Distinct clauses a judge remembers the verdict of (then it starts again)."""
_UNSEEN: Any = object()
"""A verdict not remembered yet (a remembered one may be None)."""
_shared: dict[int, _Judge] = {}


def _judge_of(
    concepts: ConceptHierarchy, question: ConditionalQuestion, relevance: Relevance
) -> _Judge:
    """The shared judge of ``question`` (a bounded table of derived data, keyed by the
    question's identity; a judge holds its question, so the key stays that object's)."""
    judge = _shared.get(id(question))
    if (
        judge is None
        or judge.question is not question
        or judge.concepts is not concepts
        or judge.relevance is not relevance
    ):
        if len(_shared) >= _SHARED_LIMIT:
            _shared.clear()
        judge = _shared[id(question)] = _Judge(concepts, question, relevance)
    return judge


class AnswerMatcher:
    """:func:`answer` for many utterances: each question's judge (and its memo of concept
    relations) is built once. Keep one per session or evaluation; it is not shared state of
    the knowledge base."""

    def __init__(self, concepts: ConceptHierarchy, relevance: Relevance) -> None:
        self.concepts = concepts
        self.relevance = relevance
        self._judges: dict[str, _Judge] = {}

    def answer(self, question: ConditionalQuestion, meaning: Meaning) -> Answer:
        """MATCH with relevance for one utterance (see :func:`answer`)."""
        judge = self._judges.get(question.id)
        if judge is None or judge.question is not question:
            judge = self._judges[question.id] = _judge_of(self.concepts, question, self.relevance)
        return _answer(judge, question, meaning)

    def answerer(self, question: ConditionalQuestion) -> Callable[[Meaning], Answer]:
        """:meth:`answer` for one question, as one call: ``answerer(q)(m) == answer(q, m)``."""
        return partial(_answer, _judge_of(self.concepts, question, self.relevance), question)


def answer(
    concepts: ConceptHierarchy,
    question: ConditionalQuestion,
    meaning: Meaning,
    relevance: Relevance,
) -> Answer:
    """MATCH(MEANING(u), [c, c_qi]) over c in CONDITION(c_qi), choosing the relevant clause."""
    return _answer(_judge_of(concepts, question, relevance), question, meaning)


def _answer(judge: _Judge, question: ConditionalQuestion, meaning: Meaning) -> Answer:
    clauses = meaning.clauses
    if meaning.concepts == _NO_ANSWER and meaning.intention is None:
        return _allowed_answer(question, _NOTHING_ATTR, meaning.confidence, None, "nothing")
    words = meaning.words or 1
    known = words - meaning.unknown
    coverage = known / words
    if not clauses or coverage < _MIN_COVERAGE:
        return _allowed_answer(question, _OTHERS_ATTR, 0.3 * coverage, None, "not understood")
    topic: tuple[int, int] | None = None  # (clause index, sign)
    explicit: tuple[int, int] | None = None
    echo: int | None = None  # the sign of a topic word echoing the question ("Cold? No.")
    signs: list[int] = []
    skipped = 0
    conceded: set[int] = set()  # the parts of the answer a concession opened
    verdict_of = judge.verdict
    foreign = 0  # words of another language (relevance: foreign)
    quiet = -1  # the part of a clause that cannot answer: a "later" right after it is its time
    for index, clause in enumerate(clauses):
        polarity, related, marks = verdict_of(clause)
        if marks & _SILENT or (quiet == clause.segment and judge.puts_off(clause)):
            skipped += 1  # ("my daughter is bringing fish and chips later")
            quiet = clause.segment
            foreign += marks >> 4
            continue
        quiet = -1
        if explicit is not None and (clause.segment in conceded or judge.concedes(clause)):
            conceded.add(clause.segment)
            continue  # "yes, though not much": a concession qualifies the answer before it
        if (not related and not polarity) or (marks & _PROMISE and judge.postponed(clauses, index)):
            continue  # no answer; or "no, I'll eat later": about later, the postponement is
        # an explicit answer word keeps its polarity ("I'm not, no"); a relation is negated
        sign = (polarity or 1) * related * (-1 if clause.negated else 1) if related else polarity
        signs.append(sign)
        if related:
            topic = (index, sign)
            echo = sign if _echoes(clause, polarity, judge.settings.echo) else None
        else:
            explicit = (index, sign)
    if topic and explicit and echo is not None:
        # the question's topic word said back beside the answer to it ("Cold? No.", "not
        # much of a chocolate person"): the explicit yes/no decides
        signs.remove(echo)
        topic = None
    share = judge.relevance.foreign_share
    chosen = (topic or explicit) if foreign < share * known else None  # foreign: not English
    if chosen is None:
        for clause in clauses:
            if clause.concepts == _NO_ANSWER:
                return _allowed_answer(question, _NOTHING_ATTR, 0.7, None, "declined")
        # words of another language count as not understood
        confidence = 0.6 * (coverage - foreign / words) * (0.9 if skipped else 1.0)
        return _allowed_answer(question, _OTHERS_ATTR, confidence, None, "others")
    index, sign = chosen
    attribute = AnswerAttribute.AFFIRMATIVE if sign > 0 else AnswerAttribute.NEGATIVE
    conflict = len(signs) > 1 and len(set(signs)) > 1
    confidence = _confidence(meaning, clauses[index], judge, coverage, conflict)
    reason = "topic" if chosen is topic else "yes/no"
    return _allowed_answer(question, attribute, confidence, index, reason)


def _echoes(clause: ClauseMeaning, polarity: int, words: int) -> bool:
    """A topic clause of at most ``words`` words (the ``echo`` setting) with no yes/no or
    negation of its own: the question said back."""
    lo, hi = clause.span
    return lo >= 0 and hi - lo < words and not polarity and not clause.negated


def _confidence(
    meaning: Meaning, clause: ClauseMeaning, judge: _Judge, coverage: float, conflict: bool
) -> float:
    """How sure a yes/no is: known words, parse, spelling, hedges and agreement."""
    value = 0.97 * (0.4 + 0.6 * coverage)
    if meaning.partial:
        value *= 0.85
    if meaning.corrected:
        value *= 0.92
    if conflict:
        value *= 0.7
    if clause.intention is None and clause.concepts[1] is None and not clause.mentions[1:]:
        value *= 0.85  # a marker alone ("a little", "sometimes")
    if judge.hedged(clause):
        value *= 0.88
    return value


def _allowed_answer(
    question: ConditionalQuestion,
    attribute: AnswerAttribute,
    confidence: float,
    clause: int | None,
    reason: str,
) -> Answer:
    """The Answer, OTHERS when the question's CONDITION does not list ``attribute``; built
    by ``tuple.__new__`` (a named tuple's class call costs ~10x as much, once per turn)."""
    condition = question.condition
    if condition and attribute._value_ not in condition:
        attribute = _OTHERS_ATTR
    return _new(Answer, (attribute, confidence, clause, reason))
