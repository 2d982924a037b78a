"""The emotion model vectorised over N independent robots (parameter sweeps, cohorts).

Every agent may have its own ``w``, thresholds, dwell, rate limit, initial state and decision
tree; the step rate, the absorbed cycle, what the robot shows while absorbed
(``while_absorbed``) and Figure 1's outputs (faces, motions, steps, scores) are shared. The
arithmetic is the scalar model's, operation for operation, so a batch of N gives bit-for-bit
the results of N :class:`EmotionModel` runs.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from empathy_rules.emotion._levelcodes import SYNC, LevelCodes, level_codes, repeated
from empathy_rules.emotion._model import (
    AbsorbedCycle,
    EmotionModelSpec,
    FallShape,
    WhileAbsorbed,
    check_thresholds,
    next_level,
    target_level,
)
from empathy_rules.emotion._trees import COUNT_FROM, DecisionTree, _check_number, _missing
from empathy_rules.errors import InputError

__all__ = ["BatchExpression", "EmotionBatch"]

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


_FIELDS = ("friend", "foe", "absorbed", "target", "level", "steps", "score", "self_absorbed")
_DTYPES = (np.float64,) * 3 + (np.int64,) * 4 + (np.bool_,)


class BatchExpression:
    """One step of N agents: the arrays behind N :class:`Expression` records.

    ``friend``, ``foe``, ``absorbed`` (float64), ``target``, ``level``, ``steps``, ``score``
    (int64) and ``self_absorbed`` (bool), one entry per agent. A small batch's scalar path
    hands over tuples, turned into arrays when first read.
    """

    __slots__ = ("_data", "_keys", "_levels", "step", "t")

    def __init__(self, step: int, t: float, *values: Any) -> None:
        if len(values) != len(_FIELDS):
            raise InputError(f"a batch expression needs {len(_FIELDS)} arrays")
        self.step, self.t = step, t
        self._data = list(values)
        self._levels: tuple[IntArray, IntArray, int] | None = None
        self._keys: tuple[IntArray, tuple[npt.NDArray[Any], ...]] | None = None

    def _get(self, k: int) -> Any:
        value = self._data[k]
        if value is None and self._keys is not None:  # looked up from the step's keys
            keys, by_key = self._keys
            value = self._data[k] = by_key[k - 3].take(keys)
        elif value is None and k == 7:  # nobody self-absorbed
            value = self._data[k] = np.zeros(len(self._data[0]), dtype=np.bool_)
        elif value is None:  # motion steps or score: looked up from the level when first read
            assert self._levels is not None
            steps, score, bottom = self._levels
            value = self._data[k] = (steps if k == 5 else score).take(self._get(4) - bottom)
        elif type(value) is not np.ndarray or value.dtype != _DTYPES[k]:
            value = self._data[k] = np.asarray(value, dtype=_DTYPES[k])
        return value

    friend = property(lambda self: self._get(0), doc="s_friend per agent")
    foe = property(lambda self: self._get(1), doc="s_foe per agent")
    absorbed = property(lambda self: self._get(2), doc="s_absorbed per agent")
    target = property(lambda self: self._get(3), doc="Figure 1's level per agent")
    level = property(lambda self: self._get(4), doc="the expressed level per agent")
    steps = property(lambda self: self._get(5), doc="motion towards the person per agent")
    score = property(lambda self: self._get(6), doc="change in score per agent")
    self_absorbed = property(lambda self: self._get(7), doc="True where self-absorbed")


_new = object.__new__
_add = np.add.reduce
_count = np.count_nonzero
_sum = np.add
_divide = np.true_divide
_subtract = np.subtract
_ARRAY = np.ndarray
_F64 = np.dtype(np.float64)
_BOOL = np.dtype(np.bool_)

SCALAR_BELOW = 16
"""Batches of fewer agents step agent by agent in plain Python (numpy's per-call overhead
would cost more than the arithmetic); the arithmetic is the same either way."""


def _present_index(
    numbers: tuple[tuple[str, Any, Any], ...],
    flags: tuple[str, ...],
    features: Mapping[str, object],
    n: int,
) -> IntArray | None:
    """The cell of every agent, less the flags' shift (see ``_CheckedTable.present``),
    when every feature is a float64 array (bools for flags) of n; else None."""
    index: Any = None
    for name, search, offsets in numbers:
        raw: Any = features.get(name)
        if type(raw) is not np.ndarray or raw.shape != (n,) or raw.dtype is not _F64:
            return None
        if index is None:
            index = offsets(search(raw))  # a fresh array
        else:
            index += offsets(search(raw))
    for name in flags:
        raw = features.get(name)
        if type(raw) is not np.ndarray or raw.shape != (n,) or raw.dtype is not _BOOL:
            return None
        index += raw
    found: IntArray = index
    return found


def _cycle(cycle: AbsorbedCycle, w: float) -> Callable[[float], float]:
    """``w * cycle.value(t)`` with the cycle's constants bound: the same operations, in the
    same order, without the attribute and property lookups of each call."""
    period, rise_time, rise, fall, peak = (
        cycle.period, cycle.rise_time, cycle.rise, cycle.fall, cycle.peak
    )  # fmt: skip
    shift, fmod, exp = cycle.phase * cycle.period, math.fmod, math.exp
    exponential = cycle.fall_shape is FallShape.EXPONENTIAL

    def weighted(t: float) -> float:
        u = fmod(t + shift, period)
        if u < rise_time:
            return w * min(1.0, rise * u)
        if exponential:
            return w * (peak * exp(-fall * (u - rise_time)))
        return w * max(0.0, peak - fall * (u - rise_time))

    return weighted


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
    inside = (arr >= 0.5) & (arr < 1.0)  # NaN fails it
    if not (inside.all() and (np.diff(arr, axis=1) > 0).all()):
        for row in arr:  # the first bad row names the mistake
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

    # levels as codes (see ``_levelcodes``): per agent the code, the steps held beyond the
    # code's count at the last sync and that count; steps since the sync
    _codep: IntArray
    _extra: IntArray
    _h_sync: IntArray
    _since: int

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
        self._setup()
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
        n = self.n
        self._s = np.ascontiguousarray(self._initial.T)  # friend, foe, absorbed rows
        # levels in bytes where comparisons count them (large batches), else as searches give
        self._level: IntArray = np.zeros(n, dtype=self._small if n >= COUNT_FROM else np.int64)
        self._due = np.array(self.dwell, dtype=np.int64)  # the step each level may move at
        self._rows: list[list[Any]] | None = None
        if n < SCALAR_BELOW:  # friend, foe, absorbed, level, held per agent
            self._rows = [[*map(float, row), 0, 0] for row in self._initial]
        self._step = 0
        self._coding = self._coded is not None
        if self._coding:
            zeros = np.zeros(n, dtype=np.int64)
            self._set_codes(zeros, zeros)

    def _state(self, k: int) -> npt.NDArray[Any]:
        if self._rows is not None:
            return np.array([row[k] for row in self._rows], dtype=_DTYPES[k if k < 3 else 4])
        if k < 3:
            state: FloatArray = self._s[k].copy()
            return state
        if self._coding:
            assert self._coded is not None
            return self._coded[4].levels.take(self._codep) if k == 3 else self._held_codes()
        if k == 3:
            return self._level.astype(np.int64)
        held: IntArray = self._step - (self._due - self.dwell)  # steps since the level moved
        return held

    friend = property(lambda self: self._state(0), doc="s_friend per agent")
    foe = property(lambda self: self._state(1), doc="s_foe per agent")
    absorbed = property(lambda self: self._state(2), doc="s_absorbed per agent")
    level = property(lambda self: self._state(3), doc="the expressed level per agent")
    held = property(lambda self: self._state(4), doc="steps the level has been held per agent")

    def _setup(self) -> None:
        """What each step reuses: threshold tables, the scalar path's per-agent parameters."""
        self._friend_columns = _columns(self.friend_thresholds)
        self._foe_columns = _columns(self.foe_thresholds)
        self._shared_thresholds = all(isinstance(c, float) for c in self._friend_columns) and all(
            isinstance(c, float) for c in self._foe_columns
        )
        self._friend_edges = np.array(self.friend_thresholds[0])
        self._foe_edges = np.array(self.foe_thresholds[0])
        limits = np.unique(self.rate_limit)
        self._uniform_limit = int(limits[0]) if limits.size == 1 else None
        dwells = np.unique(self.dwell)
        self._uniform_dwell = int(dwells[0]) if dwells.size == 1 else None
        spec = self.spec
        self._absorbed_neutral = spec.while_absorbed is WhileAbsorbed.NEUTRAL
        self._bottom = spec.levels[-1].level
        # levels and their differences in bytes when they fit (at most ±63 each way)
        widest = max(abs(spec.levels[0].level), abs(self._bottom))
        self._small: Any = np.int8 if widest <= 63 else np.int16
        self._steps_table = np.array([r.steps for r in reversed(spec.levels)], dtype=np.int64)
        self._score_table = np.array([r.score for r in reversed(spec.levels)], dtype=np.int64)
        self._level_tables = (self._steps_table, self._score_table, self._bottom)
        self._steps_list = self._steps_table.tolist()
        self._score_list = self._score_table.tolist()
        self._params = [
            (self.trees[int(self.tree_index[i])], float(self.w[i]),
             tuple(self.friend_thresholds[i].tolist()), tuple(self.foe_thresholds[i].tolist()),
             int(self.dwell[i]), int(self.rate_limit[i]))
            for i in range(self.n if self.n < SCALAR_BELOW else 0)
        ]  # fmt: skip
        self._names = sorted({name for tree in self.trees for name in tree.features})
        self._f = np.empty((3, self.n))  # w * (f_friend, f_foe, f_absorbed) of a step
        self._f_rows = tuple(self._f)
        tables = self.trees[0].batch_tables() if len(self.trees) == 1 else None
        self._w_uniform = float(self.w[0]) if (self.w == self.w[0]).all() else None
        if tables is not None and self._w_uniform is not None:  # w * f per cell, once
            tables = (self._w_uniform * tables[0], self._w_uniform * tables[1])
        self._tables = tables
        self._fast = self._fast_plan()
        self._coded = self._coded_plan()
        self._cycle_value = _cycle(self.spec.absorbed, 1.0)  # f_absorbed(t) itself
        tree = self.trees[0]
        one = self.n == 1 and bool(tree._plan) and tree.features == set(self._names)
        self._one = tree if one else None
        self._one_plan = tuple(
            (*entry, entry[2] is None or entry[2].flag) for entry in (tree._plan if one else ())
        )
        sizes = [self.n] if len(self.trees) == 1 else [g.size for g in self._groups]
        self._defaults = [t.default_arrays(k) for t, k in zip(self.trees, sizes, strict=True)]

    def _inputs(self, features: Mapping[str, object]) -> tuple[FloatArray, FloatArray]:
        if len(self.trees) == 1:
            return self.trees[0].evaluate_batch(features, self.n, defaults=self._defaults[0])
        f_friend = np.empty(self.n)
        f_foe = np.empty(self.n)
        for tree, idx, defaults in zip(self.trees, self._groups, self._defaults, strict=True):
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
            friend, foe = tree.evaluate_batch(subset, idx.size, agents=idx, defaults=defaults)
            f_friend[idx] = friend
            f_foe[idx] = foe
        return f_friend, f_foe

    def step(self, features: Mapping[str, object]) -> BatchExpression:
        """Read one array per feature (length n), update every agent and return the arrays."""
        if type(features) is not dict and not isinstance(features, Mapping):
            raise InputError(f"batch features must be a mapping, got {type(features).__name__}")
        if self._coded is not None:
            out = self._coded_step(features)
            if out is not None:
                return out
            if self._coding:  # the general way holds levels and due steps
                self._decode()
        elif self._one is not None:
            return self._one_step(features)
        elif self._rows is not None:
            return self._scalar_step(features)
        if self._fast is not None:
            return self._fast_step(features)
        return self._vector_step(features)

    def _vector_step(self, features: Mapping[str, object]) -> BatchExpression:
        """The scalar model's operations, in its order, on every agent at once:
        ``s_i + w * f_i``, divided by the sum; Figure 1's target; dwell and rate limit."""
        spec = self.spec
        step = self._step
        t = step / spec.rate
        f = self._weighted_inputs(features, spec.absorbed.value(t))
        state = self._s + f
        state /= np.add.reduce(state, axis=0)  # (friend + foe) + absorbed, as the scalar
        friend, foe, absorbed = state
        is_absorbed = absorbed > spec.absorbed.active_above
        # masks multiplied in: a masked store is several times slower on a random mask
        not_absorbed = ~is_absorbed if is_absorbed.any() else None  # None: nobody is absorbed
        target = self._target(friend, foe)
        if not_absorbed is not None:
            target *= not_absorbed  # an absorbed agent's target is neutral
        level = self._advance(target, step, is_absorbed, not_absorbed)
        self._s, self._step = state, step + 1
        out: BatchExpression = _new(BatchExpression)
        out.step, out.t = step, t
        out._data = [friend, foe, absorbed, target, level, None, None, is_absorbed]
        out._levels, out._keys = self._level_tables, None
        return out

    def _fast_plan(self) -> tuple[Any, ...] | None:
        """What :meth:`_fast_step` reuses, when it applies: one tree with a checked table,
        one ``w``, dwell, rate limit and threshold set for all, fewer than ``COUNT_FROM``."""
        table = self.trees[0]._checked if len(self.trees) == 1 else None
        if (
            table is None
            or self._tables is None
            or self._w_uniform is None
            or not self._shared_thresholds
            or self._uniform_dwell is None
            or self._uniform_limit is None
            or self.n >= COUNT_FROM
        ):
            return None
        friend, foe = self._tables
        same = np.array_equal(self._friend_edges, self._foe_edges)
        downs = None if same else self._foe_edges.searchsorted
        active = np.array(self.spec.absorbed.active_above, dtype=np.float64)
        now = np.zeros((), dtype=np.int64)  # the step, as a 0-d array
        ups = self._friend_edges.searchsorted
        present, moves = (table.present, self._moves()) if same else (None, None)
        lean = None
        if present is not None and moves is not None:  # see _lean_advance
            numbers, flags, shift = present
            lean = (numbers, flags, friend[shift:].take, foe[shift:].take, *moves)
        return (table.index, friend.take, foe.take, ups, downs, active, now, lean)

    def _coded_plan(self) -> tuple[Any, ...] | None:
        """What :meth:`_coded_step` reuses: per number its search and its regions' offsets
        (refused regions far past the tables' ends), the flags, the tables' lookups, the
        searches of doubled thresholds and the level codes; None unless the lean path of
        :meth:`_fast_plan` applies (its friend and foe thresholds may differ)."""
        fast, table = self._fast, self.trees[0]._checked
        if fast is None or table is None or table.present is None or self.n < SCALAR_BELOW:
            return None
        top, bottom = self.spec.levels[0].level, self._bottom
        if (top, bottom) != (len(self._friend_edges), -len(self._foe_edges)):
            return None
        dwell, limit = self._uniform_dwell, self._uniform_limit
        assert dwell is not None and limit is not None
        same = np.array_equal(self._friend_edges, self._foe_edges)
        codes = level_codes(top, bottom, dwell, limit, self._absorbed_neutral, same)
        if codes is None:
            return None
        names, flags, shift = table.present
        sizes = [f.thresholds.size + 1 for f in table.features]
        refused = np.isnan(table.friend.reshape(sizes))
        numbers = []
        for axis, f in enumerate(table.features[: len(names)]):
            others = tuple(k for k in range(len(sizes)) if k != axis)
            offsets = np.arange(sizes[axis], dtype=np.intp) * (f.stride or 1)
            offsets[refused.all(axis=others)] = 1 << 40  # any index from it is out of range
            numbers.append((f.name, f.search, offsets.take))
        friend, foe = self._tables if self._tables is not None else (table.friend, table.foe)
        searches = (
            repeated(self._friend_edges, codes.up).searchsorted,
            None if same else repeated(self._foe_edges, codes.down).searchsorted,
            np.array([self.spec.absorbed.active_above]).searchsorted,
        )
        takes = (friend[shift:].take, foe[shift:].take)
        assert self._w_uniform is not None
        cycle = _cycle(self.spec.absorbed, self._w_uniform)
        steps, score = (t.take(codes.level - bottom) for t in self._level_tables[:2])
        outputs = (codes.target, codes.level, steps, score, codes.absorbed)  # per key
        plan = (tuple(numbers), flags, takes, searches, codes, (self.n,), cycle, self.spec.rate)
        return (*plan, outputs)

    def _coded_step(self, features: Mapping[str, object]) -> BatchExpression | None:
        """:meth:`_fast_step` with the levels as codes (see ``_levelcodes``), when every
        feature is a plain array of valid values; None (nothing changed) for anything else."""
        assert self._coded is not None
        numbers, flags, takes, searches, codes, shape, weighted, rate, by_key = self._coded
        get = features.get
        index: Any = None
        for name, search, offsets in numbers:
            raw: Any = get(name)
            if type(raw) is not _ARRAY or raw.dtype is not _F64 or raw.shape != shape:
                return None
            region = offsets(search(raw))
            index = region if index is None else _sum(index, region, index)
        for name in flags:
            raw = get(name)
            if type(raw) is not _ARRAY or raw.dtype is not _BOOL or raw.shape != shape:
                return None
            _sum(index, raw, index)
        f = self._f
        try:
            takes[0](index, out=f[0])  # a refused value's region: an IndexError
        except IndexError:
            return None
        takes[1](index, out=f[1], mode="clip")
        if not self._coding:
            self._encode()
        elif self._since == SYNC:
            self._sync()
        step = self._step
        t = step / rate
        f[2].fill(weighted(t))  # w * f_absorbed
        state = _sum(self._s, f)
        friend, foe, absorbed = state[0], state[1], state[2]
        total = _sum(friend, foe)  # (friend + foe) + absorbed, as the scalar
        _divide(state, _sum(total, absorbed, total), state)
        if searches[1] is None:  # twice the thresholds passed on each side: one search
            passed = searches[0](state[:2])
            keys = _subtract(passed[0], passed[1])  # at most one side passes
        else:
            keys = searches[0](friend)  # each side's count premultiplied by its own search
            _sum(keys, searches[1](foe), keys)
        _sum(keys, searches[2](absorbed), keys)
        _sum(keys, self._codep, keys)
        self._codep = codes.next.take(keys)
        self._s, self._step, self._since = state, step + 1, self._since + 1
        out: BatchExpression = _new(BatchExpression)
        out.step, out.t = step, t
        out._data = [friend, foe, absorbed, None, None, None, None, None]
        out._levels, out._keys = self._level_tables, (keys, by_key)
        return out

    def _held_codes(self) -> IntArray:
        """The exact steps held from the codes, their counts since the last sync and extra."""
        assert self._coded is not None
        held: IntArray = self._coded[4].held.take(self._codep)
        held += self._extra * (held == self._h_sync + self._since)  # unmoved since the sync
        return held

    def _set_codes(self, level: IntArray, held: IntArray) -> None:
        assert self._coded is not None
        codes: LevelCodes = self._coded[4]
        capped = np.minimum(held, codes.dwell)
        self._codep = codes.codep(level, capped)
        self._extra = held - capped
        self._h_sync = capped
        self._since = 0

    def _sync(self) -> None:
        """Counts beyond the dwell out of the codes, into ``extra``."""
        assert self._coded is not None
        self._set_codes(self._coded[4].levels.take(self._codep), self._held_codes())

    def _decode(self) -> None:
        """From codes to the general way's levels and due steps."""
        assert self._coded is not None
        held = self._held_codes()
        self._level = self._coded[4].levels.take(self._codep)
        self._due = self._step + self._coded[4].dwell - held
        self._coding = False

    def _encode(self) -> None:
        """From the general way's levels and due steps to codes."""
        held = self._step - (self._due - self.dwell)
        self._set_codes(self._level.astype(np.int64), held)
        self._coding = True

    def _moves(self) -> tuple[Any, Any, Any, Any] | None:
        """Dwell and rate limit as one lookup: ``moves[targets[target] + offsets[level] +
        ready]`` is the next level from Figure 1's, the level (a negative one indexes from
        the end) and whether it may move, ``absorbed[level]`` an absorbed agent's; None
        unless the levels run from minus the foe thresholds to the friend thresholds."""
        ups, downs = len(self._friend_edges), len(self._foe_edges)
        top, bottom = self.spec.levels[0].level, self._bottom
        limit = self._uniform_limit
        if (top, bottom) != (ups, -downs) or limit is None:
            return None
        size = top - bottom + 1
        moves: list[int] = []
        targets = np.zeros(size, dtype=np.int64)
        for target in range(bottom, top + 1):
            targets[target % size] = (target - bottom) * size * 2
            for level in range(bottom, top + 1):  # not ready, then ready
                moves += [level, level + max(-limit, min(limit, target - level))]
        offsets = np.zeros(size, dtype=np.int64)
        absorbed = np.zeros(size, dtype=np.int64)  # neutral, or towards it by the limit
        for level in range(bottom, top + 1):
            offsets[level % size] = 2 * (level - bottom)
            if not self._absorbed_neutral:
                absorbed[level % size] = level + max(-limit, min(limit, -level))
        table = np.array(moves, dtype=np.int64)
        return targets.__getitem__, offsets.__getitem__, table.__getitem__, absorbed.__getitem__

    def _fast_step(self, features: Mapping[str, object]) -> BatchExpression:
        """:meth:`_vector_step` for the usual batch (see :meth:`_fast_plan`) in as few numpy
        calls as the arithmetic needs; anything unusual goes the general way. Scalars meet
        arrays as 0-d arrays (a Python number is converted on every call)."""
        assert self._fast is not None
        index_of, take_friend, take_foe, ups, _, active, now, lean = self._fast
        index = None if lean is None else _present_index(lean[0], lean[1], features, self.n)
        if index is not None:  # every feature a plain array: the tables shifted by the flags
            take_friend, take_foe = lean[2], lean[3]
        elif (index := index_of(features, self.n)) is None:
            return self._vector_step(features)
        f_friend, f_foe, f_absorbed = self._f_rows
        take_friend(index, out=f_friend, mode="clip")
        take_foe(index, out=f_foe, mode="clip")
        spec, step = self.spec, self._step
        t = step / spec.rate
        f_absorbed.fill(self._w_uniform * spec.absorbed.value(t))  # type: ignore[operator]
        state = self._s + self._f
        state /= _add(state, axis=0)  # (friend + foe) + absorbed, as the scalar
        calm = state[2] <= active  # False where absorbed, and where a refused value is NaN
        now.fill(step)
        ready = self._due <= now
        out: BatchExpression = _new(BatchExpression)
        if lean is not None:
            passed = ups(state[:2])
            target = passed[0] - passed[1]  # at most one side passes (see _target)
            key = lean[4](target)
            key += lean[5](self._level)
            key += ready
            level = lean[6](key)
            is_absorbed = None
            if _count(calm) != self.n:  # someone absorbed, or a refused value
                if not math.isfinite(_add(f_friend)):
                    return self._vector_step(features)
                is_absorbed = ~calm  # an absorbed agent's target is neutral, its level lean[7]
                np.copyto(level, lean[7](self._level), where=is_absorbed)
                target *= calm
            np.putmask(self._due, level != self._level, step + (self._uniform_dwell or 0))
        else:
            moved = self._fast_advance(state, calm, ready, step)
            if moved is None:  # a refused value: the general way names it
                return self._vector_step(features)
            target, level, is_absorbed = moved
        self._level, self._s, self._step = level, state, step + 1
        out.step, out.t = step, t
        out._data = [state[0], state[1], state[2], target, level, None, None, is_absorbed]
        out._levels, out._keys = self._level_tables, None
        return out

    def _fast_advance(
        self, state: FloatArray, calm: BoolArray, ready: BoolArray, step: int
    ) -> tuple[IntArray, IntArray, BoolArray | None] | None:
        """Target, level and who is absorbed (None: nobody) of a :meth:`_fast_step` with
        someone absorbed or unlike thresholds; None for a refused value (nothing changed)."""
        assert self._fast is not None
        ups, downs = self._fast[3], self._fast[4]
        if downs is None:  # friend and foe share their thresholds: one search for both
            passed = ups(state[:2])
            target = passed[0] - passed[1]  # at most one side passes (see _target)
        else:
            target = ups(state[0])
            target -= downs(state[1])
        is_absorbed: BoolArray | None = None  # None: nobody (read as all False)
        if _count(calm) != self.n:
            if not math.isfinite(_add(self._f[0])):
                return None
            is_absorbed = ~calm
            target *= calm
            ready |= is_absorbed
        level = self._level
        diff = target - level
        self._limit(diff)
        diff *= ready
        np.putmask(self._due, diff.astype(bool), step + (self._uniform_dwell or 0))
        diff += level
        if self._absorbed_neutral and is_absorbed is not None:
            diff *= calm
        return target, diff, is_absorbed

    def _limit(self, diff: IntArray) -> None:
        """Clip the moves in ``diff`` to the shared rate limit, in place."""
        limit: Any = self._uniform_limit
        if limit == 1:
            np.sign(diff, out=diff)
        else:
            np.minimum(diff, limit, out=diff)
            np.maximum(diff, -limit, out=diff)

    def _weighted_inputs(self, features: Mapping[str, object], f_absorbed: float) -> FloatArray:
        """``w * (f_friend, f_foe, f_absorbed)`` per agent, before any state changes (an
        error changes none): through the tree's checked table when the features are plain
        arrays and valid, else through :meth:`_inputs` and its checks and messages."""
        f, w, tables = self._f, self._w_uniform, self._tables
        index = None if tables is None else self.trees[0].region_index(features, self.n)
        if index is not None and tables is not None:
            tables[0].take(index, out=f[0], mode="clip")
            tables[1].take(index, out=f[1], mode="clip")
            if not math.isfinite(np.add.reduce(f[0])):  # a NaN cell: a refused value
                index = None
        if index is None:
            f[0], f[1] = self._inputs(features)
            f[:2] *= self.w if w is None else w
        elif w is None:
            f[:2] *= self.w
        if w is None:
            np.multiply(self.w, f_absorbed, out=f[2])
        else:
            f[2] = w * f_absorbed
        return f

    def _target(self, friend: FloatArray, foe: FloatArray) -> IntArray:
        """Figure 1's level: thresholds rise strictly, so the count of those passed is it.
        Every threshold is at least 1/2 and the state sums to 1, so at most one side
        passes any (exactly, in floating point too): the level is ups - downs."""
        if self._shared_thresholds and self.n < COUNT_FROM:  # the count of thresholds < x
            ups: IntArray = self._friend_edges.searchsorted(friend)
            ups -= self._foe_edges.searchsorted(foe)
            return ups
        # bytes: a comparison's bools read as int8 and added up
        up = np.zeros(self.n, dtype=self._small)
        for column in self._friend_columns:
            up += (friend > column).view(np.int8)
        for column in self._foe_columns:
            up -= (foe > column).view(np.int8)
        return up

    def _advance(
        self, target: IntArray, step: int, is_absorbed: BoolArray, not_absorbed: BoolArray | None
    ) -> IntArray:
        """Dwell and rate limit towards ``target``; neutral at once while absorbed.

        A level may move once it has been held ``dwell`` steps (``_due``: the step it may
        move at), or at once while absorbed; it moves by at most the rate limit."""
        level = self._level
        diff = target - level
        ready = self._due <= step
        if not_absorbed is not None:
            ready |= is_absorbed
        limit = self._uniform_limit
        if limit == 1:
            diff = np.sign(diff)
        else:
            bound: Any = limit or self.rate_limit
            np.minimum(diff, bound, out=diff)
            np.maximum(diff, -bound, out=diff)
        diff *= ready
        moved = diff != 0
        diff += level
        if self._absorbed_neutral and not_absorbed is not None:
            # neutral at once: overrides the rate limit and the dwell (an absorbed agent's
            # target is 0, so it moved wherever its level was not 0)
            diff *= not_absorbed
        dwell: Any = self._uniform_dwell or self.dwell
        np.copyto(self._due, step + dwell, where=moved)
        self._level = diff
        return diff

    def _columns(self, features: Mapping[str, object]) -> dict[str, list[Any]]:
        """One list of Python values per feature the trees read."""
        n = self.n
        columns: dict[str, list[Any]] = {}
        for name in self._names:
            raw = features.get(name)
            if raw is None:
                continue
            if type(raw) is np.ndarray and raw.shape == (n,):
                columns[name] = raw.tolist()
                continue
            arr = np.asarray(raw)
            if arr.ndim == 0:
                columns[name] = [arr.item()] * n
            elif arr.shape != (n,):
                raise InputError(f"feature `{name}` must have shape ({n},), got {arr.shape}")
            else:
                columns[name] = arr.tolist()
        return columns

    def _scalar_inputs(self, features: Mapping[str, object]) -> list[tuple[float, float]]:
        """``(f_friend, f_foe)`` per agent, before any state changes (an error changes none)."""
        columns = self._columns(features)
        if len(self.trees) == 1:
            found = self.trees[0].evaluate_columns(columns, self.n)
            if found is not None:
                return found
        inputs = []
        for i, params in enumerate(self._params):
            record = {name: values[i] for name, values in columns.items()}
            try:
                inputs.append(params[0].evaluate(record))
            except InputError as exc:
                raise InputError(f"agent {i}: {exc}") from None
        return inputs

    def _one_input(self, tree: DecisionTree, features: Mapping[str, object]) -> tuple[float, float]:
        """``(f_friend, f_foe)`` of a batch of one: each feature read once, its region found by
        binary search (the checks of :meth:`DecisionTree.values`)."""
        index = 0
        for name, default, domain, lower, upper, edges, stride, flag in self._one_plan:
            raw = features.get(name)
            if type(raw) is np.ndarray and raw.shape == (1,):
                x = raw.item()
            elif raw is None:
                x = default
            else:
                x = self._columns({name: raw})[name][0]
            if x is None:
                x = default
                if x is None:
                    raise _missing(name, tree.name, "the batch for agent 0")
            if flag and type(x) is bool:  # a flag reads a bool as 0 or 1
                x = 1.0 if x else 0.0
            elif type(x) is not float or not lower <= x <= upper or not math.isfinite(x):
                try:
                    x = _check_number(tree.name, name, x, domain)
                except InputError as exc:
                    raise InputError(f"agent 0: {exc}") from None
            index += bisect.bisect_left(edges, x) * stride
        table = tree._table
        assert table is not None
        return table.friend_list[index], table.foe_list[index]

    def _one_step(self, features: Mapping[str, object]) -> BatchExpression:
        """A batch of one agent: :class:`EmotionModel`'s arithmetic on one row, no lists."""
        assert self._one is not None and self._rows is not None
        f_friend, f_foe = self._one_input(self._one, features)
        spec = self.spec
        t = self._step / spec.rate
        _, w, up, down, dwell, limit = self._params[0]
        row = self._rows[0]
        friend = row[0] + w * f_friend
        foe = row[1] + w * f_foe
        absorbed = row[2] + w * self._cycle_value(t)
        total = friend + foe + absorbed
        friend /= total
        foe /= total
        absorbed /= total
        is_absorbed = absorbed > spec.absorbed.active_above
        target = 0 if is_absorbed else target_level(friend, foe, up, down)
        level, held = next_level(
            dwell, limit, row[3], row[4], target, is_absorbed, self._absorbed_neutral
        )
        row[:] = friend, foe, absorbed, level, held
        k = level - self._bottom
        step = self._step
        self._step = step + 1
        out: BatchExpression = _new(BatchExpression)
        out.step, out.t = step, t
        out._data = [(friend,), (foe,), (absorbed,), (target,), (level,),
                     (self._steps_list[k],), (self._score_list[k],), (is_absorbed,)]  # fmt: skip
        return out

    def _scalar_step(self, features: Mapping[str, object]) -> BatchExpression:
        """A small batch, agent by agent: :class:`EmotionModel`'s arithmetic, no numpy."""
        inputs = self._scalar_inputs(features)
        spec = self.spec
        t = self._step / spec.rate
        f_absorbed = self._cycle_value(t)
        active, neutral, bottom = spec.absorbed.active_above, self._absorbed_neutral, self._bottom
        out: list[tuple[Any, ...]] = []
        assert self._rows is not None
        for row, (_, w, up, down, dwell, limit), (f_friend, f_foe) in zip(
            self._rows, self._params, inputs, strict=True
        ):
            friend = row[0] + w * f_friend
            foe = row[1] + w * f_foe
            absorbed = row[2] + w * f_absorbed
            total = friend + foe + absorbed
            friend /= total
            foe /= total
            absorbed /= total
            is_absorbed = absorbed > active
            target = 0 if is_absorbed else target_level(friend, foe, up, down)
            level, held = next_level(dwell, limit, row[3], row[4], target, is_absorbed, neutral)
            row[:] = friend, foe, absorbed, level, held
            k = level - bottom
            out.append((friend, foe, absorbed, target, level, self._steps_list[k],
                        self._score_list[k], is_absorbed))  # fmt: skip
        step = self._step
        self._step = step + 1
        return BatchExpression(step, t, *zip(*out, strict=True))

    def faces(self, level: IntArray) -> list[str]:
        """The face name for each level in ``level``."""
        return [self.spec.rows[int(k)].face for k in level]
