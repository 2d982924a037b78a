"""Validating request bodies at the edge: one JSON Schema per body (``_schemas/``).

:func:`parse_json` turns bytes into a JSON object (NaN, Infinity, huge numbers and deep
nesting refused); :func:`validate` checks it against its schema and names the first problem
as ``invalid-field`` or ``unknown-field``.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Callable, Mapping
from importlib import resources
from typing import Any

import jsonschema

from empathy_rules.server._check import compile_check
from empathy_rules.server._errors import WireError

__all__ = ["BODIES", "fast_check", "parse_json", "schema", "validate", "validator"]

BODIES = ("create-session", "ask", "answer", "wizard", "emotion-step", "close")
"""The request bodies that have a schema in ``_schemas/``."""

MAX_DEPTH = 32
_best_match: Any = jsonschema.exceptions.best_match


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not JSON")


def _finite_float(text: str) -> float:
    value = float(text)
    if value in (float("inf"), float("-inf")):
        raise ValueError(f"{text[:20]} is too large a number")
    return value


def parse_json(data: bytes | str) -> dict[str, Any]:
    """A JSON object from a body; ``malformed-json`` / ``body-not-object`` otherwise."""
    if not data or not data.strip():
        return {}
    try:
        value = json.loads(data, parse_constant=_no_constant, parse_float=_finite_float)
    except (ValueError, RecursionError, UnicodeDecodeError) as exc:
        reason = str(exc).split(":")[0] if not isinstance(exc, RecursionError) else "too deep"
        raise WireError("malformed-json", f"the body is not valid JSON ({reason})") from None
    if not isinstance(value, dict):
        raise WireError(
            "body-not-object", f"the body must be a JSON object, not {_json_type(value)}"
        )
    if _depth(value) > MAX_DEPTH:
        raise WireError("malformed-json", f"the body nests deeper than {MAX_DEPTH} levels")
    return value


def _depth(value: Any, level: int = 0) -> int:
    if level > MAX_DEPTH:
        return level
    if isinstance(value, dict):
        return max((_depth(v, level + 1) for v in value.values()), default=level + 1)
    if isinstance(value, list):
        return max((_depth(v, level + 1) for v in value), default=level + 1)
    return level


@functools.cache
def schema(name: str) -> dict[str, Any]:
    """The JSON Schema of one body."""
    text = resources.files("empathy_rules.server").joinpath(f"_schemas/{name}.schema.json")
    loaded: dict[str, Any] = json.loads(text.read_text(encoding="utf-8"))
    return loaded


@functools.cache
def fast_check(name: str) -> Callable[[Any], bool]:
    """The schema of ``name`` compiled to a fast yes/no check (jsonschema words the errors)."""
    return compile_check(schema(name))


@functools.cache
def validator(name: str) -> Any:
    """jsonschema's validator of ``name``, used only to word a failing body's error."""
    return jsonschema.Draft202012Validator(schema(name))


def validate(name: str, body: Any) -> dict[str, Any]:
    """``body`` if it matches the schema of ``name``; else a :class:`WireError`."""
    if not isinstance(body, Mapping):
        raise WireError(
            "body-not-object", f"the body must be a JSON object, not {_json_type(body)}"
        )
    if fast_check(name)(body):
        return dict(body)
    error = _best_match(validator(name).iter_errors(body))
    if error is None:
        return dict(body)
    where = "/".join(str(p) for p in error.absolute_path)
    if error.validator == "additionalProperties":
        extra = sorted(
            set(error.instance) - set(error.schema.get("properties", {}))
            if isinstance(error.instance, Mapping)
            else set()
        )
        known = ", ".join(sorted(error.schema.get("properties", {}))) or "none"
        field = f"{where}/{extra[0]}" if where and extra else (extra[0] if extra else where)
        raise WireError("unknown-field", f"unknown field `{field}` (known: {known})")
    return _invalid(where, error)


def _invalid(where: str, error: Any) -> dict[str, Any]:
    kind = error.validator
    wanted = error.validator_value
    if kind == "required":
        missing = [k for k in wanted if k not in error.instance]
        name = f"{where}/{missing[0]}" if where else missing[0]
        raise WireError("invalid-field", f"field `{name}` is required")
    got = _json_type(error.instance)
    what = f"field `{where}`" if where else "the body"
    if kind == "type":
        types = " or ".join(wanted) if isinstance(wanted, list) else wanted
        raise WireError("invalid-field", f"{what} must be {types}, not {got}")
    if kind == "enum":
        options = ", ".join(json.dumps(v) for v in wanted)
        raise WireError("invalid-field", f"{what} must be one of {options}")
    sentence = {
        "minimum": f"must be at least {wanted}",
        "maximum": f"must be at most {wanted}",
        "exclusiveMinimum": f"must be more than {wanted}",
        "minLength": "must not be empty" if wanted == 1 else f"needs at least {wanted} characters",
        "maxLength": f"must be at most {wanted} characters",
        "maxItems": f"may hold at most {wanted} items",
        "maxProperties": f"may hold at most {wanted} entries",
        "pattern": "is not a lower-case name with underscores",
    }.get(kind, "is not valid here")
    if kind in {"pattern", "propertyNames"}:
        raise WireError("invalid-field", f"{what}: `{_short(str(error.instance))}` {sentence}")
    raise WireError("invalid-field", f"{what} {sentence}")


def _short(text: str, limit: int = 60) -> str:
    text = "".join(c if c.isprintable() else "?" for c in text)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _json_type(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    return "an object"
