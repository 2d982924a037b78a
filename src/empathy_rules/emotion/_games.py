"""The games of paper 001: the one-player approach game and two-player Tug of War.

Positions are whole motion units (one unit per degree of motion per step) so that a game is
exact and the two-player game is symmetric under swapping the players; ``unit`` converts a
unit to metres for display. Players are any iterables of feature records (a simulated
participant, a recording); a trial also ends when a player's stream ends.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field

from empathy_rules.diagnostics import SourceLocation
from empathy_rules.emotion._model import EmotionModel, EmotionModelSpec, Expression, _finite
from empathy_rules.errors import InputError

__all__ = [
    "AtTimeout",
    "Behaviour",
    "Ending",
    "OnePlayerRules",
    "OnePlayerStep",
    "OnePlayerTrial",
    "ParticipantProfile",
    "Pull",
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

    def __post_init__(self) -> None:
        _check_seconds(self.seconds)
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
    model: EmotionModelSpec, rules: OnePlayerRules, player: Iterable[Mapping[str, object]]
) -> OnePlayerTrial:
    """Run one trial: the robot reads ``player``'s records for ``rules.seconds``."""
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
    return OnePlayerTrial(rules, tuple(steps), ending)


def _pull(rule: Pull, a: int, b: int) -> int:
    if rule is Pull.NET:
        return a - b
    if a > b:
        return max(a, 0)
    if b > a:
        return -max(b, 0)
    return 0


def play_tug_of_war(
    model: EmotionModelSpec,
    rules: TugOfWarRules,
    players: tuple[Iterable[Mapping[str, object]], Iterable[Mapping[str, object]]],
) -> TugOfWarTrial:
    """Run one Tug of War trial between ``players`` (A, B); the robot keeps a state toward each."""
    total = _check_model(model, rules)
    if not isinstance(players, tuple | list) or len(players) != 2:
        raise InputError("Tug of War needs exactly two players")
    robot_a, robot_b = EmotionModel(model), EmotionModel(model)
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
        ea, eb = robot_a.step(fa), robot_b.step(fb)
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
