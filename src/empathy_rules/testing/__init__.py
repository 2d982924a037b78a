"""Test helpers for users of empathy_rules: strategies, simulators and assertions.

Hypothesis strategies (``rule_sets``) need the ``test`` extra; everything is imported on
first use, so the simulators work with numpy alone.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = [
    "FEATURE_KEYS",
    "ScriptedParticipant",
    "SimulatedTouch",
    "SimulatedTouchStream",
    "StochasticParticipant",
    "TurnInput",
    "assert_valid",
    "positions",
    "rule_sets",
    "simulate_touch_stream",
    "touch_events",
    "turns",
    "utterances",
    "write_rule_set",
]

_WHERE = {
    "assert_valid": "_strategies",
    "rule_sets": "_strategies",
    "write_rule_set": "_strategies",
    "TurnInput": "_dialogue",
    "positions": "_dialogue",
    "touch_events": "_dialogue",
    "turns": "_dialogue",
    "utterances": "_dialogue",
    "FEATURE_KEYS": "_participants",
    "ScriptedParticipant": "_participants",
    "StochasticParticipant": "_participants",
    "SimulatedTouch": "_touch_sim",
    "SimulatedTouchStream": "_touch_sim",
    "simulate_touch_stream": "_touch_sim",
}


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'empathy_rules.testing' has no attribute {name!r}")
    return getattr(importlib.import_module(f"empathy_rules.testing.{module}"), name)


def __dir__() -> list[str]:
    return sorted(__all__)
