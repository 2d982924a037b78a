"""Paper 001's study rehearsed with participants who learn (``emotion-participants`` kind).

Each simulated participant is dealt round-robin to a feedback condition, meets the desired
behaviours in a seeded random order, and plays ``trials_per_behaviour`` one-player trials of
each, learning from what its condition shows (:class:`~empathy_rules.emotion.LearningParticipant`)
and starting each new behaviour from its natural behaviour. Same seed, same scores.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

from empathy_rules.emotion import LearningParticipant, OnePlayerRules, play_one_player
from empathy_rules.errors import InputError
from empathy_rules.experiments._common import Trial, natural_key

if TYPE_CHECKING:
    from empathy_rules.emotion import LearnerProfile
    from empathy_rules.knowledge import CompiledRuleSet as KnowledgeBase

__all__ = ["LearningDesign", "learning_study"]


@dataclass(frozen=True)
class LearningDesign:
    """What a learning rehearsal runs: profile, conditions, behaviours, trials and timing."""

    learner: LearnerProfile
    conditions: tuple[str, ...]
    behaviours: tuple[str, ...]
    participants: int
    trials_per_behaviour: int
    rules: OnePlayerRules
    seed: int


def _audio(kb: KnowledgeBase) -> Any:
    profiles = kb.section("device-profiles")
    if not profiles:
        return None
    return profiles.get("default", next(iter(profiles.values()))).microphone


def design(
    kb: KnowledgeBase,
    *,
    learner: str,
    participants: int,
    trials_per_behaviour: int,
    seconds: float | None,
    conditions: Sequence[str] | None,
    behaviours: Sequence[str] | None,
    game: str,
    seed: int,
) -> LearningDesign:
    """Resolve and check the names of a learning rehearsal against the rule set."""
    learners = kb.section("emotion-learners")
    if learner not in learners:
        raise InputError(
            f"unknown learner `{learner}` (the rule set has {', '.join(learners) or 'none'})"
        )
    profile: LearnerProfile = learners[learner]
    chosen = tuple(conditions) if conditions else tuple(profile.conditions)
    for condition in chosen:
        profile.shows(condition)  # an unknown condition is an InputError naming the known
    rules = kb.section("emotion-games").get(game)
    if not isinstance(rules, OnePlayerRules):
        raise InputError(f"`{game}` is not a one-player game of the rule set")
    if seconds is not None:
        rules = replace(rules, seconds=float(seconds))
    known = kb.section("emotion-behaviours")
    names = tuple(behaviours) if behaviours is not None else tuple(sorted(known, key=natural_key))
    for name in names:
        if name not in known:
            raise InputError(f"unknown behaviour `{name}` (the rule set has {', '.join(known)})")
    return LearningDesign(profile, chosen, names, participants, trials_per_behaviour, rules, seed)


def learning_study(
    kb: KnowledgeBase,
    plan: LearningDesign,
    *,
    progress: Callable[[int, int], None] | None = None,
) -> list[Trial]:
    """Run ``plan`` and return one :class:`Trial` per trial played."""

    known = kb.section("emotion-behaviours")
    model = kb.section("emotion-models")[plan.rules.model]
    trees = kb.section("decision-trees")
    audio = _audio(kb)
    order_rng = random.Random(plan.seed)
    total = plan.participants * len(plan.behaviours) * plan.trials_per_behaviour
    out: list[Trial] = []
    for i in range(plan.participants):
        who = f"P{i + 1:02d}"
        condition = plan.conditions[i % len(plan.conditions)]
        person = LearningParticipant(
            plan.learner, condition, seed=plan.seed * 1_000_003 + i, rate=model.rate, audio=audio
        )
        order = list(plan.behaviours)
        order_rng.shuffle(order)
        for name in order:
            spec = model.with_tree(trees[known[name].tree])
            person.start()
            for k in range(1, plan.trials_per_behaviour + 1):
                trial = play_one_player(spec, plan.rules, person, observer=person.observe)
                out.append(Trial(who, condition, name, k, float(trial.score)))
                if progress is not None:
                    progress(len(out), total)
    return out
