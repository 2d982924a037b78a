"""JSON Schema validation of knowledge documents, with errors placed at file:line:col."""

from __future__ import annotations

import functools
import json
import re
from collections.abc import Iterator
from typing import Any

from jsonschema import Draft202012Validator, validators
from jsonschema.exceptions import ValidationError, best_match

from empathy_rules.diagnostics import Diagnostic, Severity
from empathy_rules.knowledge._context import did_you_mean
from empathy_rules.knowledge._document import Document, Path
from empathy_rules.knowledge._fastcheck import schema_text

__all__ = ["load_schema", "schema_diagnostics", "schema_problems"]


_ONE_OF = Draft202012Validator.VALIDATORS["oneOf"]


def _one_of(validator: Any, one_of: Any, instance: Any, schema: Any) -> Iterator[ValidationError]:
    """``oneOf`` without an exception per rejected branch when the value is valid.

    jsonschema's own ``oneOf`` builds a ValidationError for every branch a valid value does
    not take (~22 per question of a rule set). Branches whose ``type`` the value does not have
    are skipped without descending; when exactly one branch is left valid, nothing is built.
    Otherwise jsonschema's ``oneOf`` runs, so every error reported is exactly its own.
    """
    valid = 0
    for branch in one_of:
        kind = branch.get("type") if isinstance(branch, dict) else None
        if kind is not None:
            kinds = [kind] if isinstance(kind, str) else kind
            if not any(validator.is_type(instance, k) for k in kinds):
                continue
        if validator.evolve(schema=branch).is_valid(instance):
            valid += 1
            if valid > 1:
                break
    if valid != 1:
        yield from _ONE_OF(validator, one_of, instance, schema)


_Validator = validators.extend(Draft202012Validator, {"oneOf": _one_of})  # type: ignore[no-untyped-call]
"""Draft 2020-12 with the quieter ``oneOf`` (the same verdicts and the same errors)."""


@functools.cache
def _validator(text: str, trusted: bool = False) -> Any:
    """The compiled validator for a schema's JSON text, built once per text.

    A schema someone passes in is checked against draft 2020-12 first; the bundled schemas
    are package data checked by the test suite (``tests/test_knowledge_schemas.py``), so a
    load does not spend a third of its time validating them against the metaschema again.
    """
    schema = json.loads(text)
    if not trusted:
        Draft202012Validator.check_schema(schema)
    return _Validator(schema)


def load_schema(schema: Any) -> Any:
    """The validator for a kind's schema: a bundled file name, a path or file, or a mapping."""
    return _validator(schema_text(schema), trusted=isinstance(schema, str))


def _describe(path: Path) -> str:
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text or "document"


def _leaves(error: ValidationError) -> Iterator[ValidationError]:
    """The most specific errors of a oneOf/anyOf, or the error itself.

    Branches rejected only because the value has another type are dropped; when one branch
    is left, its own errors are the real problems (``is_a: 3`` inside an object, not
    "not of type null").
    """
    if not error.context:
        yield error
        return
    branches: dict[int, list[ValidationError]] = {}
    for sub in error.context:
        branches.setdefault(int(sub.relative_schema_path[0]), []).append(sub)
    plausible = {
        index: subs
        for index, subs in branches.items()
        if not any(s.validator == "type" and not s.relative_path for s in subs)
    }
    if len(plausible) == 1:
        for sub in next(iter(plausible.values())):
            yield from _leaves(sub)
        return
    if not plausible:
        types = sorted({str(s.validator_value) for s in error.context if s.validator == "type"})
        error.message = f"{error.instance!r} is not of type " + " or ".join(types)
        yield error
        return
    deepest = best_match(error.context)  # type: ignore[no-untyped-call]
    yield from _leaves(deepest) if deepest is not None else iter([error])


def schema_diagnostics(document: Document, schema: Any) -> list[Diagnostic]:
    """Every schema violation of ``document`` against ``schema``, located and explained."""
    return [d for _, d in schema_problems(document, schema)]


def schema_problems(document: Document, schema: Any) -> list[tuple[Path, Diagnostic]]:
    """Every schema violation with the data path it lies at, one per mistake: a missing
    required key that an unknown key nearly spells (``speach`` for ``speech``) is the same
    mistake, so only the unknown key (with its "did you mean") is reported."""
    validator = load_schema(schema)
    found: list[tuple[Path, Diagnostic]] = []
    seen: set[tuple[int, int, str]] = set()
    misspelt: set[tuple[Path, str]] = set()
    required: list[tuple[Path, str, Diagnostic]] = []
    for top in validator.iter_errors(document.data):
        for error in _leaves(top):
            path: Path = tuple(error.absolute_path)
            diagnostic = _diagnostic(document, error)
            key = (diagnostic.location.line, diagnostic.location.column, diagnostic.message)
            if key in seen:
                continue
            seen.add(key)
            if error.validator == "required":
                required.append((path, _missing(error), diagnostic))
                continue
            misspelt.update((path, name) for name in _near_misses(error))
            found.append((path, diagnostic))
    found += [(path, d) for path, name, d in required if (path, name) not in misspelt]
    return found


def _missing(error: ValidationError) -> str:
    """The key a ``required`` error says is missing."""
    missing = [k for k in error.validator_value if k not in error.instance]
    return str(missing[0]) if missing else ""


def _near_misses(error: ValidationError) -> list[str]:
    """The allowed keys an ``additionalProperties`` error's unknown keys nearly spell."""
    if error.validator != "additionalProperties" or not isinstance(error.instance, dict):
        return []
    schema: Any = error.schema
    allowed = set(schema.get("properties", {}))
    near: list[str] = []
    for extra in (k for k in error.instance if k not in allowed):
        hint = did_you_mean(extra, allowed)
        near += [k for k in allowed if hint is not None and f"`{k}`" in hint]
    return near


def _diagnostic(document: Document, error: ValidationError) -> Diagnostic:
    path: Path = tuple(error.absolute_path)
    where = _describe(path)
    location = document.loc(*path)
    message = f"{where}: {error.message}"
    hint: str | None = None
    if error.validator == "additionalProperties" and isinstance(error.instance, dict):
        schema: Any = error.schema
        allowed = set(schema.get("properties", {}))
        extra = [k for k in error.instance if k not in allowed]
        patterns = schema.get("patternProperties", {})
        if patterns:
            extra = [k for k in extra if not any(_matches(p, k) for p in patterns)]
        if extra:
            location = document.key_loc(*path, extra[0])
            message = f"{where}: unknown key `{extra[0]}`"
            hint = did_you_mean(extra[0], allowed)
            if hint is None and allowed:
                hint = "allowed keys: " + ", ".join(f"`{k}`" for k in sorted(allowed))
    elif error.validator == "required" and isinstance(error.instance, dict):
        location = document.key_loc(*path) if path else document.loc()
    elif error.validator == "enum":
        options = [str(v) for v in error.validator_value]
        hint = did_you_mean(str(error.instance), options) or (
            "one of: " + ", ".join(f"`{o}`" for o in options)
        )
    if "propertyNames" in error.absolute_schema_path and isinstance(error.instance, str):
        location = document.key_loc(*path, error.instance)
        message = f"{where}: `{error.instance}` is not a valid name here ({error.message})"
    source = document.line_text(location.line)
    return Diagnostic(location, Severity.ERROR, "E104", message, hint, source)


def _matches(pattern: str, key: str) -> bool:
    return re.search(pattern, key) is not None
