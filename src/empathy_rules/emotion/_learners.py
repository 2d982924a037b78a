"""Simulated participants who learn what the robot likes from the feedback they can see.

A :class:`LearningParticipant` starts from a natural behaviour drawn from a prior (log-normal
pitch and motion variance), holds an *aim* for an episode of a few seconds, and judges it by
what its feedback condition shows (paper 001 §4.2: motion only, + face, + score, + both): the
robot's motion towards or away, its face level, the score's increase — each read with its own
perception noise. A better episode becomes the new aim (a (1+1) hill climb in log space); a
worse one is dropped, and the memory of the aim's worth fades; a newly kept aim is held for one
more episode, whose worth replaces the first impression (the robot answers with a lag). The
parameters are data (``emotion-participants`` kind); this is a rehearsal model, not a model of
real people.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from empathy_rules._lazy import LazyModule
from empathy_rules.diagnostics import SourceLocation
from empathy_rules.emotion._games import OnePlayerStep
from empathy_rules.emotion._model import Expression
from empathy_rules.errors import InputError

if TYPE_CHECKING:
    import numpy as np
else:
    np = LazyModule("numpy", globals(), "np")  # compiling learner profiles needs no numpy

__all__ = ["Channel", "ChannelNoise", "LearnerProfile", "LearningParticipant", "Prior"]


class Channel(enum.Enum):
    """What a participant can see of the robot's response (one feedback channel)."""

    MOTION = "motion"
    """The robot approaches (+1..+3) or withdraws (-1..-3): every condition shows it."""
    FACE = "face"
    """The face's level (-3..+3): graded and immediate."""
    SCORE = "score"
    """The score's increase (0..+3): exact, but blind to dislike (neutral and foe both 0)."""


@dataclass(frozen=True)
class Prior:
    """Where a participant starts: ``median`` and log spread ``spread`` of a log-normal."""

    median: float
    spread: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.median) and self.median > 0):
            raise InputError(f"a prior's median must be a positive number, got {self.median}")
        if not (math.isfinite(self.spread) and 0 <= self.spread <= 5):
            raise InputError(f"a prior's spread must lie in [0, 5], got {self.spread}")


@dataclass(frozen=True)
class ChannelNoise:
    """How one channel is perceived: ``weight`` in the judgement, Gaussian ``noise`` per step."""

    weight: float = 1.0
    noise: float = 0.0

    def __post_init__(self) -> None:
        for name in ("weight", "noise"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0 <= value <= 100):
                raise InputError(f"a channel's `{name}` must lie in [0, 100], got {value}")


@dataclass(frozen=True)
class LearnerProfile:
    """The parameters of the learning participants (one entry of ``emotion-participants``).

    ``pitch_variance`` and ``motion_variance`` are the priors of the natural behaviour;
    ``facing`` the share of steps facing the robot; ``jitter`` (log spread) and ``persistence``
    how steadily an aim is held; ``episode`` seconds per try; ``step`` the log size of a new
    try; ``forget`` how fast the remembered worth of the aim fades per episode; ``channels``
    how each feedback channel is read; ``conditions`` the channels each condition shows.
    """

    name: str
    pitch_variance: Prior
    motion_variance: Prior
    facing: float
    jitter: float
    persistence: float
    episode: float
    step: float
    forget: float
    channels: Mapping[Channel, ChannelNoise]
    conditions: Mapping[str, tuple[Channel, ...]]
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        checks = (
            ("facing", 0.0, 1.0), ("jitter", 0.0, 5.0), ("persistence", 0.0, 0.999),
            ("episode", 0.1, 600.0), ("step", 0.0, 5.0), ("forget", 0.0, 1.0),
        )  # fmt: skip
        for name, low, high in checks:
            value = getattr(self, name)
            if not (isinstance(value, int | float) and low <= value <= high):
                raise InputError(f"learner `{self.name}`: `{name}` must lie in [{low}, {high}]")
        if not self.conditions:
            raise InputError(f"learner `{self.name}` needs at least one feedback condition")
        for condition, shown in self.conditions.items():
            lacking = [c.value for c in shown if c not in self.channels]
            if not shown or lacking:
                raise InputError(
                    f"learner `{self.name}`: condition `{condition}` shows no channel or one "
                    f"without a perception entry ({', '.join(lacking) or 'none shown'})"
                )

    def shows(self, condition: str) -> tuple[Channel, ...]:
        """The channels of ``condition``, or an InputError naming the known ones."""
        try:
            return self.conditions[condition]
        except KeyError:
            raise InputError(
                f"unknown feedback condition `{condition}`; learner `{self.name}` has: "
                + ", ".join(self.conditions)
            ) from None


