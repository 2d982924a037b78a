"""The conversation engine of paper 000: conditional questions, MATCH, MEANING(a), PRIORITY.

``Conversation(kb).ask(question)`` is Step 1; ``respond(turn, utterance, touches)`` runs
Steps 2-5 and returns a :class:`Response` with the reply text, the answer and touch
attributes and a :class:`Trace` of every decision.
"""

import warnings
from typing import Any

from empathy_rules.dialogue._clocks import tick_clock
from empathy_rules.dialogue._conversation import Conversation, Response, Turn
from empathy_rules.dialogue._kinds import KINDS
from empathy_rules.dialogue._log import LOG_SCHEMA, InteractionLogWriter
from empathy_rules.dialogue._match import match_answer
from empathy_rules.dialogue._policies import Policy, TouchSelection
from empathy_rules.dialogue._rule_tests import (
    Coverage,
    DialogueTest,
    TestOutcome,
    TestRun,
    run_tests,
)
from empathy_rules.dialogue._touch import Touch, TouchPositions, TouchReading
from empathy_rules.dialogue._trace import CellChoice, Trace

__all__ = [
    "KINDS",
    "LOG_SCHEMA",
    "CellChoice",
    "Conversation",
    "Coverage",
    "DialogueTest",
    "InteractionLogWriter",
    "Policy",
    "Response",
    "TestOutcome",
    "TestRun",
    "Touch",
    "TouchPositions",
    "TouchReading",
    "TouchSelection",
    "Trace",
    "Turn",
    "match_answer",
    "run_tests",
    "tick_clock",
]


def __getattr__(name: str) -> Any:
    if name == "InteractionLog":  # the writer's name before 0.x; the reader keeps the name
        warnings.warn(
            "empathy_rules.dialogue.InteractionLog is now InteractionLogWriter",
            DeprecationWarning,
            stacklevel=2,
        )
        return InteractionLogWriter
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
