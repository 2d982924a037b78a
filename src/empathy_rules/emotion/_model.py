"""The emotion model of paper 001 §3.1: state vector, absorbed cycle and graded expression.

Each step: ``s_i <- s_i + w * f_i`` for friend, foe (from a decision tree over the step's
features) and absorbed (from the self-absorbed cycle), then L1 normalisation. The target level
follows Figure 1's thresholds; the expressed level moves towards it by at most ``rate_limit``
degrees per step and only after the current level was held ``dwell`` steps. While the robot
is self-absorbed it shows neutral at once (``while_absorbed: neutral``, the paper's "takes on
the neutral expression"), or moves towards neutral under the rate limit with the dwell waived
(``while_absorbed: rate-limited``).
"""

from __future__ import annotations

import enum
import math
import random
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

from empathy_rules.diagnostics import SourceLocation
from empathy_rules.emotion._trees import DecisionTree
from empathy_rules.errors import InputError

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "AbsorbedCycle",
    "EmotionModel",
    "EmotionModelSpec",
    "Expression",
    "FallShape",
    "LevelRow",
    "StateComponent",
    "WhileAbsorbed",
]


class StateComponent(enum.Enum):
    """The components of the emotional state vector ``s``."""

    FRIEND = "friend"
    """Trust in the person: drives the positive (friendly) levels."""
    FOE = "foe"
    """Mistrust of the person: drives the negative levels."""
    ABSORBED = "absorbed"
    """Self interest: the robot's own needs; keeps the expression neutral."""


class WhileAbsorbed(enum.Enum):
    """What the robot shows while it is self-absorbed (``s_absorbed > active_above``)."""

    NEUTRAL = "neutral"
    """The neutral face on every self-absorbed step: the absorbed state overrides the rate
    limit and the dwell (the paper: "in this self-absorbed state, it takes on the neutral
    expression"). Afterwards the dwell and the rate limit apply again, from neutral."""
    RATE_LIMITED = "rate-limited"
    """The target is neutral and the dwell is waived, but the level still moves by at most
    ``rate_limit`` degrees a step (from level 2: 1, then neutral)."""


@dataclass(frozen=True)
class LevelRow:
    """One row of Figure 1: a level, its threshold and its outputs.

    Positive levels are reached when ``s_friend > above``, negative ones when
    ``s_foe > above``; level 0 (neutral) has no threshold. ``steps`` is the motion towards the
    person (negative: away) and ``score`` the change in the player's score.
    """

    level: int
    face: str
    motion: str
    steps: int
    score: int
    above: float | None = None
    location: SourceLocation | None = field(default=None, compare=False)


class FallShape(enum.Enum):
    """How the self-absorbed drive falls after its rise (the last two thirds of a period)."""

    LINEAR = "linear"
    """At ``fall`` per second, clamped at 0 (then it rests at 0 until the next period)."""
    EXPONENTIAL = "exponential"
    """``peak * exp(-fall * s)``, ``s`` seconds after the rise: fast at first, falling for the
    whole rest of the period (the paper: "decreases at a fast rate for the other two thirds")."""