def _signal(channel: Channel, expr: Expression, moved: int) -> float:
    if channel is Channel.MOTION:
        return float(moved)  # what the player sees: the robot came closer (or went away)
    if channel is Channel.FACE:
        return float(expr.level)
    return float(expr.score)


class LearningParticipant:
    """A seeded participant who adapts its aim to the feedback of one condition.

    Iterate it for feature records; after each robot step call :meth:`observe` with the
    robot's :class:`Expression` (the games do, given ``observer=``). :meth:`start` begins a
    new desired behaviour from the participant's natural behaviour; what it learned of the
    previous one is kept only while the behaviour stays the same (the paper's grouped trials).
    """

    def __init__(
        self,
        profile: LearnerProfile,
        condition: str,
        *,
        seed: int,
        rate: float,
        audio: Any = None,
    ) -> None:
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise InputError(f"a seed is a whole number >= 0, got {seed!r}")
        if not (math.isfinite(rate) and rate > 0):
            raise InputError(f"the step rate must be a positive number, got {rate}")
        self.profile, self.condition = profile, condition
        self._shown = tuple((c, profile.channels[c]) for c in profile.shows(condition))
        self._rng = np.random.Generator(np.random.PCG64(seed))
        self._episode = max(1, round(profile.episode * rate))
        self._audio = audio
        self._natural = (
            math.log(profile.pitch_variance.median)
            + profile.pitch_variance.spread * float(self._rng.standard_normal()),
            math.log(profile.motion_variance.median)
            + profile.motion_variance.spread * float(self._rng.standard_normal()),
        )
        self.start()

    @property
    def aim(self) -> tuple[float, float]:
        """The pitch and motion variance the participant currently believes the robot likes."""
        return math.exp(self._aim[0]), math.exp(self._aim[1])

    @property
    def natural(self) -> tuple[float, float]:
        """The pitch and motion variance the participant started from."""
        return math.exp(self._natural[0]), math.exp(self._natural[1])

    def start(self) -> None:
        """Begin a new desired behaviour from the natural behaviour."""
        self._aim = self._natural
        self._worth = -math.inf
        self._try = self._natural
        self._seen: list[float] = []
        self._distance = 0
        self._confirming = False

    def observe(self, step: OnePlayerStep) -> None:
        """Read one step of a one-player trial through the condition's channels (with noise).

        Motion is what the player sees of it: the change in distance, so a robot already at
        the player (or at its farthest) shows none, whatever its motion output."""
        expr = step.expression
        before = self._distance if expr.step else step.distance + expr.steps
        moved, self._distance = before - step.distance, step.distance
        total = weights = 0.0
        for channel, perception in self._shown:
            noise = perception.noise * float(self._rng.standard_normal())
            total += perception.weight * (_signal(channel, expr, moved) + noise)
            weights += perception.weight
        self._seen.append(total / weights if weights else 0.0)
        if len(self._seen) >= self._episode:
            self._judge()

    def _judge(self) -> None:
        """End an episode: keep the try if it looked better than the (fading) aim's worth."""
        p = self.profile
        late = self._seen[len(self._seen) // 2 :]  # the robot answers a try with a lag
        worth = sum(late) / len(late)
        self._seen = []
        if self._confirming:  # the aim again: a fresh measure of what it is worth
            self._worth, self._confirming = worth, False
        elif worth >= self._worth:
            self._aim, self._worth = self._try, worth
            self._confirming = True  # "that worked": do it again before trying anything new
            return
        elif math.isfinite(self._worth):
            self._worth -= p.forget * (self._worth - worth)
        # a pleased participant keeps what works; a displeased one searches wider
        pleased = max(-1.0, min(1.0, self._worth / 3.0))
        kick = p.step * (1.0 - pleased) * self._rng.standard_normal(2)
        self._try = (self._aim[0] + float(kick[0]), self._aim[1] + float(kick[1]))

    def __iter__(self) -> Iterator[dict[str, Any]]:
        from empathy_rules.emotion._records import feature_record  # noqa: PLC0415

        p, rng = self.profile, self._rng
        rho = p.persistence
        kick = math.sqrt(1.0 - rho * rho) * p.jitter
        dev_p = dev_m = 0.0
        facing = bool(rng.random() < p.facing)
        while True:
            draws = rng.random(2)
            z = rng.standard_normal(3)
            if draws[0] >= rho:
                facing = bool(draws[1] < p.facing)
            dev_p = rho * dev_p + kick * float(z[0])
            dev_m = rho * dev_m + kick * float(z[1])
            pitch = math.exp(self._try[0] + dev_p)
            motion = math.exp(self._try[1] + dev_m)
            yield feature_record(facing, pitch, motion, 180.0 + 20.0 * float(z[2]), self._audio)
