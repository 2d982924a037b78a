"""The Conversation Algorithm of paper 000 (Section 3, Steps 1-5; Figures 3 and 4).

A :class:`Conversation` holds one session's state (the clock, the RNG, the last SPEECH variant
per question, the component counter, the log); the :class:`CompiledRuleSet` it reads is shared and
immutable, so many conversations may run at once, from many threads.
"""

from __future__ import annotations

import datetime
import itertools
import math
import os
import random
import secrets
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TextIO

from empathy_rules._untrusted import unicode_text
from empathy_rules.attributes import AnswerAttribute, TouchAttribute
from empathy_rules.dialogue._clarify import CLARIFY_QUESTION, Clarifier
from empathy_rules.dialogue._log import InteractionLogWriter
from empathy_rules.dialogue._match import match_answer
from empathy_rules.dialogue._meaning_cache import MAX_TEXT, MeaningCache
from empathy_rules.dialogue._plan import ENTRIES_LIMIT, Decision, QuestionPlan, plan_of
from empathy_rules.dialogue._policies import SECTION as POLICIES
from empathy_rules.dialogue._policies import Policy
from empathy_rules.dialogue._touch import (
    UNTOUCHED,
    Touch,
    TouchPositions,
    TouchReading,
    is_plain,
    normalise_touches,
    plain_touch,
    read_touches,
)
from empathy_rules.dialogue._trace import Renderer, Trace
from empathy_rules.errors import InputError
from empathy_rules.knowledge import (
    ConditionalQuestion,
    PriorityChoice,
    did_you_mean,
)
from empathy_rules.language import Language, language

if TYPE_CHECKING:
    from empathy_rules.knowledge import CompiledRuleSet
    from empathy_rules.language import Answer, Meaning

__all__ = ["Conversation", "Response", "Turn"]

SPEECH_ORDERS = ("random", "cycle")
_OBSERVED_LIMIT = 1024
"""Wizard observations a session remembers the decision for (then it starts again)."""
_REPLIES_LIMIT = 1024
"""Distinct inputs (question, utterance, touches) a session remembers the reply for."""
_Observed = tuple[AnswerAttribute, "TouchAttribute | None", "Response"]
_new = tuple.__new__
"""Builds a named tuple from all its fields, skipping its generated ``__new__`` (per turn)."""
_NO_CONCEPTS = (None, None)
_Decided = tuple["QuestionPlan | None", "Policy | None", dict[Any, Decision]]
"""A session's last plan and policy with that plan's decisions under it (one lookup)."""


@dataclass(frozen=True, slots=True)
class Turn:
    """Step 1 done: the robot asked ``speech`` (SPEECH(c_qi)) at ``asked_at``."""

    question: ConditionalQuestion
    speech: str
    asked_at: float
    component: int
    session: str
    answer_window: float | None = None
    """Seconds the answer may take (None: the question's ``answer_window``)."""

    @property
    def seconds(self) -> float:
        """How long the answer window is."""
        return self.question.answer_window if self.answer_window is None else self.answer_window

    @property
    def window(self) -> tuple[float, float]:
        """The answer window on the conversation's clock."""
        return (self.asked_at, self.asked_at + self.seconds)


Record = tuple[
    str,
    "QuestionPlan",
    Policy,
    Decision,
    "str | None",
    bool,
    "Meaning | None",
    "AnswerAttribute | None",
    "TouchReading | None",
    "tuple[Touch, ...]",
]
"""What a turn decided, kept compact: (reply text, plan, policy, decision, utterance, late,
MEANING(u), answer, touch reading, the turn's touches). Its :class:`Trace` is built from it
when first read: the same fields, from the same immutable values, whenever it is read."""


class _Recorded:
    """Where a :class:`Response` keeps its turn's record (None: it was made from a Trace)."""

    __slots__ = ("_record",)
    _record: Record | None


