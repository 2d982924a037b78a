"""The server's kind: ``session-script`` (sessions as data; paper 000 §4.1 as a file)."""

from __future__ import annotations

from empathy_rules.knowledge import Kind
from empathy_rules.server._script import SECTION, compile_session_scripts, link_session_scripts

__all__ = ["KINDS"]

KINDS: tuple[Kind, ...] = (
    Kind(
        "session-script",
        frozenset({1}),
        "session-script.schema.json",
        compile_session_scripts,
        link=link_session_scripts,
        phase=2,
        description="sessions as data: questions in order, pauses, policy, robot profile",
        sections=(SECTION,),
        needs=("conditional-questions", "policies", "device-profile"),
    ),
)
