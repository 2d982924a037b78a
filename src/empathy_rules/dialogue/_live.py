"""A live turn driver: touches (events or raw samples) and text fed into a :class:`Conversation`
as they arrive, with the question's answer window kept on the conversation's clock.

Paper 000 §3: after SPEECH(c_qi) the robot waits for the person's answer u and touch a within the
answer window. Live, the turn is answered as soon as every modality the policy reads has
arrived (speech for ``dbc``, the touch of a touch request for ``tbc``, both for ``combined``),
else when the window closes. An utterance that arrives after the window but within ``grace``
seconds is answered as silence and its record says ``late`` (the engine's rule); nothing heard by
then is answered as silence.

Raw pressure samples go through the device layer's threshold processing
(:class:`~empathy_rules.devices.TouchTracker`) and the contacts that start inside a turn's span
are picked with :func:`~empathy_rules.devices.touches_between`.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from empathy_rules.dialogue._conversation import Conversation, Response, Turn
from empathy_rules.dialogue._touch import Touch
from empathy_rules.errors import InputError

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from empathy_rules.devices import DeviceProfile, TouchEvent, TouchTracker

__all__ = ["AnswerWindow", "LiveConversation", "TouchStream"]

DEFAULT_GRACE = 1.0
"""Seconds after the answer window during which an utterance is still recorded (as late)."""


def _finite(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(f"{what} must be a finite number of seconds, not {value!r}")
    return float(value)


@dataclass
class AnswerWindow:
    """What one turn has heard so far, and when it is complete (a pure state machine).

    ``start``/``end`` are the answer window on the session clock; ``speech``/``touch`` say
    which modalities the policy reads for this question.
    """

    start: float
    end: float
    speech: bool
    touch: bool
    grace: float = DEFAULT_GRACE
    utterance: str | None = None
    said_at: float | None = None
    touches: list[Touch] = field(default_factory=list)

    @classmethod
    def of(
        cls, turn: Turn, conversation: Conversation, grace: float = DEFAULT_GRACE
    ) -> AnswerWindow:
        """The window of ``turn`` under ``conversation``'s policy."""
        policy = conversation.policy
        start, end = turn.window
        return cls.for_question(
            start, end, policy.speech, policy.touch and turn.question.is_touch_request, grace
        )

    @classmethod
    def for_question(
        cls, start: float, end: float, speech: bool, touch: bool, grace: float = DEFAULT_GRACE
    ) -> AnswerWindow:
        """A window ``[start, end]`` that waits for speech and/or a touch."""
        if _finite(grace, "grace") < 0:
            raise InputError(f"grace must not be negative, not {grace}")
        return cls(_finite(start, "window start"), _finite(end, "window end"), speech, touch, grace)

    @property
    def deadline(self) -> float:
        """When the turn is answered at the latest: the window's end plus ``grace``."""
        return self.end + self.grace

    def hear(self, utterance: str, at: float) -> None:
        """The person said ``utterance`` at ``at`` (the first utterance of a turn counts)."""
        if not isinstance(utterance, str):
            raise InputError(f"an utterance is a string, not {type(utterance).__name__}")
        if self.utterance is None:
            self.utterance, self.said_at = utterance, _finite(at, "the utterance's time")

    def feel(self, touch: Touch) -> None:
        """A touch (onset on the session clock; None: now) joins this turn."""
        self.touches.append(touch)

    def complete(self, now: float) -> bool:
        """True when the turn should be answered now."""
        if now >= self.deadline:
            return True
        if self.said_at is not None and self.said_at > self.end:
            return True  # late: answered as silence, the record says so
        heard = self.utterance is not None or not self.speech
        felt = not self.touch or any(
            t.onset is None or self.start <= t.onset <= self.end for t in self.touches
        )
        return heard and felt and (self.speech or self.touch or now >= self.end)


