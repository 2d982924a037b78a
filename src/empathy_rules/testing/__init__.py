"""Test helpers for users of empathy_rules: strategies, simulators and assertions.

Hypothesis strategies (``rule_sets``) need the ``test`` extra; everything is imported on
first use, so the simulators work with numpy alone.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["assert_valid", "rule_sets", "write_rule_set"]

_WHERE = {
    "assert_valid": "_strategies",
    "rule_sets": "_strategies",
    "write_rule_set": "_strategies",
}


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'empathy_rules.testing' has no attribute {name!r}")
    return getattr(importlib.import_module(f"empathy_rules.testing.{module}"), name)


def __dir__() -> list[str]:
    return sorted(__all__)