@dataclass(frozen=True)
class AbsorbedCycle:
    """The self-absorbed cycle ``f_absorbed(t)``: a slow rise, then a fast fall.

    In each ``period`` (seconds) the value rises from 0 at ``rise`` per second for the first
    ``rise_time`` seconds (the paper: one third of the period), then falls for the rest:
    linearly at ``fall`` per second clamped at 0, or exponentially at rate ``fall`` (see
    :class:`FallShape`). ``phase`` (a fraction of a period) shifts the wave. The robot counts
    as self-absorbed while ``s_absorbed > active_above``.
    """

    period: float
    rise_time: float
    rise: float
    fall: float
    phase: float = 0.0
    active_above: float = 0.5
    fall_shape: FallShape = FallShape.LINEAR

    def __post_init__(self) -> None:
        for name in ("period", "rise_time", "rise", "fall", "phase", "active_above"):
            value = getattr(self, name)
            if not isinstance(value, int | float) or not math.isfinite(value):
                raise InputError(f"absorbed cycle `{name}` must be a finite number, got {value!r}")
        try:
            object.__setattr__(self, "fall_shape", FallShape(self.fall_shape))
        except ValueError:
            raise InputError(
                "absorbed cycle `fall_shape` must be linear or exponential, got "
                f"{self.fall_shape!r}"
            ) from None
        self._check_ranges()

    def _check_ranges(self) -> None:
        if self.period <= 0 or not 0 < self.rise_time < self.period:
            raise InputError(
                f"absorbed cycle needs 0 < rise_time < period, got rise_time={self.rise_time}, "
                f"period={self.period}"
            )
        if self.rise < 0 or self.fall < 0:
            raise InputError("absorbed cycle rates `rise` and `fall` must not be negative")
        if not 0 <= self.phase < 1:
            raise InputError(f"absorbed cycle `phase` must lie in [0, 1), got {self.phase}")
        if not 0 <= self.active_above <= 1:
            raise InputError(
                f"absorbed cycle `active_above` must lie in [0, 1], got {self.active_above}"
            )
        if self.fall_shape is FallShape.LINEAR and (
            self.fall * (self.period - self.rise_time) < self.peak
        ):
            raise InputError(
                f"absorbed cycle does not return to 0 within a period: it peaks at {self.peak:g} "
                f"but falls only {self.fall * (self.period - self.rise_time):g}"
            )

    @property
    def peak(self) -> float:
        """The highest value of the wave."""
        return min(1.0, self.rise * self.rise_time)

    def value(self, t: float) -> float:
        """``f_absorbed`` at ``t`` seconds, in [0, 1]."""
        u = math.fmod(t + self.phase * self.period, self.period)
        if u < self.rise_time:
            return min(1.0, self.rise * u)
        if self.fall_shape is FallShape.EXPONENTIAL:
            return self.peak * math.exp(-self.fall * (u - self.rise_time))
        return max(0.0, self.peak - self.fall * (u - self.rise_time))


