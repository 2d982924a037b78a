"""Backpressure: refuse new work fast when the process or its store is saturated.

Two gates, both answering ``overloaded`` (503, with ``retry_after`` seconds) *before* anything
is applied, so a client may always send the same request again:

* :class:`Admission` watches the event loop's lag (a timer that should fire every 50 ms; how
  late it fires is the lag, and the lag is the least of the last three: one blocking call
  makes one tick late, a loop that cannot keep up makes every tick late). While the lag is over
  ``lag_limit`` new work — a question asked, a session created — is refused; work in
  progress (answering an open turn, an emotion step, closing) goes on, so what was started
  finishes and the queue drains.
* :class:`Slots` bounds the steps one process runs against a remote store at once (each holds a
  connection for its round trips). A step waits for a slot in order; new work that would wait
  behind ``queue`` others, or (by the steps' mean time) longer than ``shed_wait``, is refused at
  once, and new work still waiting after ``shed_wait`` is refused then, instead of queueing
  towards the store's socket timeout. Work in progress waits up to ``wait``.

Which work is new is set per task by :func:`admit` (a context variable the store reads).

Both gates book their refusals with one :class:`Pacer`: under sustained overload each refused
robot is told to come back one place after the last one refused (a place is the time this
process takes to serve one piece of new work), so ``retry_after`` grows with the backlog and
the refused robots return spread over the time it takes to serve them, not all at once and
again and again (a retry storm, where a saturated process spends its CPU refusing).
:meth:`Admission.check` with the store's slots refuses at the door, before a request's body is
read or a lock taken.
"""

from __future__ import annotations

import asyncio
import contextlib
import contextvars
import time
from collections import deque
from collections.abc import AsyncIterator, Callable

from empathy_rules.server._errors import WireError

__all__ = ["NEW_WORK", "Admission", "Pacer", "Slots", "admit", "exposition", "overloaded"]

NEW_WORK = frozenset({"ask", "create"})
"""Operations that start something (refused under overload); the others finish something."""
TICK = 0.05
"""Seconds between the lag monitor's timer fires."""
TICKS = 3
"""Consecutive late ticks that make a lag (one slow call is not an overload)."""

PACE_WINDOW = 0.5
"""Seconds over which the pacer counts the new work served (its rate is smoothed across);
the default of ``ServerConfig.overload_pace_window``."""
LONGEST = 10.0
"""The longest ``retry_after`` advised (seconds); the default of
``ServerConfig.overload_retry_max``."""
PROMISES = 20_000
"""Refused robots (sessions) whose places a pacer remembers at most."""

_shed: contextvars.ContextVar[bool] = contextvars.ContextVar("empathy_rules_shed", default=False)


def overloaded(why: str, retry_after: float, longest: float = LONGEST) -> WireError:
    """The ``overloaded`` error (nothing was applied; retry after ``retry_after`` seconds,
    at most ``longest``)."""
    wait = round(min(max(retry_after, 0.05), longest), 2)
    error = WireError("overloaded", f"the server is overloaded ({why}); retry in {wait:g} s")
    error.retry_after = wait
    return error


def admit(operation: str) -> bool:
    """Mark the running task's work as new (True: may be shed) or in progress."""
    new = operation in NEW_WORK
    _shed.set(new)
    return new


def sheddable() -> bool:
    """True when the running task's current operation is new work."""
    return _shed.get()


