"""A :class:`random.Random` whose state is one 64-bit integer (SplitMix64).

A session's RNG state is stored after every turn; Mersenne Twister's state is 625 integers,
this one is a single number, so a session's snapshot stays small.
"""

from __future__ import annotations

import hashlib
import os
import random
from typing import Any

__all__ = ["SmallRandom"]

_MASK = (1 << 64) - 1


class SmallRandom(random.Random):
    """SplitMix64 (Steele, Lea, Flood 2014): fast, statistically fine for picking variants."""

    _state: int = 0

    def seed(self, a: Any = None, version: int = 2) -> None:
        """Seed from an integer (or anything else, hashed); None: from the OS."""
        if a is None:
            a = int.from_bytes(os.urandom(8), "little")
        elif not isinstance(a, int) or isinstance(a, bool):
            a = int.from_bytes(hashlib.sha256(repr(a).encode()).digest()[:8], "little")
        self._state = a & _MASK

    def _next(self) -> int:
        self._state = z = (self._state + 0x9E3779B97F4A7C15) & _MASK
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
        return z ^ (z >> 31)

    def random(self) -> float:
        """A float in [0, 1) with 53 random bits."""
        return (self._next() >> 11) * (1.0 / 9007199254740992.0)

    def getrandbits(self, k: int) -> int:
        """``k`` random bits."""
        if k < 0:
            raise ValueError("number of bits must be non-negative")
        value, bits = 0, 0
        while bits < k:
            value = (value << 64) | self._next()
            bits += 64
        return value >> (bits - k)

    def getstate(self) -> Any:
        """The state: one integer."""
        return self._state

    def setstate(self, state: Any) -> None:
        """Continue from a :meth:`getstate` value."""
        if isinstance(state, bool) or not isinstance(state, int):
            raise TypeError(f"a SmallRandom state is an integer, not {type(state).__name__}")
        self._state = state & _MASK
