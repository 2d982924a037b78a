"""The emotion engine of paper 001: state vector, decision trees, expression and the games.

::

    robot = EmotionModel(kb.emotion.models["default"])
    expr = robot.step(features)      # Expression(level, face, motion, steps, score, ...)
"""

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
