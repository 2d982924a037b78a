"""Clocks for conversations that must not wait: deterministic turns in tests and tools."""

from __future__ import annotations

import itertools
from collections.abc import Callable

__all__ = ["tick_clock"]


def tick_clock(start: float = 0.0, step: float = 1.0) -> Callable[[], float]:
    """A clock that advances ``step`` seconds per reading from ``start``: turns without sleeping.

    Every answer then falls inside its question's window (one tick after the question),
    so a rule test or a scripted session gives the same reply on any machine.
    """
    ticks = itertools.count()
    return lambda: start + step * float(next(ticks))
