"""A yes/no JSON Schema check, compiled to closures, for the subset of draft 2020-12 we use.

Validating a knowledge file with jsonschema builds a ``ValidationError`` for every branch of
a ``oneOf`` a value does not take, and importing jsonschema alone costs more than reading
the files. :func:`compile_check` turns a schema into one function that answers only "valid
or not", building nothing. A document it accepts is valid; one it rejects goes to jsonschema
(``_schema.schema_problems``), so every diagnostic is exactly jsonschema's. It refuses (returns
None for) a schema with any keyword it does not implement, a ``$ref`` outside the document or
an ``$id`` below the top, so such a schema is checked by jsonschema alone. The verdicts equal
jsonschema's on every bundled schema (``tests/test_knowledge_fastcheck.py``, a property test
over valid and mutated documents); a mapping with a key that is not a string is rejected here
and left to jsonschema.
"""

from __future__ import annotations

import functools
import itertools
import json
import numbers
import operator
import re
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from empathy_rules.knowledge.resources import bundled

__all__ = ["Check", "compile_check", "compiled_check", "schema_text"]

Check = Callable[[Any], bool]
"""True when the value is valid against the schema it was compiled from."""

_ANNOTATIONS = frozenset(
    {"$schema", "$comment", "$defs", "title", "description", "default", "examples"}
    | {"deprecated", "readOnly", "writeOnly", "format"}  # format: not asserted by default
)
_OBJECT = frozenset(
    {"properties", "patternProperties", "additionalProperties", "required", "propertyNames"}
    | {"minProperties", "maxProperties"}
)
_ARRAY = frozenset({"items", "minItems", "maxItems", "uniqueItems"})
_STRING = frozenset({"minLength", "maxLength", "pattern"})
_NUMBER = frozenset({"minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"})
_LOGIC = frozenset({"allOf", "anyOf", "oneOf", "not", "if", "then", "else", "$ref"})
_KNOWN = _ANNOTATIONS | _OBJECT | _ARRAY | _STRING | _NUMBER | _LOGIC | {"type", "enum", "const"}


class _Unsupported(Exception):
    """The schema uses something this checker does not implement."""


def compile_check(schema: Any) -> Check | None:
    """The check for ``schema`` (a draft 2020-12 schema as parsed JSON), or None when it
    uses a keyword or reference this checker does not implement."""
    try:
        check = _Compiler(schema).compile(schema, top=True)
    except (_Unsupported, re.error, TypeError, ValueError, KeyError, IndexError, RecursionError):
        return None

    def guarded(value: Any) -> bool:
        try:
            return check(value)
        except (TypeError, ValueError, RecursionError):  # e.g. a bound that is not a number
            return False  # jsonschema decides

    return guarded


@functools.cache
def compiled_check(text: str) -> Check | None:
    """:func:`compile_check` of a schema's JSON text, compiled once per text."""
    return compile_check(json.loads(text))


@functools.cache
def _bundled_text(name: str) -> str:
    return bundled(f"schemas/{name}").read_text(encoding="utf-8")


def schema_text(schema: Any) -> str:
    """A kind's schema as JSON text: a bundled file name, a path or file, or a mapping."""
    if isinstance(schema, str):
        return _bundled_text(schema)
    if isinstance(schema, Mapping):
        return json.dumps(schema, sort_keys=True)
    return str(schema.read_text(encoding="utf-8"))


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Number) and not isinstance(value, bool)


def _is_integer(value: Any) -> bool:
    if isinstance(value, bool):
        return False
    return isinstance(value, int) or (isinstance(value, float) and value.is_integer())


_TYPES: dict[str, Check] = {
    "null": lambda v: v is None,
    "boolean": lambda v: isinstance(v, bool),
    "integer": _is_integer,
    "number": _is_number,
    "string": lambda v: isinstance(v, str),
    "array": lambda v: isinstance(v, list),
    "object": lambda v: isinstance(v, dict),
}


