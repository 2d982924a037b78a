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
    TugOfWarRules,
    TugOfWarStep,
    TugOfWarTrial,
    Winner,
    play_one_player,
    play_tug_of_war,
)
from empathy_rules.emotion._kinds import KINDS
from empathy_rules.emotion._model import (
    AbsorbedCycle,
    EmotionModel,
    EmotionModelSpec,
    Expression,
    LevelRow,
    StateComponent,
    WhileAbsorbed,
)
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
    "KINDS",
    "AbsorbedCycle",
    "AtTimeout",
    "Band",
    "BatchExpression",
    "Behaviour",
    "Branch",
    "Categories",
    "DecisionTree",
    "EmotionBatch",
    "EmotionModel",
    "EmotionModelSpec",
    "Ending",
    "Expression",
    "FeatureDomain",
    "Leaf",
    "LevelRow",
    "OnePlayerRules",
    "OnePlayerStep",
    "OnePlayerTrial",
    "ParticipantProfile",
    "Pull",
    "Split",
    "StateComponent",
    "TugOfWarRules",
    "TugOfWarStep",
    "TugOfWarTrial",
    "WhileAbsorbed",
    "Winner",
    "play_one_player",
    "play_tug_of_war",
]