def _finite(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(f"`{name}` must be a finite number, got {value!r}")
    return float(value)


def check_thresholds(side: str, values: tuple[float, ...]) -> None:
    """Raise unless ``values`` rise strictly and lie in [0.5, 1) (so one side at most holds)."""
    previous = -math.inf
    for value in values:
        _finite(f"{side} threshold", value)
        if not 0.5 <= value < 1.0:
            raise InputError(
                f"{side} threshold {value:g} must lie in [0.5, 1): at or below 1/2 both friend "
                "and foe could pass it, at 1 or above it can never be passed"
            )
        if value <= previous:
            raise InputError(
                f"{side} thresholds must rise with the level: {value:g} follows {previous:g}"
            )
        previous = value


@dataclass(frozen=True)
class EmotionModelSpec:
    """Everything an :class:`EmotionModel` needs, compiled from an ``emotion-model`` entry.

    ``levels`` holds Figure 1's rows, highest level first; ``tree`` is the decision tree
    computing ``f_friend`` and ``f_foe`` (``tree_name`` names it in the rule set).
    """

    name: str
    w: float
    rate: float
    dwell: int
    rate_limit: int
    initial: tuple[float, float, float]
    absorbed: AbsorbedCycle
    levels: tuple[LevelRow, ...]
    tree_name: str
    tree: DecisionTree | None = None
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)
    tree_location: SourceLocation | None = field(default=None, compare=False)
    while_absorbed: WhileAbsorbed = WhileAbsorbed.NEUTRAL
    friend_thresholds: tuple[float, ...] = field(init=False, compare=False)
    foe_thresholds: tuple[float, ...] = field(init=False, compare=False)
    rows: Mapping[int, LevelRow] = field(init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        w = _finite("w", self.w)
        if not 0.0 < w < 1.0:
            raise InputError(f"`w` must lie strictly between 0 and 1, got {w:g}")
        rate = _finite("rate", self.rate)
        if rate <= 0:
            raise InputError(f"`rate` (steps per second) must be positive, got {rate:g}")
        try:
            object.__setattr__(self, "while_absorbed", WhileAbsorbed(self.while_absorbed))
        except ValueError:
            raise InputError(
                "`while_absorbed` must be one of "
                + ", ".join(repr(v.value) for v in WhileAbsorbed)
                + f", got {self.while_absorbed!r}"
            ) from None
        for name in ("dwell", "rate_limit"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise InputError(f"`{name}` must be a whole number >= 1, got {value!r}")
        initial = tuple(_finite("initial state", v) for v in self.initial)
        if len(initial) != 3 or any(v < 0 for v in initial):
            raise InputError("the initial state needs three components, each >= 0")
        total = sum(initial)
        if total <= 0:
            raise InputError("the initial state is all zero: it cannot be normalised")
        object.__setattr__(
            self, "initial", (initial[0] / total, initial[1] / total, initial[2] / total)
        )
        rows = {row.level: row for row in self.levels}
        if len(rows) != len(self.levels):
            raise InputError("each level may appear only once in `levels`")
        top = max(rows, default=0)
        bottom = min(rows, default=0)
        if set(rows) != set(range(bottom, top + 1)) or 0 not in rows:
            raise InputError(
                f"levels must run without a gap from {bottom} to {top} and include 0 (neutral)"
            )
        if rows[0].above is not None:
            raise InputError("the neutral level 0 takes no threshold")
        friend = tuple(_threshold(rows[k]) for k in range(1, top + 1))
        foe = tuple(_threshold(rows[-k]) for k in range(1, -bottom + 1))
        check_thresholds("friend", friend)
        check_thresholds("foe", foe)
        ordered = tuple(rows[k] for k in range(top, bottom - 1, -1))
        object.__setattr__(self, "levels", ordered)
        object.__setattr__(self, "friend_thresholds", friend)
        object.__setattr__(self, "foe_thresholds", foe)
        object.__setattr__(self, "rows", rows)

    def with_tree(self, tree: DecisionTree) -> EmotionModelSpec:
        """This model reading its inputs through another tree (another desired behaviour)."""
        return replace(self, tree=tree, tree_name=tree.name)

    def with_options(self, **changes: Any) -> EmotionModelSpec:
        """A copy with some fields changed (e.g. ``w=0.2``), validated again."""
        return replace(self, **changes)

    def target_level(self, friend: float, foe: float) -> int:
        """Figure 1: the level the state calls for, before dwell and rate limits."""
        return target_level(friend, foe, self.friend_thresholds, self.foe_thresholds)


def target_level(
    friend: float,
    foe: float,
    friend_thresholds: tuple[float, ...],
    foe_thresholds: tuple[float, ...],
) -> int:
    """Figure 1 with the given thresholds (each side rising): +k when ``friend`` passes the
    k-th friend threshold, else -k for ``foe`` likewise, else 0."""
    level = 0
    for threshold in friend_thresholds:
        if friend > threshold:
            level += 1
        else:
            break
    if level:
        return level
    for threshold in foe_thresholds:
        if foe > threshold:
            level -= 1
        else:
            break
    return level


def _threshold(row: LevelRow) -> float:
    if row.above is None:
        raise InputError(f"level {row.level} needs a threshold `above`")
    return row.above


@dataclass(frozen=True)
class Expression:
    """What the robot shows after one step (Figure 1, §3.3), with the state that caused it."""

    step: int
    t: float
    friend: float
    foe: float
    absorbed: float
    target: int
    level: int
    face: str
    motion: str
    steps: int
    score: int
    self_absorbed: bool

    @property
    def state(self) -> dict[str, float]:
        """The state vector by component name."""
        return {"friend": self.friend, "foe": self.foe, "absorbed": self.absorbed}


_new = object.__new__
_set = object.__setattr__


def _expression(
    step: int,
    t: float,
    friend: float,
    foe: float,
    absorbed: float,
    target: int,
    level: int,
    row: LevelRow,
    self_absorbed: bool,
) -> Expression:
    """Build an :class:`Expression` without the frozen ``__init__``'s per-field cost (hot path)."""
    expr: Expression = _new(Expression)
    _set(expr, "__dict__", {
        "step": step, "t": t, "friend": friend, "foe": foe, "absorbed": absorbed,
        "target": target, "level": level, "face": row.face, "motion": row.motion,
        "steps": row.steps, "score": row.score, "self_absorbed": self_absorbed,
    })  # fmt: skip
    return expr


class EmotionModel:
    """One robot's emotional state toward one person, advanced one step per feature record.

    ``rng`` is accepted for models with stochastic parts; the bundled model is deterministic
    and does not draw from it.
    """

    def __init__(
        self,
        spec: EmotionModelSpec,
        *,
        tree: DecisionTree | None = None,
        rng: random.Random | np.random.Generator | None = None,
    ) -> None:
        if not isinstance(spec, EmotionModelSpec):
            raise InputError(f"EmotionModel needs an EmotionModelSpec, got {type(spec).__name__}")
        if tree is not None:
            spec = spec.with_tree(tree)
        if spec.tree is None:
            raise InputError(
                f"emotion model `{spec.name}` has no decision tree (tree `{spec.tree_name}` "
                "was not resolved): pass tree=..."
            )
        self.spec = spec
        self.rng = rng
        self._tree: DecisionTree = spec.tree
        self._absorbed_neutral = spec.while_absorbed is WhileAbsorbed.NEUTRAL
        self.reset()

    def reset(self, state: tuple[float, float, float] | None = None) -> None:
        """Back to step 0 with the initial (or the given) state and a neutral expression."""
        state = self.spec.initial if state is None else _normalised(state)
        self._friend, self._foe, self._absorbed = state
        self._step = 0
        self._level = 0
        self._held = 0

    @property
    def state(self) -> tuple[float, float, float]:
        """The current ``(friend, foe, absorbed)``."""
        return (self._friend, self._foe, self._absorbed)

    @property
    def level(self) -> int:
        """The currently expressed level."""
        return self._level

    def snapshot(self) -> dict[str, Any]:
        """The model's state as JSON data (state vector, step, level, dwell count);
        :meth:`restore` continues from it exactly."""
        return {
            "model": self.spec.name,
            "state": [self._friend, self._foe, self._absorbed],
            "step": self._step,
            "level": self._level,
            "held": self._held,
        }

    @classmethod
    def restore(
        cls,
        spec: EmotionModelSpec,
        state: Mapping[str, Any],
        *,
        tree: DecisionTree | None = None,
        rng: random.Random | np.random.Generator | None = None,
    ) -> EmotionModel:
        """The model a :meth:`snapshot` of ``spec``'s model describes."""
        model = cls(spec, tree=tree, rng=rng)
        try:
            friend, foe, absorbed = (_finite("state component", v) for v in state["state"])
            step, level, held = (int(state[k]) for k in ("step", "level", "held"))
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(
                f"not an emotion model snapshot: {type(exc).__name__}: {exc}"
            ) from None
        if level not in spec.rows or step < 0 or held < 0:
            raise InputError(f"not an emotion model snapshot of `{spec.name}`: level {level}")
        model._friend, model._foe, model._absorbed = friend, foe, absorbed
        model._step, model._level, model._held = step, level, held
        return model

    def step(self, features: Mapping[str, object]) -> Expression:
        """Read one feature record, update the state and return the expression."""
        spec = self.spec
        f_friend, f_foe = self._tree.evaluate(features)
        t = self._step / spec.rate
        f_absorbed = spec.absorbed.value(t)
        w = spec.w
        friend = self._friend + w * f_friend
        foe = self._foe + w * f_foe
        absorbed = self._absorbed + w * f_absorbed
        total = friend + foe + absorbed
        friend /= total
        foe /= total
        absorbed /= total
        self._friend, self._foe, self._absorbed = friend, foe, absorbed
        is_absorbed = absorbed > spec.absorbed.active_above
        target = 0 if is_absorbed else spec.target_level(friend, foe)
        level, self._held = next_level(
            spec.dwell, spec.rate_limit, self._level, self._held, target, is_absorbed,
            self._absorbed_neutral,
        )  # fmt: skip
        self._level = level
        step = self._step
        self._step = step + 1
        row = spec.rows[level]
        return _expression(step, t, friend, foe, absorbed, target, level, row, is_absorbed)


def next_level(
    dwell: int, limit: int, level: int, held: int, target: int, absorbed: bool, neutral: bool
) -> tuple[int, int]:
    """The expressed level after one step and how long it has been held (``dwell``, rate
    ``limit``, and what shows while self-absorbed: ``neutral`` is ``while_absorbed: neutral``)."""
    if absorbed and neutral:
        # the absorbed state overrides the rate limit and the dwell
        return (0, 1) if level else (0, held + 1)
    if target != level and (held >= dwell or absorbed):
        return level + max(-limit, min(limit, target - level)), 1
    return level, held + 1


def _normalised(state: tuple[float, float, float]) -> tuple[float, float, float]:
    values = tuple(_finite("state component", v) for v in state)
    if len(values) != 3 or any(v < 0 for v in values):
        raise InputError("a state needs three components (friend, foe, absorbed), each >= 0")
    total = sum(values)
    if total <= 0:
        raise InputError("the state is all zero: it cannot be normalised")
    return (values[0] / total, values[1] / total, values[2] / total)