def _unbool(value: Any, true: object = object(), false: object = object()) -> Any:
    if value is True:
        return true
    if value is False:
        return false
    return value


def _equal(one: Any, two: Any) -> bool:
    """jsonschema's equality: ``True`` is not ``1``, containers compared item by item."""
    if one is two:
        return True
    if isinstance(one, str) or isinstance(two, str):
        return bool(one == two)
    if isinstance(one, Sequence) and isinstance(two, Sequence):
        return len(one) == len(two) and all(_equal(a, b) for a, b in zip(one, two, strict=True))
    if isinstance(one, Mapping) and isinstance(two, Mapping):
        return len(one) == len(two) and all(k in two and _equal(v, two[k]) for k, v in one.items())
    return bool(_unbool(one) == _unbool(two))


def _unique(items: list[Any]) -> bool:
    """jsonschema's ``uniq``: sorted neighbours when the items sort, else every pair."""
    try:
        ordered = sorted(_unbool(i) for i in items)
        pairs = zip(ordered, itertools.islice(ordered, 1, None), strict=False)
        return not any(_equal(a, b) for a, b in pairs)
    except (NotImplementedError, TypeError):
        seen: list[Any] = []
        for each in items:
            item = _unbool(each)
            if any(_equal(s, item) for s in seen):
                return False
            seen.append(item)
        return True


def _yes(value: Any) -> bool:
    return True


def _no(value: Any) -> bool:
    return False


def _all(checks: list[Check]) -> Check:
    if not checks:
        return _yes
    if len(checks) == 1:
        return checks[0]
    frozen = tuple(checks)
    return lambda v: all(check(v) for check in frozen)


