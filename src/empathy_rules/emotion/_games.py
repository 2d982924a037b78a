"""The games of paper 001: the one-player approach game and two-player Tug of War.

Positions are whole motion units (one unit per degree of motion per step) so that a game is
exact and the two-player game is symmetric under swapping the players; ``unit`` converts a
unit to metres for display. Players are any iterables of feature records (a simulated
participant, a recording); a trial also ends when a player's stream ends.
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from empathy_rules.diagnostics import SourceLocation
from empathy_rules.emotion._model import (
    EmotionModel,
    EmotionModelSpec,
    Expression,
    WhileAbsorbed,
    _finite,
    next_level,
)
from empathy_rules.errors import InputError

if TYPE_CHECKING:
    from empathy_rules.emotion._trees import DecisionTree

__all__ = [
    "AtTimeout",
    "Behaviour",
    "Ending",
    "OnePlayerRules",
    "OnePlayerStep",
    "OnePlayerTrial",
    "ParticipantProfile",
    "Pull",
    "SharedAbsorbed",
    "TugOfWarRobot",
    "TugOfWarRules",
    "TugOfWarStep",
    "TugOfWarTrial",
    "Winner",
    "play_one_player",
    "play_tug_of_war",
]


class Pull(enum.Enum):
    """How the two players' motion outputs move the robot in Tug of War."""

    NET = "net"
    """Each player's motion output pulls (approach) or pushes (withdraw) along the line; the
    robot moves by their difference, so liking A and disliking B both move it towards A."""
    FAVOURED = "favoured"
    """Only the favoured player (the one with the larger motion output) counts: the robot
    approaches them at their approach speed; it stays put on a tie or if it approaches no one."""


class AtTimeout(enum.Enum):
    """Who wins Tug of War when time runs out before the robot reaches a player."""

    CLOSER = "closer"
    """The player the robot is closer to; a draw when it stands exactly in the middle."""
    DRAW = "draw"
    """Nobody: only reaching a player wins."""


class SharedAbsorbed(enum.Enum):
    """Whether the Tug of War robot has one self-absorbed value or one per player."""

    SHARED = "shared"
    """One state vector ``[friend_a, foe_a, friend_b, foe_b, absorbed]``, updated and
    L1-normalised as in §3.1: the robot's own needs are one value. Each player's expression
    reads that player's view ``(friend_p, foe_p, absorbed)``, renormalised."""
    PER_PLAYER = "per-player"
    """An independent model toward each player, each with its own absorbed value."""


class Winner(enum.Enum):
    """The outcome of a Tug of War trial."""

    A = "a"
    """The first player won."""
    B = "b"
    """The second player won."""
    DRAW = "draw"
    """Nobody won."""


class Ending(enum.Enum):
    """Why a trial ended."""

    TIMEOUT = "timeout"
    """The configured time ran out."""
    REACHED = "reached"
    """The robot reached a player (Tug of War)."""
    STREAM_END = "stream-end"
    """A player's feature stream ended early."""


def _check_seconds(seconds: float) -> None:
    if _finite("seconds", seconds) <= 0:
        raise InputError(f"a trial must last a finite time above 0 seconds, got {seconds}")


@dataclass(frozen=True)
class OnePlayerRules:
    """The one-player game: the robot starts ``start`` units away and moves by its motion.

    It never comes closer than 0 (it stays by the player) nor withdraws beyond ``far``.
    """

    name: str
    model: str
    seconds: float
    start: int
    far: int
    unit: float = 0.05
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        _check_seconds(self.seconds)
        if not 0 <= self.start <= self.far:
            raise InputError(
                f"one-player game needs 0 <= start <= far, got {self.start}, {self.far}"
            )


@dataclass(frozen=True)
class TugOfWarRules:
    """Tug of War: the robot starts midway between two players ``2 * reach`` units apart."""

    name: str
    model: str
    seconds: float
    reach: int
    pull: Pull = Pull.NET
    at_timeout: AtTimeout = AtTimeout.CLOSER
    unit: float = 0.05
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)
    absorbed: SharedAbsorbed = SharedAbsorbed.SHARED

    def __post_init__(self) -> None:
        _check_seconds(self.seconds)
        try:
            object.__setattr__(self, "absorbed", SharedAbsorbed(self.absorbed))
        except ValueError:
            raise InputError(
                f"Tug of War `absorbed` is shared or per-player, not {self.absorbed!r}"
            ) from None
        if self.reach < 1:
            raise InputError(f"Tug of War needs reach >= 1, got {self.reach}")


