"""The dialogue engine's kinds: response policies and rule tests."""

from __future__ import annotations

from empathy_rules.dialogue._policies import SECTION as POLICIES
from empathy_rules.dialogue._policies import compile_policies
from empathy_rules.dialogue._rule_tests import SECTION as TESTS
from empathy_rules.dialogue._rule_tests import compile_dialogue_tests, link_dialogue_tests
from empathy_rules.knowledge import Kind

__all__ = ["KINDS"]

KINDS: tuple[Kind, ...] = (
    Kind(
        "policies",
        frozenset({1}),
        "policies.schema.json",
        compile_policies,
        description="response policies: combined (robot A), tbc (robot B), dbc",
        sections=(POLICIES,),
    ),
    Kind(
        "dialogue-tests",
        frozenset({1}),
        "dialogue-tests.schema.json",
        compile_dialogue_tests,
        link=link_dialogue_tests,
        description="rule tests: a turn and the reply it must give",
        sections=(TESTS,),
        needs=("conditional-questions", "policies", "device-profile"),
    ),
)
