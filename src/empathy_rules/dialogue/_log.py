"""Interaction logs: JSON Lines, one record per interaction element, durable appends.

Each record is written with one ``write`` of a complete line, then flushed and fsync'ed, so a
crash mid-session leaves every completed record readable (at worst a torn last line, which the
experiments reader reports).
"""

from __future__ import annotations

import json
import os
import threading
from pathlib import Path
from types import TracebackType
from typing import Any

__all__ = ["SCHEMA", "InteractionLog"]

SCHEMA = "empathy-rules/interaction-log/1"


class InteractionLog:
    """Append interaction records to a JSON Lines file (or any text stream with ``write``)."""

    def __init__(self, target: str | os.PathLike[str], *, durable: bool = True) -> None:
        self.path = Path(target)
        self.durable = durable
        self._lock = threading.Lock()
        self._handle = self.path.open("a", encoding="utf-8")

    def write(self, record: dict[str, Any]) -> None:
        """Append one record as one line."""
        line = json.dumps({"schema": SCHEMA, **record}, ensure_ascii=False, allow_nan=False)
        with self._lock:
            self._handle.write(line + "\n")
            self._handle.flush()
            if self.durable:
                os.fsync(self._handle.fileno())

    def close(self) -> None:
        """Close the file."""
        with self._lock:
            self._handle.close()

    def __enter__(self) -> InteractionLog:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()
