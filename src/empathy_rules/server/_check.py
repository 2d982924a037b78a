"""A fast yes/no check for the subset of JSON Schema the body schemas use.

``jsonschema`` takes ~150 µs for one small body, more than the engine's turn; this compiles a
schema once into nested closures that answer in a few µs. Only when a body fails is
``jsonschema`` asked for the precise message. A schema using a keyword outside the subset is
refused at compile time, and a test checks that both agree on thousands of mutated bodies.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any

__all__ = ["KEYWORDS", "compile_check"]

Check = Callable[[Any], bool]

KEYWORDS = frozenset({
    "$schema", "$id", "title", "description", "default", "type", "enum", "minimum", "maximum",
    "exclusiveMinimum", "minLength", "maxLength", "maxItems", "maxProperties", "required",
    "properties", "additionalProperties", "items", "propertyNames", "pattern",
})  # fmt: skip
"""The keywords :func:`compile_check` understands."""

_TYPES: dict[str, Check] = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    "boolean": lambda v: isinstance(v, bool),
    "null": lambda v: v is None,
    "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
    "integer": lambda v: (
        (isinstance(v, int) and not isinstance(v, bool))
        or (isinstance(v, float) and math.isfinite(v) and v.is_integer())
    ),
}


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _type_check(wanted: str | list[str]) -> Check:
    checks = [_TYPES[t] for t in ([wanted] if isinstance(wanted, str) else wanted)]
    return lambda v: any(c(v) for c in checks)


def _enum_check(options: list[Any]) -> Check:
    # JSON equality: 1 == 1.0 but True is not 1
    return lambda v: any((type(v) is type(o) and v == o) or (_number(v) and _number(o) and v == o)
                         for o in options)  # fmt: skip


def _bounds(schema: dict[str, Any]) -> list[Check]:
    checks: list[Check] = []
    if "minimum" in schema:
        low = schema["minimum"]
        checks.append(lambda v: not _number(v) or v >= low)
    if "maximum" in schema:
        high = schema["maximum"]
        checks.append(lambda v: not _number(v) or v <= high)
    if "exclusiveMinimum" in schema:
        above = schema["exclusiveMinimum"]
        checks.append(lambda v: not _number(v) or v > above)
    if "minLength" in schema:
        shortest = schema["minLength"]
        checks.append(lambda v: not isinstance(v, str) or len(v) >= shortest)
    if "maxLength" in schema:
        longest = schema["maxLength"]
        checks.append(lambda v: not isinstance(v, str) or len(v) <= longest)
    if "pattern" in schema:
        pattern = re.compile(schema["pattern"])
        checks.append(lambda v: not isinstance(v, str) or pattern.search(v) is not None)
    if "maxItems" in schema:
        most = schema["maxItems"]
        checks.append(lambda v: not isinstance(v, list) or len(v) <= most)
    if "maxProperties" in schema:
        most_keys = schema["maxProperties"]
        checks.append(lambda v: not isinstance(v, dict) or len(v) <= most_keys)
    return checks


def _object_check(schema: dict[str, Any]) -> Check | None:
    keys = ("required", "properties", "additionalProperties", "propertyNames")
    if not any(k in schema for k in keys):
        return None
    required = tuple(schema.get("required", ()))
    properties = {k: compile_check(s) for k, s in schema.get("properties", {}).items()}
    extra = schema.get("additionalProperties", True)
    extra_check = None if isinstance(extra, bool) else compile_check(extra)
    names = compile_check(schema["propertyNames"]) if "propertyNames" in schema else None

    def check(v: Any) -> bool:
        if not isinstance(v, dict):
            return True
        if any(k not in v for k in required):
            return False
        for key, value in v.items():
            if names is not None and not names(key):
                return False
            known = properties.get(key)
            if known is not None:
                if not known(value):
                    return False
            elif extra is False or (extra_check is not None and not extra_check(value)):
                return False
        return True

    return check


def compile_check(schema: dict[str, Any] | bool) -> Check:
    """A function telling whether a value matches ``schema`` (the subset in :data:`KEYWORDS`)."""
    if isinstance(schema, bool):
        return lambda v: schema
    unknown = set(schema) - KEYWORDS
    if unknown:
        raise ValueError(f"compile_check does not understand {sorted(unknown)}")
    checks: list[Check] = []
    if "type" in schema:
        checks.append(_type_check(schema["type"]))
    if "enum" in schema:
        checks.append(_enum_check(list(schema["enum"])))
    checks += _bounds(schema)
    found = _object_check(schema)
    if found is not None:
        checks.append(found)
    if "items" in schema:
        item = compile_check(schema["items"])
        checks.append(lambda v: not isinstance(v, list) or all(item(x) for x in v))
    return lambda v: all(c(v) for c in checks)
