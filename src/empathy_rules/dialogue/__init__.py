"""The conversation engine of paper 000: conditional questions, MATCH, MEANING(a), PRIORITY.

``Conversation(kb).ask(question)`` is Step 1; ``respond(turn, utterance, touches)`` runs
Steps 2-5 and returns a :class:`Response` with the reply text, the answer and touch
attributes and a :class:`Trace` of every decision.
"""

from empathy_rules.dialogue._conversation import Conversation, Response, Turn
from empathy_rules.dialogue._kinds import KINDS
from empathy_rules.dialogue._log import SCHEMA as LOG_SCHEMA
from empathy_rules.dialogue._log import InteractionLog
from empathy_rules.dialogue._match import match_answer
from empathy_rules.dialogue._policies import Policy, TouchSelection
from empathy_rules.dialogue._rule_tests import (
    Coverage,
    DialogueTest,
    TestOutcome,
    coverage,
    run_rule_tests,
    tick_clock,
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
    "InteractionLog",
    "Policy",
    "Response",
    "TestOutcome",
    "Touch",
    "TouchPositions",
    "TouchReading",
    "TouchSelection",
    "Trace",
    "Turn",
    "coverage",
    "match_answer",
    "run_rule_tests",
    "tick_clock",
]