@dataclass(frozen=True)
class ParticipantProfile:
    """How a simulated participant behaves: typical pitch and motion variance, facing rate.

    Values vary log-normally with standard deviation ``spread`` (in natural-log units) and
    step-to-step correlation ``persistence``; ``facing`` is the fraction of steps facing.
    """

    pitch_variance: float
    motion_variance: float
    facing: float = 1.0
    spread: float = 0.5
    persistence: float = 0.8

    def __post_init__(self) -> None:
        if not (self.pitch_variance > 0 and self.motion_variance > 0):
            raise InputError("participant variances must be positive")
        if not (0 <= self.facing <= 1 and 0 <= self.persistence < 1 and self.spread >= 0):
            raise InputError(
                "participant needs facing in [0, 1], persistence in [0, 1), spread >= 0"
            )


@dataclass(frozen=True)
class Behaviour:
    """A desired behaviour of §4.2: the tree the robot uses and a participant who aims at it."""

    name: str
    tree: str
    participant: ParticipantProfile
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)


@dataclass(frozen=True)
class OnePlayerStep:
    """One step of a one-player trial."""

    expression: Expression
    distance: int
    score: int


@dataclass(frozen=True)
class OnePlayerTrial:
    """A finished one-player trial."""

    rules: OnePlayerRules
    steps: tuple[OnePlayerStep, ...]
    ending: Ending

    @property
    def score(self) -> int:
        """The final score."""
        return self.steps[-1].score if self.steps else 0

    @property
    def reached_at(self) -> float | None:
        """When the robot first reached the player (seconds), or None."""
        for s in self.steps:
            if s.distance == 0:
                return s.expression.t
        return None


@dataclass(frozen=True)
class TugOfWarStep:
    """One step of Tug of War: the expression toward each player and the robot's offset.

    ``offset`` counts units from the middle towards player A (negative: towards B).
    """

    a: Expression
    b: Expression
    offset: int
    score_a: int
    score_b: int


@dataclass(frozen=True)
class TugOfWarTrial:
    """A finished Tug of War trial."""

    rules: TugOfWarRules
    steps: tuple[TugOfWarStep, ...]
    winner: Winner
    ending: Ending


def _stream(player: Iterable[Mapping[str, object]], label: str) -> Iterator[Mapping[str, object]]:
    try:
        return iter(player)
    except TypeError:
        raise InputError(f"{label} must be an iterable of feature records") from None


def _check_model(model: EmotionModelSpec, rules: OnePlayerRules | TugOfWarRules) -> int:
    if not isinstance(model, EmotionModelSpec):
        raise InputError(f"a game needs an EmotionModelSpec, got {type(model).__name__}")
    return max(1, round(rules.seconds * model.rate))


def play_one_player(
    model: EmotionModelSpec,
    rules: OnePlayerRules,
    player: Iterable[Mapping[str, object]],
    *,
    observer: Callable[[OnePlayerStep], None] | None = None,
) -> OnePlayerTrial:
    """Run one trial: the robot reads ``player``'s records for ``rules.seconds``; ``observer``
    (e.g. a learning participant's ``observe``) sees each step as it is played."""
    total = _check_model(model, rules)
    robot = EmotionModel(model)
    stream = _stream(player, "player")
    distance, score = rules.start, 0
    steps: list[OnePlayerStep] = []
    ending = Ending.TIMEOUT
    for _ in range(total):
        features = next(stream, None)
        if features is None:
            ending = Ending.STREAM_END
            break
        expr = robot.step(features)
        distance = min(rules.far, max(0, distance - expr.steps))
        score += expr.score
        steps.append(OnePlayerStep(expr, distance, score))
        if observer is not None:
            observer(steps[-1])
    return OnePlayerTrial(rules, tuple(steps), ending)