@dataclass(frozen=True, slots=True, eq=False)
class Response(_Recorded):
    """The robot's reply r for one turn: the turn, and the :class:`Trace` that decided it.

    The trace is the one decision record; the reply's text and attributes are read from it
    (it is built when first read, from what the turn decided). Two responses are equal when
    their turn, text, attributes, policy and wizard flag are.
    """

    turn: Turn
    trace: Trace
    """Every decision behind this reply (built when first read)."""
    clarify: str | None = None
    """The clarifying question asked instead of a reply (answer it with
    :meth:`Conversation.clarify`); None when the robot replied."""

    def __post_init__(self) -> None:
        _set_record(self, None)

    def __getstate__(self) -> tuple[Any, ...]:
        return (self.turn, self.trace, self.clarify)

    def __setstate__(self, state: tuple[Any, ...]) -> None:
        turn, trace, clarify = state
        _set_turn(self, turn)
        _set_trace(self, trace)
        _set_clarify(self, clarify)
        _set_record(self, None)

    @property
    def text(self) -> str:
        """What the robot says: the reply, or the clarifying question."""
        if self.clarify is not None:
            return self.clarify
        record = self._record
        return self.trace.reply if record is None else record[0]

    @property
    def answer(self) -> AnswerAttribute | None:
        """C_u1's attribute (None when speech was not used)."""
        return self.trace.answer

    @property
    def touch(self) -> TouchAttribute | None:
        """C_a1's attribute (None when touch was not used)."""
        reading = self.trace.touch
        return None if reading is None else reading.attribute

    @property
    def meaning(self) -> Meaning | None:
        """MEANING(u) (None when speech was not used)."""
        return self.trace.meaning

    @property
    def action(self) -> tuple[str | None, str | None] | None:
        """MEANING(a) = [action concept, position] (None when touch was not used)."""
        reading = self.trace.touch
        return None if reading is None else reading.concepts

    @property
    def touched(self) -> str | None:
        """The position that decided the touch attribute."""
        reading = self.trace.touch
        return None if reading is None else reading.touched

    @property
    def policy(self) -> str:
        """The policy that replied."""
        return self.trace.policy

    @property
    def wizard(self) -> bool:
        """True when an experimenter's observation decided the reply."""
        return self.trace.step == "WIZARD"

    @property
    def needs_clarification(self) -> bool:
        """True when the robot asked "was that a yes?" instead of replying."""
        return self.clarify is not None

    def _compared(self) -> tuple[Any, ...]:
        return (
            self.turn,
            self.text,
            self.answer,
            self.touch,
            self.meaning,
            self.action,
            self.touched,
            self.policy,
            self.wizard,
            self.clarify,
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Response):
            return NotImplemented
        return self._compared() == other._compared()

    def __hash__(self) -> int:
        return hash(self._compared())

    def __repr__(self) -> str:
        shown = ("turn", "text", "answer", "touch", "meaning", "action", "touched", "policy")
        fields = [*shown, "wizard", "clarify"]
        return "Response(" + ", ".join(f"{k}={getattr(self, k)!r}" for k in fields) + ")"

    def to_json(self) -> dict[str, Any]:
        """The ``respond --json`` record."""
        return {
            "question": self.turn.question.id,
            "speech": self.turn.speech,
            "utterance": self.trace.utterance,
            "answer": None if self.answer is None else self.answer.value,
            "touch": None if self.touch is None else self.touch.value,
            "touched": self.touched,
            "meaning": {
                "utterance": None if self.meaning is None else list(self.meaning.concepts),
                "action": None if self.action is None else list(self.action),
            },
            "intention": None if self.meaning is None else self.meaning.intention,
            "reply": self.text,
            "policy": self.policy,
            "wizard": self.wizard,
            "trace": self.trace.to_json(),
        }


_blank = object.__new__
_set_turn = vars(Response)["turn"].__set__
_set_clarify = vars(Response)["clarify"].__set__
_set_record = vars(_Recorded)["_record"].__set__
_trace_slot = vars(Response)["trace"]
_set_trace = _trace_slot.__set__
_get_trace = _trace_slot.__get__


def _read_trace(response: Response) -> Trace:
    """:attr:`Response.trace`: the slot's Trace, built from the turn's record when first read."""
    try:
        trace: Trace = _get_trace(response)
    except AttributeError:  # not read before
        record = response._record
        assert record is not None
        trace = _trace_of(record)
        _set_trace(response, trace)
    return trace


# the trace field read through its slot, built on first read (the dataclass sets the slot)
type.__setattr__(Response, "trace", property(_read_trace, _set_trace, doc=_read_trace.__doc__))


def _response(turn: Turn, record: Record, clarify: str | None = None) -> Response:
    """The Response of ``record``, built by its slots (its trace is built when first read)."""
    response: Response = _blank(Response)
    _set_turn(response, turn)
    _set_record(response, record)
    _set_clarify(response, clarify)
    return response


def _again(turn: Turn, known: Response) -> Response:
    """``known`` for another turn (the same record, and its trace if it was read)."""
    response: Response = _blank(Response)
    _set_turn(response, turn)
    _set_record(response, known._record)
    _set_clarify(response, known.clarify)
    try:
        _set_trace(response, _get_trace(known))
    except AttributeError:  # not read yet: built from the record when read
        return response
    return response


def _trace_of(record: Record) -> Trace:
    """The Trace of a turn's record: every field as the turn decided it."""
    reply, plan, policy, made, utterance, late, meaning, answer, reading, unheeded = record
    step, cell, chosen, variant, gir, _, action_spec, utterance_spec, policy_text = made
    q, kb = plan.question, plan.kb
    touched = None if reading is None else reading.touched
    concepts = _NO_CONCEPTS if meaning is None else meaning.concepts
    render = Renderer(kb.concepts, concepts, plan.values(touched), meaning)
    return Trace(
        policy.name, q.id, step, utterance, late, meaning, answer, reading, cell, q.priority,
        chosen, variant, gir, reply, action_spec, utterance_spec, policy_text, render, kb,
        unheeded if reading is None else (),
    )  # fmt: skip


