"""The emotion engine's kinds: decision trees, emotion models and games (paper 001)."""

from __future__ import annotations

from empathy_rules.emotion._compile import (
    BEHAVIOURS,
    FEATURES,
    GAMES,
    LEARNERS,
    MODELS,
    TREES,
    compile_decision_trees,
    compile_emotion_games,
    compile_emotion_models,
    compile_emotion_participants,
    link_decision_trees,
    link_emotion_games,
    link_emotion_models,
)
from empathy_rules.knowledge import Kind

__all__ = ["KINDS"]

KINDS: tuple[Kind, ...] = (
    Kind(
        "decision-trees",
        frozenset({1}),
        "decision-trees.schema.json",
        compile_decision_trees,
        link=link_decision_trees,
        phase=2,
        description="decision trees over input features emitting f_friend and f_foe",
        sections=(TREES,),
        needs=("device-profile", "emotion-model"),
    ),
    Kind(
        "emotion-model",
        frozenset({1}),
        "emotion-model.schema.json",
        compile_emotion_models,
        link=link_emotion_models,
        phase=2,
        description="emotion models: w, rate, Figure 1 levels, dwell, absorbed cycle",
        sections=(MODELS, FEATURES),
        needs=("decision-trees",),
    ),
    Kind(
        "emotion-game",
        frozenset({1}),
        "emotion-game.schema.json",
        compile_emotion_games,
        link=link_emotion_games,
        phase=2,
        description="one-player and Tug of War games and desired behaviours",
        sections=(GAMES, BEHAVIOURS),
        needs=("emotion-model", "decision-trees"),
    ),
    Kind(
        "emotion-participants",
        frozenset({1}),
        "emotion-participants.schema.json",
        compile_emotion_participants,
        description="simulated participants who learn what the robot likes",
        sections=(LEARNERS,),
    ),
)