class _Compiler:
    """Compiles one schema document; ``$ref``s to the same pointer share one check."""

    def __init__(self, root: Any) -> None:
        self._root = root
        self._refs: dict[str, list[Check]] = {}

    def compile(self, schema: Any, *, top: bool = False) -> Check:
        if schema is True:
            return _yes
        if schema is False:
            return _no
        if not isinstance(schema, dict):
            raise _Unsupported(f"a schema is an object or a boolean, not {schema!r}")
        unknown = schema.keys() - _KNOWN - ({"$id"} if top else set())
        if unknown:
            raise _Unsupported(f"keywords {sorted(unknown)}")
        checks = [*self._shared(schema), *self._logic(schema)]
        if schema.keys() & _OBJECT:
            checks.append(self._object(schema))
        if schema.keys() & _ARRAY:
            checks.append(self._array(schema))
        if schema.keys() & _STRING:
            checks.append(_string(schema))
        if schema.keys() & _NUMBER:
            checks.append(_number(schema))
        return _all(checks)

    def _shared(self, schema: dict[str, Any]) -> list[Check]:
        checks: list[Check] = []
        if "type" in schema:
            names = [schema["type"]] if isinstance(schema["type"], str) else schema["type"]
            tests = tuple(_TYPES[name] for name in names)
            checks.append(tests[0] if len(tests) == 1 else lambda v: any(t(v) for t in tests))
        if "enum" in schema:
            options = tuple(schema["enum"])
            checks.append(lambda v: any(_equal(o, v) for o in options))
        if "const" in schema:
            const = schema["const"]
            checks.append(lambda v: _equal(v, const))
        return checks

    def _logic(self, schema: dict[str, Any]) -> list[Check]:
        checks: list[Check] = []
        if "$ref" in schema:
            checks.append(self._ref(schema["$ref"]))
        if "allOf" in schema:
            checks.append(_all([self.compile(s) for s in schema["allOf"]]))
        if "anyOf" in schema:
            any_of = tuple(self.compile(s) for s in schema["anyOf"])
            checks.append(lambda v: any(c(v) for c in any_of))
        if "oneOf" in schema:
            one_of = tuple(self.compile(s) for s in schema["oneOf"])
            checks.append(lambda v: sum(1 for c in one_of if c(v)) == 1)
        if "not" in schema:
            negated = self.compile(schema["not"])
            checks.append(lambda v: not negated(v))
        if "if" in schema:
            condition = self.compile(schema["if"])
            then = self.compile(schema.get("then", True))
            otherwise = self.compile(schema.get("else", True))
            checks.append(lambda v: then(v) if condition(v) else otherwise(v))
        return checks

    def _ref(self, ref: str) -> Check:
        """A reference inside this document (``#`` or ``#/json/pointer``), bound late so a
        recursive schema compiles."""
        cell = self._refs.get(ref)
        if cell is None:
            if not isinstance(ref, str) or not (ref == "#" or ref.startswith("#/")):
                raise _Unsupported(f"$ref {ref!r}")
            cell = self._refs[ref] = []
            target: Any = self._root
            for escaped in ref[2:].split("/") if ref != "#" else []:
                part = escaped.replace("~1", "/").replace("~0", "~")
                target = target[int(part)] if isinstance(target, list) else target[part]
            cell.append(self.compile(target))
        if cell:
            return cell[0]

        def late(value: Any) -> bool:  # a reference to a schema still being compiled
            return cell[0](value)

        return late

    def _object(self, schema: dict[str, Any]) -> Check:
        properties = {k: self.compile(s) for k, s in schema.get("properties", {}).items()}
        patterns = [
            (re.compile(p), self.compile(s)) for p, s in schema.get("patternProperties", {}).items()
        ]
        additional = schema.get("additionalProperties", True)
        extra = None if additional is True else self.compile(additional)
        names = self.compile(schema["propertyNames"]) if "propertyNames" in schema else None
        required = tuple(schema.get("required", ()))
        low = schema.get("minProperties", 0)
        high = schema.get("maxProperties")

        def check(value: Any) -> bool:
            if not isinstance(value, dict):
                return True
            if not low <= len(value) or (high is not None and len(value) > high):
                return False
            for key in required:
                if key not in value:
                    return False
            for key, item in value.items():
                if type(key) is not str or (names is not None and not names(key)):
                    return False
                test = properties.get(key)
                matched = False
                for pattern, pattern_test in patterns:
                    if pattern.search(key):
                        matched = True
                        if not pattern_test(item):
                            return False
                if test is not None:
                    if not test(item):
                        return False
                elif not matched and extra is not None and not extra(item):
                    return False
            return True

        return check

    def _array(self, schema: dict[str, Any]) -> Check:
        items = self.compile(schema["items"]) if "items" in schema else None
        low = schema.get("minItems", 0)
        high = schema.get("maxItems")
        unique = schema.get("uniqueItems", False)

        def check(value: Any) -> bool:
            if not isinstance(value, list):
                return True
            if len(value) < low or (high is not None and len(value) > high):
                return False
            if items is not None and not all(items(item) for item in value):
                return False
            return not unique or _unique(value)

        return check


def _string(schema: dict[str, Any]) -> Check:
    low = schema.get("minLength", 0)
    high = schema.get("maxLength")
    pattern = re.compile(schema["pattern"]) if "pattern" in schema else None

    def check(value: Any) -> bool:
        if not isinstance(value, str):
            return True
        if len(value) < low or (high is not None and len(value) > high):
            return False
        return pattern is None or pattern.search(value) is not None

    return check


def _number(schema: dict[str, Any]) -> Check:
    tests: dict[str, Callable[[Any, Any], Any]] = {
        "minimum": operator.ge,
        "maximum": operator.le,
        "exclusiveMinimum": operator.gt,
        "exclusiveMaximum": operator.lt,
    }
    kept = tuple((schema[k], test) for k, test in tests.items() if k in schema)

    def check(value: Any) -> bool:
        if not _is_number(value):
            return True
        return all(test(value, bound) for bound, test in kept)

    return check
