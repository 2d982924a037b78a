"""The live channel's kept messages as the stores hold them (a leaf: every store imports it)."""

from __future__ import annotations

from collections.abc import Awaitable, Callable, Mapping
from typing import Any

__all__ = ["KEPT", "OutboxChange", "Staged"]

KEPT = 1024
"""Live-channel messages a store keeps per session until acknowledged (for resume)."""
OutboxChange = tuple[str, int, "str | None"]
"""``(session, seq, JSON text)`` keeps a message; ``(session, seq, None)`` forgets up to seq."""


Made = list[tuple[int, str]]
"""``(seq, JSON text)`` of the messages a step made."""


class Staged:
    """Live messages kept in the store *with* a step's commit (so a message is in the store
    before it is sent): ``make(reply)`` gives ``(seq, JSON text)`` pairs from the step's reply
    just before the commit (awaited: a spoken message's audio is made then); the service sets
    ``committed`` once that commit holds."""

    def __init__(self, make: Callable[[Mapping[str, Any]], Awaitable[Made]]) -> None:
        self.make = make
        self.messages: list[tuple[int, str]] = []
        self.committed = False

    async def build(self, reply: Mapping[str, Any]) -> list[tuple[int, str]]:
        """The messages of this attempt's reply (an earlier attempt's are forgotten)."""
        self.messages, self.committed = await self.make(reply), False
        return self.messages
