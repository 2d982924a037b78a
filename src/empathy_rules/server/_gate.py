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
"""

from __future__ import annotations

import asyncio
import contextlib
import contextvars
import time
from collections import deque
from collections.abc import AsyncIterator

from empathy_rules.server._errors import WireError

__all__ = ["NEW_WORK", "Admission", "Slots", "admit", "overloaded"]

NEW_WORK = frozenset({"ask", "create"})
"""Operations that start something (refused under overload); the others finish something."""
TICK = 0.05
"""Seconds between the lag monitor's timer fires."""
TICKS = 3
"""Consecutive late ticks that make a lag (one slow call is not an overload)."""

_shed: contextvars.ContextVar[bool] = contextvars.ContextVar("empathy_rules_shed", default=False)


def overloaded(why: str, retry_after: float) -> WireError:
    """The ``overloaded`` error (nothing was applied; retry after ``retry_after`` seconds)."""
    wait = round(min(max(retry_after, 0.05), 10.0), 2)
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


class Admission:
    """Refuses new work while the event loop lags more than ``lag_limit`` seconds (0: never)."""

    def __init__(self, lag_limit: float = 1.0) -> None:
        self.lag_limit = lag_limit
        self.lag = 0.0
        """The event loop's lag: the least lateness of the last :data:`TICKS` ticks (s)."""
        self._late: deque[float] = deque(maxlen=TICKS)
        self.refused = 0
        self._handle: asyncio.TimerHandle | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._due = 0.0

    def check(self, operation: str) -> None:
        """Raise ``overloaded`` for new work while the loop lags; note which work this is."""
        new = admit(operation)
        if self.lag_limit <= 0:
            return
        self._watch()
        if new and self.lag > self.lag_limit:
            self.refused += 1
            raise overloaded(f"its event loop lags {self.lag:.2f} s", 2 * self.lag)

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
        self, limit: int = 32, *, queue: int = 256, shed_wait: float = 1.0, wait: float = 10.0
    ) -> None:
        self.limit, self.queue, self.shed_wait, self.wait = limit, queue, shed_wait, wait
        self._free = asyncio.Semaphore(limit)
        self.waiting = 0
        self.busy = 0
        self.refused = 0
        self._mean = 0.005
        """Seconds a step holds its slot, smoothed (for ``retry_after``)."""

    def estimate(self) -> float:
        """Seconds until the steps waiting now have run."""
        return (self.waiting + self.busy) / self.limit * self._mean

    @contextlib.asynccontextmanager
    async def take(self) -> AsyncIterator[None]:
        """Hold a slot for one step (``overloaded`` instead of an unbounded wait)."""
        shed = sheddable()
        if self._free.locked() or self.waiting:
            if shed and (self.waiting >= self.queue or self.estimate() > self.shed_wait):
                self.refused += 1  # at once: waiting first would only add to the robot's wait
                raise overloaded("too many steps wait for the store", self.estimate())
            self.waiting += 1
            try:
                async with asyncio.timeout(self.shed_wait if shed else self.wait):
                    await self._free.acquire()
            except TimeoutError:
                self.refused += 1
                wait = max(self.estimate(), self.shed_wait)  # the store stalls: at least that
                raise overloaded("the store is slow to answer", wait) from None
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
