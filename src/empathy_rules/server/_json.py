"""JSON on the server's hot paths: orjson when installed (the ``server`` extra), else the stdlib.

orjson decodes a ``touch-samples`` message about 7× faster than ``json`` and encodes a session
state about 10× faster (``benchmarks/server.py`` measures the whole path). Both refuse NaN and
Infinity on input. Where orjson fails on a text (numbers that overflow a double, lone
surrogates, nesting over its limit), the caller falls back to the stdlib, which accepts or
words the problem as before. One difference remains: orjson reads an integer beyond 64 bits
as a float, so such a number in an integer field is refused for its type rather than its
range (both ``invalid-field``).

On output orjson writes a NaN as ``null`` where the stdlib refused it; every number the
engines get was checked finite at the edge, so none reaches a message or a state.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

__all__ = ["FAST", "dumps", "fast_loads", "loads", "strict_fast_dumps"]

_stdlib_dumps = json.JSONEncoder(ensure_ascii=False, allow_nan=False, separators=(",", ":")).encode

_orjson: Any
try:
    import orjson as _orjson
except ModuleNotFoundError:  # pragma: no cover - the server extra brings it
    _orjson = None

FAST = _orjson is not None
"""True when orjson is installed."""


def _orjson_dumps(value: Any) -> str:
    assert _orjson is not None
    try:
        text: str = _orjson.dumps(value).decode("utf-8")
    except TypeError:  # a type orjson does not know (an int over 64 bits): the stdlib's words
        return _stdlib_dumps(value)
    return text


def strict_fast_dumps(value: Any) -> str:
    """orjson's text of ``value``; ``TypeError`` for what orjson cannot write (the caller goes
    the stdlib's way). Only with :data:`FAST`."""
    assert _orjson is not None
    text: str = _orjson.dumps(value).decode("utf-8")
    return text


def _stdlib_loads(text: str | bytes) -> Any:
    raise ValueError("no fast decoder")


dumps: Callable[[Any], str] = _orjson_dumps if FAST else _stdlib_dumps
"""Compact JSON text of ``value``."""

fast_loads: Callable[[str | bytes], Any] = _orjson.loads if _orjson is not None else _stdlib_loads
"""Decode with orjson; raises ``ValueError`` where the caller must ask the stdlib."""


def loads(text: str | bytes) -> Any:
    """Decode JSON the server wrote itself (stored states and records)."""
    try:
        return fast_loads(text)
    except ValueError:
        return json.loads(text)