class _Replies:
    """A session's remembered replies for one policy (emptied when the policy changes or the
    memo is full): the Conversation's memo, kept apart from the immutable records. The
    conversation reads and fills :attr:`found` itself (a turn's hot path)."""

    __slots__ = ("found", "policy")

    def __init__(self) -> None:
        self.policy: Policy | None = None
        self.found: dict[tuple[Any, ...], Response] = {}

    def restart(self, policy: Policy) -> None:
        """Empty the memo for replies under ``policy``."""
        self.policy = policy
        self.found.clear()


def _touches_key(touch_list: tuple[Touch, ...]) -> str | tuple[Touch, ...]:
    """What valid touches are in the reply memo's key: one plain touch by its position (it
    equals ``Touch(position)``; a str hashes faster), any others by themselves."""
    if len(touch_list) == 1 and is_plain(touch_list[0]):
        return touch_list[0].position
    return touch_list


_OPENED = itertools.count(1)
"""Sessions this process has named (so two names of one process never repeat)."""


def default_session(robot: str) -> str:
    """A session name no other conversation shares: ``ROBOT-YYYYmmddTHHMMSSZ-PID-N-XXXXXXXX``,
    N counting this process's sessions and 32 random bits telling processes apart."""
    stamp = datetime.datetime.now(datetime.UTC).strftime("%Y%m%dT%H%M%SZ")
    return f"{robot}-{stamp}-{os.getpid()}-{next(_OPENED)}-{secrets.token_hex(4)}"