def _pull(rule: Pull, a: int, b: int) -> int:
    if rule is Pull.NET:
        return a - b
    if a > b:
        return max(a, 0)
    if b > a:
        return -max(b, 0)
    return 0


class _PerPlayerRobot:
    """Two independent models (``absorbed: per-player``)."""

    def __init__(self, model: EmotionModelSpec) -> None:
        self._a, self._b = EmotionModel(model), EmotionModel(model)

    def step(
        self, fa: Mapping[str, object], fb: Mapping[str, object]
    ) -> tuple[Expression, Expression]:
        return self._a.step(fa), self._b.step(fb)


class _SharedRobot:
    """One state vector ``[friend_a, foe_a, friend_b, foe_b, absorbed]`` (``absorbed: shared``).

    The update is §3.1's: ``s_i <- s_i + w * f_i``, then L1 normalisation. The robot is
    self-absorbed when the absorbed value exceeds ``active_above`` in the view of the mean
    player, ``absorbed / (absorbed + (engaged_a + engaged_b) / 2)`` (the one-player reading
    when both players engage it alike); each player's level follows their own view.
    """

    def __init__(self, model: EmotionModelSpec) -> None:
        if model.tree is None:
            raise InputError(f"emotion model `{model.name}` has no decision tree")
        self._spec, self._tree = model, model.tree
        friend, foe, absorbed = model.initial
        self._a = [friend, foe]
        self._b = [friend, foe]
        self._absorbed = absorbed
        self._levels = [0, 0]
        self._held = [0, 0]
        self._step = 0
        self._neutral = model.while_absorbed is WhileAbsorbed.NEUTRAL

    def step(
        self, fa: Mapping[str, object], fb: Mapping[str, object]
    ) -> tuple[Expression, Expression]:
        spec, w = self._spec, self._spec.w
        t = self._step / spec.rate
        inputs = (self._tree.evaluate(fa), self._tree.evaluate(fb))
        for state, (f_friend, f_foe) in zip((self._a, self._b), inputs, strict=True):
            state[0] += w * f_friend
            state[1] += w * f_foe
        absorbed = self._absorbed + w * spec.absorbed.value(t)
        engaged_a, engaged_b = self._a[0] + self._a[1], self._b[0] + self._b[1]
        total = (engaged_a + engaged_b) + absorbed
        for state in (self._a, self._b):
            state[0] /= total
            state[1] /= total
        self._absorbed = absorbed = absorbed / total
        mean = (engaged_a + engaged_b) / total / 2
        is_absorbed = absorbed / (absorbed + mean) > spec.absorbed.active_above
        out = tuple(self._express(k, t, is_absorbed) for k in (0, 1))
        self._step += 1
        return out[0], out[1]

    def snapshot(self) -> dict[str, Any]:
        return {
            "a": list(self._a),
            "b": list(self._b),
            "absorbed": self._absorbed,
            "levels": list(self._levels),
            "held": list(self._held),
            "step": self._step,
        }

    def restore(self, state: Mapping[str, Any]) -> None:
        try:
            a, b = [float(v) for v in state["a"]], [float(v) for v in state["b"]]
            levels, held = [int(v) for v in state["levels"]], [int(v) for v in state["held"]]
            absorbed, step = float(state["absorbed"]), int(state["step"])
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"not a Tug of War robot snapshot: {exc}") from None
        if len(a) != 2 or len(b) != 2 or len(levels) != 2 or len(held) != 2 or step < 0:
            raise InputError("not a Tug of War robot snapshot: wrong shape")
        if not all(level in self._spec.rows for level in levels):
            raise InputError(f"not a Tug of War robot snapshot of `{self._spec.name}`")
        self._a, self._b, self._absorbed = a, b, absorbed
        self._levels, self._held, self._step = levels, held, step

    def _express(self, k: int, t: float, is_absorbed: bool) -> Expression:
        spec = self._spec
        friend, foe = self._a if k == 0 else self._b
        view = friend + foe + self._absorbed
        friend, foe, absorbed = friend / view, foe / view, self._absorbed / view
        target = 0 if is_absorbed else spec.target_level(friend, foe)
        level, self._held[k] = next_level(
            spec.dwell, spec.rate_limit, self._levels[k], self._held[k], target, is_absorbed,
            self._neutral,
        )  # fmt: skip
        self._levels[k] = level
        row = spec.rows[level]
        return Expression(
            self._step, t, friend, foe, absorbed, target, level, row.face, row.motion,
            row.steps, row.score, is_absorbed,
        )  # fmt: skip