class Pacer:
    """Books the robots a gate refuses into a virtual queue served at this process's rate.

    :meth:`served` counts new work that ran; :meth:`book` gives a refused robot its wait:
    past the work queued ahead of it (``ahead`` seconds) and one place after every robot
    refused before it whose place has not come yet. A place is ``1 / rate`` (the new work
    served per second, counted over ``window`` seconds and smoothed), at most
    ``longest_place``; no wait is longer than ``longest``. A robot (its session) that comes
    back once its place has come is :meth:`due`: let in past the gates, so it is refused once,
    not again behind robots that arrived after it.
    """

    def __init__(
        self,
        floor: float = 0.05,
        longest_place: float = 0.5,
        clock: Callable[[], float] = time.monotonic,
        *,
        longest: float = LONGEST,
        window: float = PACE_WINDOW,
    ) -> None:
        self.floor, self.longest_place, self.clock = floor, longest_place, clock
        self.longest = longest
        """The longest wait advised (seconds; ``ServerConfig.overload_retry_max``)."""
        self.window = window
        """Seconds over which new work served is counted (``overload_pace_window``)."""
        self.rate = 0.0
        """New work served per second (smoothed)."""
        self.refused = 0
        self.advised = 0.0
        """The last ``retry_after`` given (seconds)."""
        self._count = 0
        self._since = self.clock()
        self._horizon = 0.0
        self._promised: dict[str, float] = {}
        """Refused session -> when its place comes (monotonic seconds)."""

    def served(self, who: str | None = None) -> None:
        """One piece of new work ran (``who``'s place, if it had one, is used)."""
        if who is not None and self._promised:
            self._promised.pop(who, None)
        self._count += 1
        now = self.clock()
        if now - self._since >= self.window:
            self._roll(now)

    def _roll(self, now: float) -> None:
        current = self._count / (now - self._since)
        self.rate = current if self.rate <= 0 else 0.5 * self.rate + 0.5 * current
        self._count, self._since = 0, now

    def place(self, capacity: float = 0.0) -> float:
        """Seconds one more robot adds to the virtual queue: one over the rate served (or
        the gate's ``capacity`` in new work a second, when higher: a rate measured before the
        load came is the load's, not what the process can do)."""
        now = self.clock()
        if now - self._since >= self.window:
            self._roll(now)
        rate = max(self.rate, capacity)
        if rate <= 0:  # nothing served yet: no rate to go by
            return self.floor
        return min(1.0 / rate, self.longest_place)

    def backlog(self) -> float:
        """Seconds until the robots booked so far have come back."""
        return max(0.0, self._horizon - self.clock())

    def book(self, ahead: float, who: str | None = None, capacity: float = 0.0) -> float:
        """The wait of a robot refused now (counted as a refusal); ``who`` (its session)
        is :meth:`due` once that wait is over; ``capacity``: see :meth:`place`."""
        place = self.place(capacity)
        now = self.clock()
        self._horizon = max(self._horizon, now + ahead) + place
        self.refused += 1
        self.advised = min(max(self.floor, self._horizon - now), self.longest)
        if who is not None:
            self._promised.pop(who, None)
            if len(self._promised) >= PROMISES:
                self._promised.pop(next(iter(self._promised)))
            self._promised[who] = now + self.advised
        return self.advised

    def due(self, who: str) -> bool:
        """True when ``who`` was refused and its place has come (until its work has run)."""
        at = self._promised.get(who)
        return at is not None and self.clock() >= at - 0.01


class Admission:
    """Refuses new work while the event loop lags more than ``lag_limit`` seconds (0: never)."""

    def __init__(self, lag_limit: float = 1.0, pacer: Pacer | None = None) -> None:
        self.lag_limit = lag_limit
        self.pacer = Pacer() if pacer is None else pacer
        """Books this gate's refusals (shared with the store's slots, when it has them)."""
        self.lag = 0.0
        """The event loop's lag: the least lateness of the last :data:`TICKS` ticks (s)."""
        self._late: deque[float] = deque(maxlen=TICKS)
        self.refused = 0
        self._handle: asyncio.TimerHandle | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._due = 0.0

    def check(self, operation: str, slots: Slots | None = None, who: str | None = None) -> None:
        """Raise ``overloaded`` for new work while the loop lags (or, given the store's
        ``slots``, while they would refuse it at once: the check at the door, before a body is
        read or a lock taken); note which work this is. New work of ``who`` (a session) whose
        place has come (:meth:`Pacer.due`) is let in and waits like work in progress."""
        new = admit(operation)
        if not new:
            return
        if who is not None and self.pacer.due(who):
            _shed.set(False)
            return
        if slots is not None:
            slots.door(who)
        if self.lag_limit <= 0:
            return
        self._watch()
        if self.lag > self.lag_limit:
            self.refused += 1
            wait = self.pacer.book(2 * self.lag, who)
            raise overloaded(f"its event loop lags {self.lag:.2f} s", wait, self.pacer.longest)

    def done(self, operation: str, who: str | None = None) -> None:
        """``operation`` (of ``who``) ran: new work counts towards the pacer's rate."""
        if operation in NEW_WORK:
            self.pacer.served(who)

    def _watch(self) -> None:
        loop = asyncio.get_running_loop()
        if self._loop is loop and self._handle is not None:
            return
        self._loop, self._due = loop, loop.time() + TICK
        self._handle = loop.call_at(self._due, self._tick)

    def _tick(self) -> None:
        assert self._loop is not None
        now = self._loop.time()
        self._late.append(max(0.0, now - self._due))
        self.lag = min(self._late) if len(self._late) == TICKS else 0.0
        self._due = now + TICK
        self._handle = self._loop.call_at(self._due, self._tick)

    def stop(self) -> None:
        """Stop watching (the app is shutting down)."""
        if self._handle is not None:
            self._handle.cancel()
        self._handle = self._loop = None


