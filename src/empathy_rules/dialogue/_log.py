"""Interaction logs: JSON Lines, one record per interaction element, durable appends.

Each record is written with one ``write`` of a complete line, then flushed and fsync'ed, so a
crash mid-session leaves every completed record readable (at worst a torn last line, which the
experiments reader reports).
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import threading
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from empathy_rules._untrusted import unicode_text
from empathy_rules.errors import InputError

__all__ = ["LOG_SCHEMA", "InteractionLogWriter"]

LOG_SCHEMA = "empathy-rules/interaction-log/1"
"""The ``schema`` of every record; ``experiments.read_interaction_logs`` reads this one."""


class InteractionLogWriter:
    """Append interaction records to a JSON Lines file (or any text stream with ``write``).

    ``target`` is a path (``str`` or ``os.PathLike``), opened for appending, or an open text
    stream (``sys.stdout``, ``io.StringIO``, a file opened in text mode). A path that cannot be
    opened, a binary stream or anything else is an :class:`InputError` here, at construction.
    ``close()`` closes a file the log opened; a stream it was given is flushed and left open.
    With ``durable`` every record is fsync'ed — a stream that has no file descriptor behind it
    (``StringIO``) or cannot be synced (a pipe, a terminal) is only flushed.
    """

    def __init__(self, target: str | os.PathLike[str] | IO[str], *, durable: bool = True) -> None:
        self.durable = durable
        self._lock = threading.Lock()
        self._owned: bool
        self.path: Path | None
        if isinstance(target, (str, os.PathLike)):
            if isinstance(target, str) and not target.strip():
                raise InputError("the interaction log needs a file name, not an empty one")
            try:
                self.path = Path(target)
                self._handle: IO[str] = self.path.open("a", encoding="utf-8")
            except OSError as exc:
                reason = exc.strerror or type(exc).__name__
                raise InputError(f"cannot open the interaction log {target}: {reason}") from None
            except TypeError:  # a PathLike whose __fspath__ gives bytes
                raise InputError(
                    f"an interaction log path is text, not {type(target).__name__}"
                ) from None
            self._owned = True
        elif callable(getattr(target, "write", None)):
            if isinstance(target, (io.RawIOBase, io.BufferedIOBase)) or "b" in str(
                getattr(target, "mode", "")
            ):
                raise InputError("the interaction log needs a text stream, not a binary one")
            self.path = None
            self._handle = target
            self._owned = False
        else:
            raise InputError(
                "an interaction log is a path or a text stream with write(), "
                f"not {type(target).__name__}"
            )

    def write(self, record: dict[str, Any]) -> None:
        """Append one record as one line."""
        line = json.dumps({"schema": LOG_SCHEMA, **record}, ensure_ascii=False, allow_nan=False)
        unicode_text(line, "an interaction-log record")  # InputError, not a torn write
        with self._lock:
            try:
                self._handle.write(line + "\n")
                self._handle.flush()
                if self.durable:
                    self._sync()
            except OSError as exc:  # a full disk (/dev/full), a closed pipe
                reason = exc.strerror or type(exc).__name__
                raise InputError(f"cannot write the interaction log: {reason}") from None

    def _sync(self) -> None:
        if self._owned:
            os.fsync(self._handle.fileno())
            return
        try:
            descriptor = self._handle.fileno()
        except (AttributeError, OSError, ValueError):  # io.UnsupportedOperation is an OSError
            return
        with contextlib.suppress(OSError):  # a pipe or a terminal cannot be synced
            os.fsync(descriptor)

    def close(self) -> None:
        """Close the file the log opened; a stream it was given is flushed, not closed."""
        with self._lock, contextlib.suppress(OSError):  # a write already reported the failure
            if self._owned:
                self._handle.close()
            elif not getattr(self._handle, "closed", False):
                self._handle.flush()

    def __enter__(self) -> InteractionLogWriter:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()