class TugOfWarRobot:
    """The robot of one Tug of War game, stepped live: both players' features in, both
    expressions out, under ``rules.absorbed`` (one shared state vector, or one model per
    player), exactly as :func:`play_tug_of_war` steps it. ``tree`` replaces the model's
    decision tree (a desired behaviour's)."""

    def __init__(
        self, model: EmotionModelSpec, rules: TugOfWarRules, *, tree: DecisionTree | None = None
    ) -> None:
        if tree is not None:
            model = dataclasses.replace(model, tree=tree)
        self.rules = rules
        self._robot = (
            _SharedRobot(model)
            if rules.absorbed is SharedAbsorbed.SHARED
            else _PerPlayerRobot(model)
        )

    def step(
        self, fa: Mapping[str, object], fb: Mapping[str, object]
    ) -> tuple[Expression, Expression]:
        """One step: player A's and player B's feature records -> the robot's expression
        towards each."""
        return self._robot.step(fa, fb)

    def snapshot(self) -> dict[str, Any]:
        """The robot's state as JSON data; :meth:`restore` continues from it exactly."""
        robot = self._robot
        if isinstance(robot, _SharedRobot):
            return {"reading": "shared", **robot.snapshot()}
        return {"reading": "per-player", "a": robot._a.snapshot(), "b": robot._b.snapshot()}

    @classmethod
    def restore(
        cls,
        model: EmotionModelSpec,
        rules: TugOfWarRules,
        state: Mapping[str, Any],
        *,
        tree: DecisionTree | None = None,
    ) -> TugOfWarRobot:
        """The robot a :meth:`snapshot` describes (the same model, rules and tree)."""
        robot = cls(model, rules, tree=tree)
        inner = robot._robot
        if isinstance(inner, _SharedRobot) and state.get("reading") == "shared":
            inner.restore(state)
        elif isinstance(inner, _PerPlayerRobot) and state.get("reading") == "per-player":
            spec = inner._a.spec
            inner._a = EmotionModel.restore(spec, state["a"])
            inner._b = EmotionModel.restore(spec, state["b"])
        else:
            raise InputError(f"not a snapshot of a Tug of War robot under `{rules.absorbed}`")
        return robot


def play_tug_of_war(
    model: EmotionModelSpec,
    rules: TugOfWarRules,
    players: tuple[Iterable[Mapping[str, object]], Iterable[Mapping[str, object]]],
) -> TugOfWarTrial:
    """Run one Tug of War trial between ``players`` (A, B); the robot keeps a state toward each."""
    total = _check_model(model, rules)
    if not isinstance(players, tuple | list) or len(players) != 2:
        raise InputError("Tug of War needs exactly two players")
    robot = TugOfWarRobot(model, rules)
    stream_a = _stream(players[0], "player A")
    stream_b = _stream(players[1], "player B")
    offset = score_a = score_b = 0
    steps: list[TugOfWarStep] = []
    ending = Ending.TIMEOUT
    for _ in range(total):
        fa, fb = next(stream_a, None), next(stream_b, None)
        if fa is None or fb is None:
            ending = Ending.STREAM_END
            break
        ea, eb = robot.step(fa, fb)
        offset = max(-rules.reach, min(rules.reach, offset + _pull(rules.pull, ea.steps, eb.steps)))
        score_a += ea.score
        score_b += eb.score
        steps.append(TugOfWarStep(ea, eb, offset, score_a, score_b))
        if abs(offset) == rules.reach:
            ending = Ending.REACHED
            break
    if ending is Ending.REACHED or rules.at_timeout is AtTimeout.CLOSER:
        winner = Winner.A if offset > 0 else Winner.B if offset < 0 else Winner.DRAW
    else:
        winner = Winner.DRAW
    return TugOfWarTrial(rules, tuple(steps), winner, ending)
