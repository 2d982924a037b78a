"""A small batch's levels as codes: each agent's level and steps held in one integer.

A step's next code is one lookup, ``next[key]``, with ``key = codep + up * ups + down * downs
+ absorbed``: ``codep`` is the agent's code times the table's stride, plus an offset; ``ups``
and ``downs`` are the friend and foe thresholds passed, counted premultiplied by a binary
search among thresholds repeated ``up`` or ``down`` times. Figure 1's target, whether the
agent is self-absorbed, its level and its steps held give its next level and steps held as
:func:`next_level` does, tabulated once. Steps held are counted up to ``dwell + SYNC``; every
``SYNC`` steps the counts beyond the dwell (which no longer change what a level may do) move
out of the codes into a per-agent ``extra``, so the exact count stays readable.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from empathy_rules.emotion._model import next_level

IntArray = npt.NDArray[np.int64]

SYNC = 64
"""Steps between the moves of held counts beyond the dwell out of the codes."""

MAX_KEYS = 1 << 16
"""The largest transition table built (keys); larger models step the general way."""


@dataclass(frozen=True)
class LevelCodes:
    """The transition table of one (levels, dwell, rate limit, ``while_absorbed``).

    ``next[key]`` is the next ``codep``; ``target``, ``level`` and ``absorbed`` per key are
    the step's outputs; ``held`` and ``levels`` per ``codep`` read a code back. A key is
    ``codep + up * ups + down * downs + absorbed``; ``down`` is ``-up`` when friend and foe
    share their thresholds (one search of both, then a difference), and ``codep`` is the
    code times ``stride`` plus the offset that keeps every key at or above 0."""

    bottom: int
    dwell: int
    hmax: int
    up: int
    down: int
    stride: int
    offset: int
    next: IntArray
    target: IntArray
    level: IntArray
    absorbed: npt.NDArray[np.bool_]
    held: IntArray
    levels: IntArray

    def codep(self, level: IntArray, held: IntArray) -> IntArray:
        """The codes of these levels held this long (counts above the dwell left out)."""
        code = (level - self.bottom) * (self.hmax + 1) + np.minimum(held, self.dwell)
        found: IntArray = code * self.stride + self.offset
        return found


@functools.lru_cache(maxsize=64)
def level_codes(
    top: int, bottom: int, dwell: int, limit: int, neutral: bool, shared: bool
) -> LevelCodes | None:
    """The table for levels ``bottom..top`` (``shared``: friend and foe thresholds are the
    same), or None when it would exceed ``MAX_KEYS``."""
    hmax = dwell + SYNC
    codes = (top - bottom + 1) * (hmax + 1)
    if shared:  # up * (ups - downs) runs from 2 * bottom to 2 * top
        up, down, stride, offset = 2, -2, 2 * (top - bottom + 1), -2 * bottom
    else:
        up, down, offset = 2, 2 * (top + 1), 0
        stride = down * (1 - bottom)
    keys = stride * codes
    if keys > MAX_KEYS:
        return None
    tables = [np.zeros(keys, dtype=np.int64) for _ in range(5)]
    nxt, target_of, level_of, held_of, levels_of = tables
    absorbed_of = np.zeros(keys, dtype=np.bool_)
    targets = [(t, up * t if t > 0 else -down * t) for t in range(bottom, top + 1)]
    for code in range(codes):
        level, held = bottom + code // (hmax + 1), code % (hmax + 1)
        base = code * stride + offset
        held_of[base], levels_of[base] = held, level
        for (target, shift), absorbed in itertools.product(targets, (False, True)):
            key = base + shift + absorbed
            shown = 0 if absorbed else target
            moved, count = next_level(dwell, limit, level, held, shown, absorbed, neutral)
            nxt[key] = ((moved - bottom) * (hmax + 1) + min(count, hmax)) * stride + offset
            target_of[key], level_of[key], absorbed_of[key] = shown, moved, absorbed
    for arr in (*tables, absorbed_of):
        arr.flags.writeable = False
    return LevelCodes(bottom, dwell, hmax, up, down, stride, offset, nxt, target_of, level_of,
                      absorbed_of, held_of, levels_of)  # fmt: skip


def repeated(edges: npt.NDArray[np.float64], times: int) -> Any:
    """``edges`` with each value ``times`` times: a binary search among them then counts
    ``times`` the edges below a value."""
    return np.repeat(edges, times)
