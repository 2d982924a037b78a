"""The live channel's kept messages as the stores hold them (a leaf: every store imports it)."""

from __future__ import annotations

__all__ = ["KEPT", "OutboxChange"]

KEPT = 1024
"""Live-channel messages a store keeps per session until acknowledged (for resume)."""
OutboxChange = tuple[str, int, "str | None"]
"""``(session, seq, JSON text)`` keeps a message; ``(session, seq, None)`` forgets up to seq."""