class TouchStream:
    """Raw pressure samples of one session's touch array → contacts on the session clock.

    A chunk's samples end when it arrives (``at``): the first chunk sets the stream clock,
    later ones follow on by sample count, and when a chunk arrives later than its samples
    account for (the robot paused its stream), the stream clock moves on to its arrival —
    the gap is counted in ``realigned``; it never moves back. ``keep`` bounds the contacts
    remembered for :meth:`between`.

    A chunk fed with ``now=False`` waits in a buffer until ``block`` seconds of samples have
    come (or :meth:`flush`, or :meth:`between`): the threshold processing then runs once over
    them all, which costs little more than one chunk — for a stream nobody is waiting on.
    """

    def __init__(self, tracker: TouchTracker, *, keep: int = 256, block: float = 1.0) -> None:
        self.tracker = tracker
        self._sensors = tracker.config.sensor_ids
        self.realigned = 0.0
        self.block = max(1, round(_finite(block, "block") * tracker.config.sample_rate))
        self._events: deque[TouchEvent] = deque(maxlen=keep)
        self._buffer: list[Any] = []
        self._buffered = 0
        self._fed = 0  # samples handed to the tracker
        self._end: float | None = None

    @classmethod
    def of(
        cls, profile: DeviceProfile, *, rate: float | None = None, block: float = 1.0
    ) -> TouchStream:
        """A stream for ``profile``'s touch array, at ``rate`` Hz (the profile's by default)."""
        from empathy_rules.devices import TouchTracker  # noqa: PLC0415 - numpy on first use

        if profile.touch is None:
            raise InputError(f"device profile `{profile.name}` has no touch array")
        return cls(TouchTracker(profile.touch, sample_rate=rate), block=block)

    @property
    def sensors(self) -> tuple[str, ...]:
        """Sensor ids in row order."""
        return self._sensors

    def feed(self, samples: ArrayLike, at: float, *, now: bool = True) -> tuple[TouchEvent, ...]:
        """Take a (sensors × n) chunk that arrived at ``at``; the contacts analysed samples
        started (none while the chunk waits in the buffer)."""
        import numpy as np  # noqa: PLC0415

        chunk = np.asarray(samples, dtype=np.float64)
        if chunk.ndim != 2 or chunk.shape[0] != len(self.sensors):
            raise InputError(
                f"touch samples must be {len(self.sensors)} rows (one per sensor: "
                f"{', '.join(self.sensors)}), got shape {chunk.shape}"
            )
        flat = chunk.ravel(order="K")  # a view in memory order: no copy
        if not np.vdot(flat, flat) < math.inf and not np.isfinite(chunk).all():
            # NaN or an infinity makes the sum of squares NaN or inf (a fast test of every
            # value); finite values too large to square are then looked at one by one
            raise InputError("touch samples must be finite numbers")
        rate = self.tracker.config.sample_rate
        start = _finite(at, "chunk time") - chunk.shape[1] / rate
        started: tuple[TouchEvent, ...] = ()
        if self._end is None:
            self.tracker.t0 = self._end = start
        elif start > self._end + 1.0 / rate:
            started = self.flush()  # the samples before the pause keep their times
            gap = start - self._end
            self.tracker.t0 += gap
            self.realigned += gap
            self._end = start
        self._end += chunk.shape[1] / rate
        self._buffer.append(chunk)
        self._buffered += chunk.shape[1]
        if now or self._buffered >= self.block:
            started += self.flush()
        return started

    def flush(self) -> tuple[TouchEvent, ...]:
        """Analyse the buffered samples now; the contacts they started."""
        if not self._buffer:
            return ()
        import numpy as np  # noqa: PLC0415

        chunk = self._buffer[0] if len(self._buffer) == 1 else np.concatenate(self._buffer, axis=1)
        self._buffer.clear()
        self._buffered = 0
        started: tuple[TouchEvent, ...] = ()
        for piece in self._pieces(chunk):
            changes = self.tracker.feed(piece)
            for event in changes.finished:
                self._events.append(event)
            started += changes.started
        return started

    def _pieces(self, chunk: Any) -> list[Any]:
        """``chunk`` cut where the tracker's baseline blocks end (they start at the stream's
        first sample): a piece inside one block takes the tracker's fast path, about half the
        CPU of a longer chunk (the events are the same however a stream is cut)."""
        block = self.tracker.config.baseline_block
        if self._fed < self.tracker.config.baseline_init:  # the tracker starts on its own
            self._fed += chunk.shape[1]
            return [chunk]
        cuts = [*range(block - self._fed % block, chunk.shape[1], block), chunk.shape[1]]
        self._fed += chunk.shape[1]
        return [chunk[:, at:end] for at, end in zip([0, *cuts[:-1]], cuts, strict=True)]

    def between(self, start: float, end: float) -> tuple[Touch, ...]:
        """Contacts (ended or in progress) with onset in ``[start, end)`` as engine touches."""
        from empathy_rules.devices import touches_between  # noqa: PLC0415

        self.flush()
        events = [*self._events, *self.tracker.active()]
        chosen = sorted(touches_between(events, start, end), key=lambda e: e.onset)
        return tuple(Touch(e.position, e.onset, e.duration, e.peak) for e in chosen)


