"""Test helpers for users of empathy_rules: strategies, simulators and assertions.

Hypothesis strategies (``rule_sets``) need the ``test`` extra; everything is imported on
first use, so the simulators work with numpy alone.
"""

from __future__ import annotations

from empathy_rules._lazy import lazy_exports

__all__ = [
    "BEDS",
    "CLICKS",
    "FEATURE_KEYS",
    "GROOVES",
    "TAKE_KITS",
    "DrumPattern",
    "ScriptedParticipant",
    "SimulatedTouch",
    "SimulatedTouchStream",
    "StochasticParticipant",
    "TurnInput",
    "assert_valid",
    "drum_kit",
    "drum_patterns",
    "drum_take",
    "metronome",
    "positions",
    "rule_sets",
    "simulate_touch_stream",
    "tick_clock",
    "touch_events",
    "turns",
    "utterances",
    "write_rule_set",
]

_WHERE: dict[str, str | tuple[str, str]] = {
    "assert_valid": "_strategies",
    "rule_sets": "_strategies",
    "write_rule_set": "_strategies",
    "TurnInput": "_dialogue",
    "positions": "_dialogue",
    "touch_events": "_dialogue",
    "turns": "_dialogue",
    "utterances": "_dialogue",
    "FEATURE_KEYS": ("empathy_rules.emotion", "FEATURE_KEYS"),
    "ScriptedParticipant": ("empathy_rules.emotion", "ScriptedParticipant"),
    "StochasticParticipant": ("empathy_rules.emotion", "StochasticParticipant"),
    "SimulatedTouch": "_touch_sim",
    "SimulatedTouchStream": "_touch_sim",
    "simulate_touch_stream": "_touch_sim",
    "tick_clock": ("empathy_rules.dialogue", "tick_clock"),
    "drum_kit": "_signals",
    "DrumPattern": "_signals",
    "drum_patterns": "_signals",
    "drum_take": "_takes",
    "GROOVES": "_takes",
    "TAKE_KITS": "_takes",
    "metronome": "_takes",
    "BEDS": "_takes",
    "CLICKS": "_takes",
}


__getattr__, __dir__ = lazy_exports(__name__, _WHERE, __all__)
