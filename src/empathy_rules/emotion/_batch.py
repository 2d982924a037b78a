"""The emotion model vectorised over N independent robots (parameter sweeps, cohorts).

Every agent may have its own ``w``, thresholds, dwell, rate limit, initial state and decision
tree; the step rate, the absorbed cycle, what the robot shows while absorbed
(``while_absorbed``) and Figure 1's outputs (faces, motions, steps, scores) are shared. The
arithmetic is the scalar model's, operation for operation, so a batch of N gives bit-for-bit
the results of N :class:`EmotionModel` runs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from empathy_rules.emotion._model import EmotionModelSpec, WhileAbsorbed, check_thresholds
from empathy_rules.emotion._trees import DecisionTree
from empathy_rules.errors import InputError

__all__ = ["BatchExpression", "EmotionBatch"]

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True, eq=False)
class BatchExpression:
    """One step of N agents: the arrays behind N :class:`Expression` records."""

    step: int
    t: float
    friend: FloatArray
    foe: FloatArray
    absorbed: FloatArray
    target: IntArray
    level: IntArray
    steps: IntArray
    score: IntArray
    self_absorbed: BoolArray


def _per_agent(name: str, value: Any, n: int, default: Any, dtype: Any) -> npt.NDArray[Any]:
    raw = default if value is None else value
    try:
        arr = np.array(raw, dtype=dtype)
    except (TypeError, ValueError):
        raise InputError(f"`{name}` must be numbers") from None
    if arr.ndim == 0:
        arr = np.full(n, arr.item(), dtype=dtype)
    if arr.shape != (n,):
        raise InputError(f"`{name}` must be one value or {n} values, got shape {arr.shape}")
    if arr.dtype.kind == "f" and not np.isfinite(arr).all():
        raise InputError(f"`{name}` must be finite")
    return arr


def _thresholds(name: str, value: Any, n: int, default: tuple[float, ...]) -> FloatArray:
    arr = np.array(default if value is None else value, dtype=np.float64)
    if arr.ndim == 1:
        arr = np.broadcast_to(arr, (n, arr.shape[0])).copy()
    if arr.shape != (n, len(default)):
        raise InputError(
            f"`{name}` must have shape ({len(default)},) or ({n}, {len(default)}), got {arr.shape}"
        )
    for row in np.unique(arr, axis=0):
        check_thresholds(name.split("_", maxsplit=1)[0], tuple(float(v) for v in row))
    return arr


def _columns(thresholds: FloatArray) -> list[Any]:
    """One contiguous array (or one float, when all agents share it) per threshold column."""
    columns: list[Any] = []
    for j in range(thresholds.shape[1]):
        column = np.ascontiguousarray(thresholds[:, j])
        columns.append(float(column[0]) if (column == column[0]).all() else column)
    return columns


class EmotionBatch:
    """N emotion models stepped together; ``step`` takes one array per feature.

    ``spec`` supplies everything; the keyword arrays (one value or one per agent) override
    per-agent parameters. ``trees`` with ``tree_index`` give each agent one of several trees.
    """

    def __init__(
        self,
        spec: EmotionModelSpec,
        n: int,
        *,
        w: Any = None,
        friend_thresholds: Any = None,
        foe_thresholds: Any = None,
        dwell: Any = None,
        rate_limit: Any = None,
        initial: Any = None,
        trees: Sequence[DecisionTree] | None = None,
        tree_index: Any = None,
    ) -> None:
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise InputError(f"a batch needs n >= 1 agents, got {n!r}")
        self.spec = spec
        self.n = n
        self.w = _per_agent("w", w, n, spec.w, np.float64)
        if not ((self.w > 0) & (self.w < 1)).all():
            raise InputError("`w` must lie strictly between 0 and 1 for every agent")
        self.dwell = _per_agent("dwell", dwell, n, spec.dwell, np.int64)
        self.rate_limit = _per_agent("rate_limit", rate_limit, n, spec.rate_limit, np.int64)
        if (self.dwell < 1).any() or (self.rate_limit < 1).any():
            raise InputError("`dwell` and `rate_limit` must be >= 1 for every agent")
        self.friend_thresholds = _thresholds(
            "friend_thresholds", friend_thresholds, n, spec.friend_thresholds
        )
        self.foe_thresholds = _thresholds("foe_thresholds", foe_thresholds, n, spec.foe_thresholds)
        init = np.array(spec.initial if initial is None else initial, dtype=np.float64)
        if init.ndim == 1:
            init = np.broadcast_to(init, (n, 3)).copy()
        if init.shape != (n, 3) or not np.isfinite(init).all() or (init < 0).any():
            raise InputError("`initial` must be 3 finite non-negative values (or n rows of 3)")
        totals = init.sum(axis=1)
        if (totals <= 0).any():
            raise InputError(f"the initial state of agent {int(np.argmin(totals))} is all zero")
        self._initial = init / totals[:, None]
        if trees is None:
            if spec.tree is None:
                raise InputError(f"emotion model `{spec.name}` has no decision tree")
            trees = [spec.tree]
        self.trees = tuple(trees)
        if not self.trees:
            raise InputError("`trees` must name at least one tree")
        index = _per_agent("tree_index", tree_index, n, 0, np.int64)
        if (index < 0).any() or (index >= len(self.trees)).any():
            raise InputError(f"`tree_index` must lie in [0, {len(self.trees)})")
        self.tree_index = index
        self._groups = [np.flatnonzero(index == k) for k in range(len(self.trees))]
        self._friend_columns = _columns(self.friend_thresholds)
        self._foe_columns = _columns(self.foe_thresholds)
        limits = np.unique(self.rate_limit)
        self._uniform_limit = int(limits[0]) if limits.size == 1 else None
        self._absorbed_neutral = spec.while_absorbed is WhileAbsorbed.NEUTRAL
        self._bottom = spec.levels[-1].level
        self._steps_table = np.array([r.steps for r in reversed(spec.levels)], dtype=np.int64)
        self._score_table = np.array([r.score for r in reversed(spec.levels)], dtype=np.int64)
        self.reset()

    @classmethod
    def from_specs(cls, specs: Sequence[EmotionModelSpec]) -> EmotionBatch:
        """A batch of the given models; they must share rate, cycle, ``while_absorbed`` and
        Figure 1's outputs."""
        if not specs:
            raise InputError("from_specs needs at least one model")
        first = specs[0]
        shared = [(r.level, r.face, r.motion, r.steps, r.score) for r in first.levels]
        trees: list[DecisionTree] = []
        index: list[int] = []
        for i, spec in enumerate(specs):
            outputs = [(r.level, r.face, r.motion, r.steps, r.score) for r in spec.levels]
            same = (spec.rate, spec.absorbed, spec.while_absorbed) == (
                first.rate,
                first.absorbed,
                first.while_absorbed,
            )
            if not same or outputs != shared:
                raise InputError(
                    f"model {i} differs from model 0 in rate, absorbed cycle, while_absorbed or "
                    "level outputs; a batch shares those"
                )
            if spec.tree is None:
                raise InputError(f"model {i} (`{spec.name}`) has no decision tree")
            for k, tree in enumerate(trees):
                if tree is spec.tree or tree == spec.tree:
                    index.append(k)
                    break
            else:
                trees.append(spec.tree)
                index.append(len(trees) - 1)
        return cls(
            first,
            len(specs),
            w=[s.w for s in specs],
            friend_thresholds=[s.friend_thresholds for s in specs],
            foe_thresholds=[s.foe_thresholds for s in specs],
            dwell=[s.dwell for s in specs],
            rate_limit=[s.rate_limit for s in specs],
            initial=[s.initial for s in specs],
            trees=trees,
            tree_index=index,
        )

    def reset(self) -> None:
        """Back to step 0: initial states, neutral levels."""
        self.friend = self._initial[:, 0].copy()
        self.foe = self._initial[:, 1].copy()
        self.absorbed = self._initial[:, 2].copy()
        self.level = np.zeros(self.n, dtype=np.int64)
        self.held = np.zeros(self.n, dtype=np.int64)
        self._step = 0

    def _inputs(self, features: Mapping[str, object]) -> tuple[FloatArray, FloatArray]:
        if len(self.trees) == 1:
            return self.trees[0].evaluate_batch(features, self.n)
        f_friend = np.empty(self.n)
        f_foe = np.empty(self.n)
        for tree, idx in zip(self.trees, self._groups, strict=True):
            if idx.size == 0:
                continue
            subset: dict[str, object] = {}
            for name in tree.features:
                if name not in features or features[name] is None:
                    continue
                arr = np.asarray(features[name])
                if arr.ndim == 0:
                    subset[name] = arr
                    continue
                if arr.shape != (self.n,):
                    raise InputError(
                        f"feature `{name}` must have shape ({self.n},), got {arr.shape}"
                    )
                subset[name] = arr[idx]
            friend, foe = tree.evaluate_batch(subset, idx.size, agents=idx)
            f_friend[idx] = friend
            f_foe[idx] = foe
        return f_friend, f_foe

    def step(self, features: Mapping[str, object]) -> BatchExpression:
        """Read one array per feature (length n), update every agent and return the arrays."""
        if not isinstance(features, Mapping):
            raise InputError(f"batch features must be a mapping, got {type(features).__name__}")
        f_friend, f_foe = self._inputs(features)
        spec = self.spec
        t = self._step / spec.rate
        f_absorbed = spec.absorbed.value(t)
        w = self.w
        # the scalar model's operations, in its order: s_i + w * f_i, then divide by the sum
        friend = np.multiply(w, f_friend, out=f_friend)
        friend += self.friend
        foe = np.multiply(w, f_foe, out=f_foe)
        foe += self.foe
        absorbed = w * f_absorbed
        absorbed += self.absorbed
        total = friend + foe
        total += absorbed
        friend /= total
        foe /= total
        absorbed /= total
        self.friend, self.foe, self.absorbed = friend, foe, absorbed
        is_absorbed = absorbed > spec.absorbed.active_above
        # masks multiplied in: a masked store is several times slower on a random mask
        not_absorbed = ~is_absorbed if is_absorbed.any() else None  # None: nobody is absorbed
        # thresholds rise strictly, so the count of those passed is the level
        target = np.zeros(self.n, dtype=np.int64)
        for column in self._friend_columns:
            target += friend > column
        for column in self._foe_columns:
            target -= foe > column
        if not_absorbed is not None:
            target *= not_absorbed  # an absorbed agent's target is neutral
        level = self.level
        diff = target - level
        move = self.held >= self.dwell
        move |= is_absorbed
        move &= diff != 0
        if self._uniform_limit is not None:
            np.clip(diff, -self._uniform_limit, self._uniform_limit, out=diff)
        else:
            np.clip(diff, -self.rate_limit, self.rate_limit, out=diff)
        diff *= move
        level = level + diff
        if self._absorbed_neutral and not_absorbed is not None:
            # neutral at once: overrides the rate limit and the dwell (an absorbed agent's
            # target is 0, so ``move`` already holds where level != 0)
            level *= not_absorbed
        held = self.held + 1
        held[move] = 1
        self.held = held
        self.level = level
        row = level - self._bottom
        step = self._step
        self._step = step + 1
        return BatchExpression(
            step,
            t,
            friend,
            foe,
            absorbed,
            target,
            level,
            self._steps_table[row],
            self._score_table[row],
            is_absorbed,
        )

    def faces(self, level: IntArray) -> list[str]:
        """The face name for each level in ``level``."""
        return [self.spec.rows[int(k)].face for k in level]