class Conversation:
    """One robot–human session over a shared knowledge base.

    ``policy`` names a policy of the rule set (``combined``, ``tbc``, ``dbc`` in the default).
    ``clock`` returns seconds (tests pass a fake clock and never sleep). ``rng`` or ``seed``
    picks SPEECH variants when ``speech_order`` is ``random``; ``cycle`` takes them in order.
    ``log`` is an :class:`InteractionLogWriter`, a path (``str`` or ``os.PathLike``) to append JSON
    Lines records to, or a text stream with ``write``.
    ``wizard`` marks every logged record as wizard-controlled (a Wizard-of-Oz session).
    ``answer_window`` (seconds) replaces every question's own ``answer_window``; an answer
    after it is read as silence, its touches outside it are ignored, and the log's HUMAN
    REACTION says ``"late": true`` with the window's length.
    ``session`` names the session in the log; by default a name unique to this conversation
    (robot, UTC time, process, random suffix), so two sessions appended to one log stay apart.
    ``clarify=False`` never asks "was that a yes?" (the paper's algorithm exactly); with it,
    questions whose ``clarify`` threshold (vocabulary ``relevance:``) an answer's confidence
    is below get one clarifying question, answered through :meth:`clarify`.
    A touch names a position :attr:`touch_positions` accepts: one a sensor of the device
    profile provides (see :class:`~empathy_rules.dialogue.TouchPositions`).
    """

    def __init__(
        self,
        kb: CompiledRuleSet,
        *,
        policy: str = "combined",
        clock: Callable[[], float] = time.monotonic,
        rng: random.Random | None = None,
        seed: int | None = None,
        speech_order: str = "random",
        log: InteractionLogWriter | str | os.PathLike[str] | TextIO | None = None,
        session: str | None = None,
        wizard: bool = False,
        answer_window: float | None = None,
        clarify: bool = True,
    ) -> None:
        policies: Mapping[str, Policy] = kb.section(POLICIES)
        if policy not in policies:
            hint = did_you_mean(policy, policies)
            raise InputError(
                f"unknown policy `{policy}`"
                + (f"; {hint}" if hint else "")
                + (f" (policies: {', '.join(sorted(policies))})" if policies else "")
            )
        if speech_order not in SPEECH_ORDERS:
            raise InputError(f"speech_order must be one of {', '.join(SPEECH_ORDERS)}")
        self.kb = kb
        self.policy = policies[policy]
        self.clock = clock
        self.rng = rng if rng is not None else random.Random(seed)
        self.speech_order = speech_order
        self.session = session if session is not None else default_session(kb.name)
        self.wizard = wizard
        if answer_window is not None and not (
            isinstance(answer_window, int | float) and 0 < answer_window < math.inf
        ):
            raise InputError(
                f"answer_window must be a positive number of seconds, not {answer_window!r}"
            )
        self.answer_window = None if answer_window is None else float(answer_window)
        self.log = (
            log
            if log is None or isinstance(log, InteractionLogWriter)
            else InteractionLogWriter(log)
        )
        self.clarify_unclear = clarify
        """Whether an unclear answer gets "was that a yes?" (the rule set's thresholds);
        False is the paper's algorithm exactly."""
        self._start()

    def _start(self) -> None:
        """The session's own state and memos, empty."""
        self._last_speech: dict[str, int] = {}
        self._components = itertools.count(1)
        # per-session memos of pure functions of the knowledge base (no shared state)
        self._positions: dict[str, str] = {}
        self._answers: dict[tuple[str, tuple[str | None, str | None], bool], AnswerAttribute] = {}
        self._clarifier = Clarifier(self.kb)
        self._relevant: Callable[[Meaning], Answer | None] = _no_relevant
        """The relevant answer to the last plan's question (MATCH with relevance)."""
        self._misplacements: dict[tuple[str, str], str] = {}
        self._observed: dict[tuple[Any, ...], _Observed] = {}
        self._replies = _Replies()
        self._last_plan: QuestionPlan | None = None
        self._decided: _Decided = (None, None, {})  # the last plan's, under the last policy
        # built on first use (plain attributes, not cached properties: an instance whose
        # attributes stay in its inline values has its attributes read fast, per turn)
        self._touch_positions: TouchPositions | None = None
        self._language_found: Language | None = None
        self._meanings: MeaningCache | None = None

    @property
    def touch_positions(self) -> TouchPositions:
        """Where a touch may be: the device profile's sensor positions (and narrower ones).

        Read on the first touch, so a speech-only conversation never compiles device profiles.
        """
        found = self._touch_positions
        if found is None:
            found = self._touch_positions = TouchPositions.of(self.kb)
        return found

    @property
    def _language(self) -> Language:
        """The rule set's language (compiled on the first utterance, then looked up once)."""
        found = self._language_found
        if found is None:
            found = self._language_found = language(self.kb)
        return found

    # -- state (for a server's store) --------------------------------------------------------
    def snapshot(self) -> dict[str, Any]:
        """This session's state as JSON data; :meth:`restore` continues it exactly.

        The policy, speech order, session name and wizard flag, the last SPEECH variant per
        question, the next component number and the RNG's ``getstate()`` (tuples as lists).
        The knowledge base, clock and log are not state: :meth:`restore` takes them again.
        """
        following = next(self._components)
        self._components = itertools.count(following)
        return {
            "policy": self.policy.name,
            "speech_order": self.speech_order,
            "session": self.session,
            "wizard": self.wizard,
            "last_speech": dict(self._last_speech),
            "next_component": following,
            "rng": _jsonable(self.rng.getstate()),
        }

    @classmethod
    def restore(
        cls,
        kb: CompiledRuleSet,
        state: Mapping[str, Any],
        *,
        clock: Callable[[], float] = time.monotonic,
        rng: random.Random | None = None,
        log: InteractionLogWriter | str | os.PathLike[str] | TextIO | None = None,
    ) -> Conversation:
        """The conversation a :meth:`snapshot` describes; ``rng`` is a generator of the
        snapshot's class to load the state into (default :class:`random.Random`)."""
        try:
            conversation = cls(
                kb,
                policy=state["policy"],
                clock=clock,
                rng=rng if rng is not None else random.Random(),
                speech_order=state["speech_order"],
                log=log,
                session=str(state["session"]),
                wizard=bool(state["wizard"]),
            )
            conversation._last_speech = {str(k): int(v) for k, v in state["last_speech"].items()}
            conversation._components = itertools.count(int(state["next_component"]))
            conversation.rng.setstate(_tupled(state["rng"]))
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise InputError(f"not a conversation snapshot: {type(exc).__name__}: {exc}") from None
        return conversation

    @property
    def _meaning(self) -> MeaningCache:
        """MEANING(u), remembered for this session's recently heard texts (see MeaningCache)."""
        found = self._meanings
        if found is None:
            found = self._meanings = MeaningCache.of(self._language.engine)
        return found

    # -- Step 1 ------------------------------------------------------------------------------
    def ask(self, question: str | ConditionalQuestion) -> Turn:
        """Step 1: choose SPEECH(c_qi), never the same variant twice in a row if there are more."""
        q = question if isinstance(question, ConditionalQuestion) else self.kb.question(question)
        count = len(q.speech)
        last = self._last_speech.get(q.id)
        if count == 1:
            index = 0
        elif self.speech_order == "cycle":
            index = 0 if last is None else (last + 1) % count
        else:
            choices = [i for i in range(count) if i != last]
            index = self.rng.choice(choices)
        self._last_speech[q.id] = index
        turn = Turn(
            q,
            q.speech[index],
            self._now(),
            next(self._components),
            self.session,
            self.answer_window,
        )
        self._write(turn, "ROBOT APPROACH", {"speech": turn.speech})
        return turn

    # -- Steps 2-5 ---------------------------------------------------------------------------
    def respond(
        self,
        turn: Turn,
        utterance: str | None = None,
        touches: Iterable[Touch | Any] = (),
        *,
        said_at: float | None = None,
    ) -> Response:
        """Steps 2-5: the reply to ``utterance`` (None: silence) and ``touches`` for ``turn``."""
        if not isinstance(turn, Turn):
            raise InputError("respond() needs the Turn that ask() returned")
        if utterance is not None and (type(utterance) is not str or not utterance.isascii()):
            _check_utterance(utterance)
        touch_list: tuple[Touch, ...] | None = None
        key: str | tuple[Touch, ...] = ()  # what the touches are in the reply memo's key
        if type(touches) is list or type(touches) is tuple:  # the usual: none or one plain
            if not touches:
                touch_list = ()
            elif len(touches) == 1:
                plain = plain_touch(touches[0], self._positions)
                if plain is not None:
                    touch_list, key = (plain,), plain.position
        if touch_list is None:
            touch_list = normalise_touches(touches, self.touch_positions, self._positions)
            key = _touches_key(touch_list)
        start = turn.asked_at
        clock = self.clock  # called, not a method: read as an attribute (faster)
        said = clock() if said_at is None else _finite(said_at, "said_at")
        if type(said) is not float or said - said != 0.0:  # not finite: inf - inf is nan
            said = _finite(said, "the clock")
        if said < start:
            raise InputError(f"said_at {said} is before the question was asked ({start})")
        window = turn.answer_window  # turn.seconds, read in place
        seconds = turn.question.answer_window if window is None else window
        late = utterance is not None and said > start + seconds
        response = self._reply(turn, utterance, late, touch_list, key)
        if self.log is not None:
            self._log_reaction(response, utterance, touch_list, late, said)
        return response

    def _log_reaction(
        self,
        response: Response,
        utterance: str | None,
        touch_list: tuple[Touch, ...],
        late: bool,
        said: float,
    ) -> None:
        """The log's HUMAN REACTION, then the ROBOT RESPONSE or the CLARIFY question."""
        turn = response.turn
        self._write(
            turn,
            "HUMAN REACTION",
            {
                "utterance": utterance,
                "touches": [t.to_json() for t in touch_list],
                "late": late,
                "answer_window": turn.seconds,
            },
            at=said,
        )
        if response.clarify is not None:
            tentative = response.answer.value if response.answer is not None else None
            self._write(turn, "CLARIFY", {"speech": response.clarify, "tentative": tentative})
            return
        self._write_response(response)

    def _reply(
        self,
        turn: Turn,
        utterance: str | None,
        late: bool,
        touch_list: tuple[Touch, ...],
        touches: str | tuple[Touch, ...],
    ) -> Response:
        """Steps 2-5 for valid input, remembered per session for the inputs it saw (bounded).

        The reply is a pure function of the question, the utterance, lateness, the touches
        (``touches``: :func:`_touches_key`), the policy and ``clarify_unclear``; a Response is
        immutable, so the remembered one is handed out again for the same turn. Long
        utterances, many touches and touches with an onset (their key holds the turn's clock,
        never seen again: a live server's every touch) are not remembered (the memo's size
        stays bounded, and it holds only what may come again).
        """
        if (utterance is not None and len(utterance) > MAX_TEXT) or len(touch_list) > 16:
            return self._decide_heard(turn, utterance, late, touch_list)
        if touches is touch_list:  # not one plain touch
            for touch in touch_list:
                if touch.onset is not None:
                    return self._decide_heard(turn, utterance, late, touch_list)
        key = (turn.question.id, utterance, late, touches, self.clarify_unclear)
        memo = self._replies
        if memo.policy is not self.policy:
            memo.restart(self.policy)
        found = memo.found
        known = found.get(key)
        if known is None:
            known = self._decide_heard(turn, utterance, late, touch_list, touches)
            if len(found) >= _REPLIES_LIMIT:
                found.clear()
            found[key] = known
        elif known.turn is not turn:
            known = found[key] = _again(turn, known)
        return known

    def _decide_heard(
        self,
        turn: Turn,
        utterance: str | None,
        late: bool,
        touch_list: tuple[Touch, ...],
        touches: str | tuple[Touch, ...] = (),
    ) -> Response:
        """MEANING(u), MATCH, MEANING(a), PRIORITY and REPLY, then whether to ask again.
        ``touches``: the touches as the reply memo keys them (one plain touch: its position)."""
        q = turn.question
        policy = self.policy
        plan = self._last_plan
        if plan is None or plan.question is not q or plan.kb is not self.kb:
            plan = self._plan(q)
        meaning = found = answer = reading = None
        if policy.speech:
            cache = self._meanings
            if cache is None:
                cache = self._meaning
            meaning = cache("" if late or utterance is None else utterance)
            relevant = self._relevant  # the plan's question's (set with the plan)
            found = relevant(meaning)
            answer = found[0] if found is not None else self._match(q, meaning)  # .attribute
        if policy.touch and plan.requested is not None:  # a touch request reads touches
            if type(touches) is str:  # one plain touch, read before at its position
                reading = plan.readings.get(touches)
            if reading is None:
                reading = self._read(turn, plan, touch_list)
        record = self._decide(plan, utterance, late, meaning, answer, reading, False, touch_list)
        response: Response = _blank(Response)  # _response(turn, record, clarify), in place
        _set_turn(response, turn)
        _set_record(response, record)
        _set_clarify(
            response,
            CLARIFY_QUESTION
            if self.clarify_unclear
            and meaning is not None
            and self._clarifier.unclear(q, found, reading, meaning)
            else None,
        )
        return response

    def _read(self, turn: Turn, plan: QuestionPlan, touch_list: tuple[Touch, ...]) -> TouchReading:
        """MEANING(a) and MATCH of a touch request's touches (remembered for one plain touch)."""
        if not touch_list:
            return UNTOUCHED
        if len(touch_list) == 1 and touch_list[0].onset is None:  # the usual one touch
            return plan.reading(touch_list[0])
        assert plan.requested is not None  # only a touch request reads touches
        return read_touches(
            touch_list,
            plan.requested,
            self.kb.concepts,
            window=turn.window,
            selection=self.policy.touch_selection,
            is_requested=plan.is_requested,
        )

    def clarify(self, response: Response, utterance: str | None) -> Response:
        """The reply after asking "was that a yes?": MATCH ``utterance`` against the same
        question; if it is unclear again, the answer is OTHERS (GIR or the OTHERS reply)."""
        if not isinstance(response, Response) or response.clarify is None:
            raise InputError("clarify() needs a Response that asked a clarifying question")
        if utterance is not None and not isinstance(utterance, str):
            raise InputError(f"an utterance is a string or None, not {type(utterance).__name__}")
        turn, q = response.turn, response.turn.question
        meaning = self._language.engine.meaning(utterance or "")
        found = self._clarifier.match(q, meaning)
        answer = self._match(q, meaning)
        if found is None or self._clarifier.unclear(q, found, None, meaning):
            answer = AnswerAttribute.OTHERS
        reading = response.trace.touch
        record = self._decide(self._plan(q), utterance, False, meaning, answer, reading, False)
        final = _response(turn, record)
        if self.log is not None:
            clarified: dict[str, Any] = {"utterance": utterance, "touches": [], "clarified": True}
            self._write(turn, "HUMAN REACTION", clarified)
            self._write_response(final)
        return final

    def respond_attributes(
        self,
        turn: Turn,
        *,
        answer: AnswerAttribute | str,
        touch: TouchAttribute | str | None = None,
        touched: str | None = None,
        utterance: str | None = None,
    ) -> Response:
        """Wizard-of-Oz: the reply to attributes an experimenter observed, skipping MATCH.

        The decision is a pure function of the question and the observation, so a session
        remembers it for the observations it saw (bounded), with the Response for the turn
        it was last given on (a Response is immutable).
        """
        if not isinstance(turn, Turn):
            raise InputError("respond_attributes() needs the Turn that ask() returned")
        if isinstance(utterance, str):
            unicode_text(utterance, "the utterance")
        key = (turn.question.id, answer, touch, touched, utterance)
        try:
            known = self._observed.get(key)
            hashable = not (isinstance(utterance, str) and len(utterance) > MAX_TEXT)
        except TypeError:  # something unhashable: decide without remembering
            known, hashable = None, False
        if known is None:
            known = self._observe(turn, answer, touch, touched, utterance)
            if hashable:
                if len(self._observed) >= _OBSERVED_LIMIT:
                    self._observed.clear()
                self._observed[key] = known
        answer_attr, touch_attr, response = known
        if response.turn is not turn:  # the same observation on another turn
            response = _again(turn, response)
            if hashable:
                self._observed[key] = (answer_attr, touch_attr, response)
        if self.log is None:
            return response
        self._write(
            turn,
            "HUMAN REACTION",
            {
                "utterance": utterance,
                "touches": [],
                "observed": {
                    "answer": answer_attr.value,
                    "touch": None if touch_attr is None else touch_attr.value,
                    "touched": touched,
                },
                "late": self._now() > turn.window[1],
                "answer_window": turn.seconds,
            },
            wizard=True,
        )
        self._write_response(response)
        return response

    def _observe(
        self,
        turn: Turn,
        answer: AnswerAttribute | str,
        touch: TouchAttribute | str | None,
        touched: str | None,
        utterance: str | None,
    ) -> _Observed:
        """Validate an observation and decide the reply: (answer, touch, Response)."""
        q = turn.question
        answer_attr = _attribute(_ANSWERS, AnswerAttribute, answer, "answer attribute")
        touch_attr = (
            None
            if touch is None
            else _attribute(_TOUCHES, TouchAttribute, touch, "touch attribute")
        )
        if q.is_touch_request and touch_attr is None and self.policy.touch:
            raise InputError(f"`{q.id}` requests a touch: give the touch attribute too")
        reading = None
        if touch_attr is not None and q.is_touch_request:
            assert q.touch_position is not None
            position = None
            if touch_attr is TouchAttribute.TOUCHED:
                position = q.touch_position
            elif touch_attr is TouchAttribute.MIS_TOUCHED:
                if touched is None:
                    raise InputError("MIS-TOUCHED needs the position that was touched")
                position = self._misplaced(q, touched)
            concepts = ("NOTHING", None) if position is None else ("TOUCH", position)
            reading = TouchReading(touch_attr, concepts, position, (), ())
        heard_answer = answer_attr if self.policy.speech else None
        heard_touch = reading if self.policy.touch else None
        record = self._decide(
            self._plan(q), utterance, False, None, heard_answer, heard_touch, True
        )
        return answer_attr, touch_attr, _response(turn, record)

    def _misplaced(self, q: ConditionalQuestion, touched: str) -> str:
        """The canonical position a MIS-TOUCHED ``touched`` names (memoised per session)."""
        assert q.touch_position is not None  # only touch requests ask
        key = (q.id, touched)
        found = self._misplacements.get(key)
        if found is None:
            position = self.touch_positions.resolve(touched)
            if self.kb.concepts.is_a(position, q.touch_position):
                raise InputError(
                    f"`{touched}` is the position `{q.id}` requests: that is TOUCHED, "
                    "not MIS-TOUCHED"
                )
            found = self._misplacements[key] = position
        return found

    # -- the decision --------------------------------------------------------------------------
    def _decide(
        self,
        plan: QuestionPlan,
        utterance: str | None,
        late: bool,
        meaning: Meaning | None,
        answer: AnswerAttribute | None,
        reading: TouchReading | None,
        wizard: bool,
        unheeded: tuple[Touch, ...] = (),
    ) -> Record:
        """Steps 3-5 on the attributes: the turn's decision record (its Trace when read).

        What decides the reply (the step, the cell, the variant, its text) is remembered per
        question (see :class:`QuestionPlan`); the record around it is built per turn.
        ``unheeded``: the turn's touches, recorded as ignored when nothing reads them.
        """
        if meaning is not None:
            concepts, gir_reply = meaning[0], meaning[5]  # .concepts, .reply (read by index)
        else:
            concepts, gir_reply = _NO_CONCEPTS, None
        touched = touch = None
        if reading is not None:
            touched, touch = reading.touched, reading.attribute._value_
        policy = self.policy
        decided = self._decided
        if decided[0] is not plan or decided[1] is not policy:
            decided = self._decided = (plan, policy, plan.decisions(policy))
        decisions = decided[2]
        # the attributes by value: an Enum member hashes in Python
        key = (
            None if answer is None else answer._value_,
            touch,
            touched,
            concepts,
            not gir_reply,
            wizard,
        )
        made = decisions.get(key)
        if made is None:
            if len(decisions) >= ENTRIES_LIMIT:
                decisions.clear()
            values = plan.values(touched)
            render = _new(Renderer, (self.kb.concepts, concepts, values, meaning))
            made = decisions[key] = self._decision(plan.question, answer, reading, render, wizard)
        # GIR: this meaning's own reply
        reply = gir_reply if made[4] and gir_reply else made[5]  # gir, text
        return (reply, plan, policy, made, utterance, late, meaning, answer, reading, unheeded)

    def _plan(self, q: ConditionalQuestion) -> QuestionPlan:
        """The shared plan of ``q``, looked up once per question in a row."""
        plan = self._last_plan
        if plan is None or plan.question is not q or plan.kb is not self.kb:
            plan = self._last_plan = plan_of(self.kb, q)
            self._relevant = self._clarifier.answerer(q)
        return plan

    def _decision(
        self,
        q: ConditionalQuestion,
        answer: AnswerAttribute | None,
        reading: TouchReading | None,
        render: Renderer,
        wizard: bool,
    ) -> Decision:
        """What decides one reply: (step, cell, chosen, variant, gir, text, the two replies,
        the policy's text); the text is the meaning's own when ``gir``."""
        wizard_step = "WIZARD" if wizard else None
        if answer is not None and reading is not None:  # Steps 4-5: PRIORITY of the cell
            cell = q.cells[(answer._value_, reading.attribute._value_)]  # .value is slow
            acting = cell.action if cell.use is PriorityChoice.ACTION else None
            text, variant, gir = render(acting if acting is not None else cell.utterance)
            chosen = "utterance" if acting is None else "action"
            step = wizard_step or "TBC"
            return step, cell, chosen, variant, gir, text, cell.action, cell.utterance, None
        if answer is not None:  # Step 3: the answer's reply
            spoken = q.replies[answer.value]
            text, variant, gir = render(spoken)
            return wizard_step or "DBC", None, "utterance", variant, gir, text, None, spoken, None
        # a touch-only policy's own reply
        attribute = reading.attribute.value if reading is not None else "NON-TOUCHED"
        text = self.policy.touch_replies[attribute].render(render.values)
        return wizard_step or "TOUCH-ONLY", None, "policy", None, False, text, None, None, text

    def _match(self, q: ConditionalQuestion, meaning: Meaning) -> AnswerAttribute:
        """MATCH(C_u, C): the relevant clause's answer (language.answer), else the paper's."""
        relevant = self._clarifier.match(q, meaning)
        if relevant is not None:
            return relevant.attribute
        key = (q.id, meaning.concepts, meaning.negated)
        found = self._answers.get(key)
        if found is None:
            found = self._answers[key] = match_answer(self.kb.concepts, q, meaning)
        return found

    # -- clock and log -------------------------------------------------------------------------
    def _now(self) -> float:
        now = self.clock()
        if type(now) is float and now - now == 0.0:  # finite (inf - inf and nan are nan)
            return now
        return _finite(now, "the clock")

    def _write(
        self,
        turn: Turn,
        element: str,
        fields: dict[str, Any],
        *,
        at: float | None = None,
        wizard: bool = False,
    ) -> None:
        if self.log is None:
            return
        self.log.write(
            {
                "session": turn.session,
                "component": turn.component,
                "element": element,
                "t": turn.asked_at
                if element == "ROBOT APPROACH"
                else (self._now() if at is None else at),
                "question": turn.question.id,
                "policy": self.policy.name,
                "touch_request": turn.question.is_touch_request,
                "wizard": wizard or self.wizard,
                **fields,
            }
        )

    def _write_response(self, response: Response) -> None:
        if self.log is None:
            return
        record = response.to_json()
        self._write(
            response.turn,
            "ROBOT RESPONSE",
            {
                "answer": record["answer"],
                "touch": record["touch"],
                "touched": record["touched"],
                "meaning": record["meaning"],
                "intention": record["intention"],
                "cell": None if response.trace.cell is None else response.trace.cell.to_json(),
                "reply": response.text,
                "replies": {
                    "action": response.trace.action_reply,
                    "utterance": response.trace.utterance_reply,
                },
            },
            wizard=response.wizard,
        )