class LiveConversation:
    """A :class:`Conversation` fed live: :meth:`ask`, then :meth:`hear`, :meth:`touch`,
    :meth:`touch_samples` as input arrives and :meth:`poll` on a timer; each returns the
    :class:`Response` when the turn completes (else None).

    Times are on the conversation's clock; an input without a time is stamped ``clock()``.
    """

    def __init__(
        self,
        conversation: Conversation,
        *,
        grace: float = DEFAULT_GRACE,
        touch: TouchStream | None = None,
    ) -> None:
        self.conversation = conversation
        self.grace = grace
        self.touch_stream = touch
        self.turn: Turn | None = None
        self.window: AnswerWindow | None = None

    @property
    def clock(self) -> Callable[[], float]:
        """The conversation's clock."""
        return self.conversation.clock

    def ask(self, question: str) -> Turn:
        """Step 1; the window opens now. A turn still pending is answered first (as it stands)."""
        if self.turn is not None:
            self.poll(math.inf)
        turn = self.conversation.ask(question)
        self.turn, self.window = turn, AnswerWindow.of(turn, self.conversation, self.grace)
        return turn

    def hear(self, utterance: str, *, at: float | None = None) -> Response | None:
        """The person said ``utterance`` (the robot's recogniser or a typed answer)."""
        window = self._window()
        now = self._at(at)
        window.hear(utterance, now)
        return self.poll(now)

    def touch(
        self,
        position: str,
        *,
        at: float | None = None,
        duration: float = 0.0,
        pressure: float | None = None,
    ) -> Response | None:
        """A touch event from a robot that does its own threshold processing."""
        window = self._window()
        now = self._at(at)
        window.feel(Touch(position, now, duration, pressure))
        return self.poll(now)

    def touch_samples(self, samples: ArrayLike, *, at: float | None = None) -> Response | None:
        """A chunk of raw pressure samples (sensors × n) that arrived at ``at``."""
        if self.touch_stream is None:
            raise InputError("this live conversation has no touch array (pass touch=TouchStream)")
        now = self._at(at)
        self.touch_stream.feed(samples, now)
        if self.window is None:
            return None
        return self.poll(now)

    def poll(self, now: float | None = None) -> Response | None:
        """Answer the pending turn if it is complete at ``now``; the Response, else None."""
        if self.turn is None or self.window is None:
            return None
        moment = self.clock() if now is None else now
        window = self.window
        if self.touch_stream is not None:
            for felt in self.touch_stream.between(window.start, window.deadline):
                if felt not in window.touches:
                    window.feel(felt)
        if not window.complete(moment):
            return None
        turn = self.turn
        self.turn = self.window = None
        touches = sorted(window.touches, key=lambda t: -math.inf if t.onset is None else t.onset)
        said = window.said_at if window.utterance is not None else None
        if said is None:
            said = max(turn.asked_at, min(moment, window.deadline))
        return self.conversation.respond(turn, window.utterance, touches, said_at=said)

    def _window(self) -> AnswerWindow:
        if self.window is None:
            raise InputError("no question is waiting for an answer: ask first")
        return self.window

    def _at(self, at: float | None) -> float:
        return _finite(self.clock() if at is None else at, "the input's time")
