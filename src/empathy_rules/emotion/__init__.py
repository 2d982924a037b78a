"""The emotion engine of paper 001: state vector, decision trees, expression and the games.

::

    robot = EmotionModel(kb.emotion.models["default"])
    expr = robot.step(features)      # Expression(level, face, motion, steps, score, ...)

Names are imported on first use: compiling emotion knowledge (``KINDS``) does not load
numpy; the running model and the batch do.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from empathy_rules._lazy import lazy_exports

if TYPE_CHECKING:
    from empathy_rules.emotion._batch import BatchExpression, EmotionBatch
    from empathy_rules.emotion._games import (
        AtTimeout,
        Behaviour,
        Ending,
        OnePlayerRules,
        OnePlayerStep,
        OnePlayerTrial,
        ParticipantProfile,
        Pull,
        SharedAbsorbed,
        TugOfWarRobot,
        TugOfWarRules,
        TugOfWarStep,
        TugOfWarTrial,
        Winner,
        play_one_player,
        play_tug_of_war,
    )
    from empathy_rules.emotion._kinds import KINDS
    from empathy_rules.emotion._learners import (
        Channel,
        ChannelNoise,
        LearnerProfile,
        LearningParticipant,
        Prior,
    )
    from empathy_rules.emotion._live import LiveEmotion, StepClock, drive_live
    from empathy_rules.emotion._model import (
        AbsorbedCycle,
        EmotionModel,
        EmotionModelSpec,
        Expression,
        FallShape,
        LevelRow,
        StateComponent,
        WhileAbsorbed,
    )
    from empathy_rules.emotion._participants import (
        FEATURE_KEYS,
        ScriptedParticipant,
        StochasticParticipant,
    )
    from empathy_rules.emotion._plot import plot_trial
    from empathy_rules.emotion._records import PitchBands, feature_record
    from empathy_rules.emotion._trees import (
        Band,
        Branch,
        Categories,
        DecisionTree,
        FeatureDomain,
        Leaf,
        Split,
    )

__all__ = [
    "FEATURE_KEYS",
    "KINDS",
    "AbsorbedCycle",
    "AtTimeout",
    "Band",
    "BatchExpression",
    "Behaviour",
    "Branch",
    "Categories",
    "Channel",
    "ChannelNoise",
    "DecisionTree",
    "EmotionBatch",
    "EmotionModel",
    "EmotionModelSpec",
    "Ending",
    "Expression",
    "FallShape",
    "FeatureDomain",
    "Leaf",
    "LearnerProfile",
    "LearningParticipant",
    "LevelRow",
    "LiveEmotion",
    "OnePlayerRules",
    "OnePlayerStep",
    "OnePlayerTrial",
    "ParticipantProfile",
    "PitchBands",
    "Prior",
    "Pull",
    "ScriptedParticipant",
    "SharedAbsorbed",
    "Split",
    "StateComponent",
    "StepClock",
    "StochasticParticipant",
    "TugOfWarRobot",
    "TugOfWarRules",
    "TugOfWarStep",
    "TugOfWarTrial",
    "WhileAbsorbed",
    "Winner",
    "drive_live",
    "feature_record",
    "play_one_player",
    "play_tug_of_war",
    "plot_trial",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "AbsorbedCycle": "_model",
        "AtTimeout": "_games",
        "Band": "_trees",
        "BatchExpression": "_batch",
        "Behaviour": "_games",
        "Branch": "_trees",
        "Categories": "_trees",
        "Channel": "_learners",
        "ChannelNoise": "_learners",
        "DecisionTree": "_trees",
        "EmotionBatch": "_batch",
        "EmotionModel": "_model",
        "EmotionModelSpec": "_model",
        "Ending": "_games",
        "Expression": "_model",
        "FEATURE_KEYS": "_participants",
        "FallShape": "_model",
        "FeatureDomain": "_trees",
        "KINDS": "_kinds",
        "Leaf": "_trees",
        "LearnerProfile": "_learners",
        "LearningParticipant": "_learners",
        "LevelRow": "_model",
        "LiveEmotion": "_live",
        "OnePlayerRules": "_games",
        "OnePlayerStep": "_games",
        "OnePlayerTrial": "_games",
        "ParticipantProfile": "_games",
        "PitchBands": "_records",
        "Prior": "_learners",
        "Pull": "_games",
        "ScriptedParticipant": "_participants",
        "SharedAbsorbed": "_games",
        "Split": "_trees",
        "StateComponent": "_model",
        "StepClock": "_live",
        "StochasticParticipant": "_participants",
        "TugOfWarRobot": "_games",
        "TugOfWarRules": "_games",
        "TugOfWarStep": "_games",
        "TugOfWarTrial": "_games",
        "WhileAbsorbed": "_model",
        "Winner": "_games",
        "drive_live": "_live",
        "feature_record": "_records",
        "play_one_player": "_games",
        "play_tug_of_war": "_games",
        "plot_trial": "_plot",
    },
    __all__,
)