def _no_relevant(meaning: Meaning) -> None:
    """What :attr:`Conversation._relevant` is before the first plan: never read."""
    raise AssertionError("read before the first plan")  # pragma: no cover


def _check_utterance(utterance: Any) -> None:
    """InputError unless ``utterance`` is valid Unicode text."""
    if not isinstance(utterance, str):
        raise InputError(f"an utterance is a string or None, not {type(utterance).__name__}")
    unicode_text(utterance, "the utterance")


def _finite(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(f"{what} must give a finite number of seconds, not {value!r}")
    return float(value)


def _members(kind: Any) -> Mapping[Any, Any]:
    """Every member of an attribute enum by itself and by its value (the exact spellings)."""
    return {**{m: m for m in kind}, **{m.value: m for m in kind}}


_ANSWERS: Mapping[Any, AnswerAttribute] = _members(AnswerAttribute)
_TOUCHES: Mapping[Any, TouchAttribute] = _members(TouchAttribute)
"""Constant lookups built once at import (never mutated): the common spellings cost one get."""


def _attribute(table: Mapping[Any, Any], kind: Any, value: Any, what: str) -> Any:
    """The member ``value`` names: one lookup for the exact spellings, else :func:`_enum`."""
    try:
        found = table.get(value)
    except TypeError:  # unhashable: not a member or a name
        found = None
    return found if found is not None else _enum(kind, value, what)


def _enum(kind: Any, value: Any, what: str) -> Any:
    if isinstance(value, kind):
        return value
    if isinstance(value, str):
        text = value.strip().strip("<>").upper().replace("_", "-").replace(" ", "-")
        for member in kind:
            if member.value == text:
                return member
    options = ", ".join(m.value for m in kind)
    raise InputError(f"unknown {what} `{value}` (one of {options})")


def _jsonable(value: Any) -> Any:
    """Tuples as lists, recursively (an RNG state for JSON)."""
    return [_jsonable(v) for v in value] if isinstance(value, (tuple, list)) else value


def _tupled(value: Any) -> Any:
    """Lists as tuples, recursively (the inverse of :func:`_jsonable`)."""
    return tuple(_tupled(v) for v in value) if isinstance(value, list) else value
