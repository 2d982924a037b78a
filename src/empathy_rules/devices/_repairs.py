"""Counters of repairs, each declared together with the warning that says it.

A counter of a stats record (:class:`~empathy_rules.devices.StreamStats`,
:class:`~empathy_rules.devices.AudioStats`) is declared with :func:`counted` — its modality
and its warning — or with :func:`not_said` and the reason it needs none, so a new counter
cannot lack a warning unnoticed (a test enumerates the counters).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import field, fields
from typing import Any

__all__ = ["Message", "counted", "not_said", "said"]

Message = str | Callable[[Any, int], str]
"""A warning: text said after the count, or a function of (record, count) giving the line."""

WARNING = "warning"


def counted(modality: str, message: Message) -> Any:
    """A counter (default 0) of one kind of repair, said as ``message`` when it is not 0."""
    return field(default=0, metadata={WARNING: (modality, message)})


def not_said(reason: str) -> Any:
    """A counter (default 0) with no warning of its own; ``reason`` says why."""
    return field(default=0, metadata={WARNING: None, "reason": reason})


def said(record: Any) -> Iterator[tuple[str, str]]:
    """``(modality, warning)`` for every counter of a dataclass record that is not 0."""
    for item in fields(record):
        declared = item.metadata.get(WARNING)
        count = getattr(record, item.name)
        if declared is None or not count:
            continue
        modality, message = declared
        yield modality, f"{count} {message}" if isinstance(message, str) else message(record, count)