class Slots:
    """At most ``limit`` steps at once against the store; bounded, timed waiting for the rest."""

    def __init__(
        self,
        limit: int = 32,
        *,
        queue: int = 256,
        shed_wait: float = 1.0,
        wait: float = 10.0,
        pacer: Pacer | None = None,
    ) -> None:
        self.limit, self.queue, self.shed_wait, self.wait = limit, queue, shed_wait, wait
        self.pacer = Pacer() if pacer is None else pacer
        """Books the refusals (``retry_after`` past the queue and the robots refused before)."""
        self._free = asyncio.Semaphore(limit)
        self.waiting = 0
        self.busy = 0
        self.refused = 0
        self._mean = 0.005
        """Seconds a step holds its slot, smoothed (for ``retry_after``)."""

    def estimate(self) -> float:
        """Seconds until the steps waiting now have run."""
        return (self.waiting + self.busy) / self.limit * self._mean

    def capacity(self) -> float:
        """New work a second the slots can serve, by the steps' mean time (a new piece of
        work is about two steps: its own and the one that finishes it)."""
        return self.limit / max(self._mean, 1e-6) / 2

    def full(self) -> bool:
        """True when new work would be refused at once (the queue is too long)."""
        return (self._free.locked() or self.waiting > 0) and (
            self.waiting >= self.queue or self.estimate() > self.shed_wait
        )

    def door(self, who: str | None = None) -> None:
        """Refuse new work (of ``who``) at once while :meth:`full` (nothing done for it yet)."""
        if self.full():
            self.refused += 1  # at once: waiting first would only add to the robot's wait
            wait = self.pacer.book(self.estimate(), who, self.capacity())
            raise overloaded("too many steps wait for the store", wait, self.pacer.longest)

    @contextlib.asynccontextmanager
    async def take(self, who: str | None = None) -> AsyncIterator[None]:
        """Hold a slot for one step of ``who`` (``overloaded`` instead of an unbounded wait)."""
        shed = sheddable()
        if self._free.locked() or self.waiting:
            if shed:
                self.door(who)
            self.waiting += 1
            try:
                async with asyncio.timeout(self.shed_wait if shed else self.wait):
                    await self._free.acquire()
            except TimeoutError:
                self.refused += 1
                wait = self.pacer.book(max(self.estimate(), self.shed_wait), who)  # stalls
                raise overloaded("the store is slow to answer", wait, self.pacer.longest) from None
            finally:
                self.waiting -= 1
        else:
            await self._free.acquire()
        self.busy += 1
        started = time.perf_counter()
        try:
            yield
        finally:
            self.busy -= 1
            self._free.release()
            self._mean = 0.9 * self._mean + 0.1 * (time.perf_counter() - started)


def exposition(admission: Admission, slots: Slots | None) -> str:
    """The gates' Prometheus lines: refusals by gate, the pacing and the queue."""
    pacer = admission.pacer
    gauges = [
        ("overload_retry_after_seconds", "The last retry_after advised.", pacer.advised),
        ("overload_backlog_seconds", "Seconds until the robots refused so far are due back.",
         pacer.backlog()),
        ("new_work_per_second", "New work (asks, creates) served per second, smoothed.",
         pacer.rate),
        ("event_loop_lag_seconds", "The event loop's lag the lag gate reads.", admission.lag),
    ]  # fmt: skip
    if slots is not None:
        gauges.append(("store_steps_waiting", "Steps waiting for a store slot.", slots.waiting))
    out = [
        "# HELP empathy_rules_overload_refusals_total New work refused `overloaded`, by gate.",
        "# TYPE empathy_rules_overload_refusals_total counter",
        f'empathy_rules_overload_refusals_total{{gate="lag"}} {admission.refused}',
        f'empathy_rules_overload_refusals_total{{gate="steps"}} {slots.refused if slots else 0}',
    ]
    for name, help_text, value in gauges:
        out += [
            f"# HELP empathy_rules_{name} {help_text}",
            f"# TYPE empathy_rules_{name} gauge",
            f"empathy_rules_{name} {float(value):.6g}",
        ]
    return "\n".join(out) + "\n"
