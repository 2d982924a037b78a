"""The compiled yes/no schema check gives jsonschema's verdict, and refuses what it lacks."""

from __future__ import annotations

import functools
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from jsonschema import Draft202012Validator

from empathy_rules.knowledge import Kind, KindRegistry, compile_rule_set
from empathy_rules.knowledge._fastcheck import compile_check
from empathy_rules.knowledge._kinds import KINDS
from empathy_rules.knowledge._yaml import parse_yaml
from empathy_rules.knowledge.resources import bundled

ROOT = Path(__file__).parents[1]
SCHEMAS = sorted(p.name for p in bundled("schemas").iterdir() if p.name.endswith(".json"))


@functools.cache
def _schema(name: str) -> Any:
    return json.loads(bundled(f"schemas/{name}").read_text(encoding="utf-8"))


@functools.cache
def _both(name: str) -> tuple[Any, Any]:
    """The compiled check and jsonschema's validator of a bundled schema."""
    return compile_check(_schema(name)), Draft202012Validator(_schema(name))


def _documents() -> dict[str, list[Any]]:
    """Every YAML document of the repository's rule sets and examples, by kind."""
    found: dict[str, list[Any]] = {}
    for folder in (ROOT / "rules", ROOT / "src", ROOT / "tests" / "data"):
        for path in sorted(folder.rglob("*.yaml")):
            raw, _ = parse_yaml(path.read_text(encoding="utf-8"), str(path))
            if raw is not None and isinstance(raw.data.get("kind"), str):
                found.setdefault(raw.data["kind"], []).append(raw.data)
    return found


DOCUMENTS = _documents()


def _real(name: str) -> list[Any]:
    return DOCUMENTS.get(name.removesuffix(".schema.json"), [])


def _strings(schema: Any) -> list[str]:
    """Every string the schema names (keys, enum values, constants): plausible mutations."""
    found: set[str] = set()
    stack = [schema]
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            found.update(k for k in node if not k.startswith("$"))
            stack.extend(node.values())
        elif isinstance(node, list):
            stack.extend(node)
        elif isinstance(node, str) and len(node) < 40:
            found.add(node)
    return sorted(found)


_leaves = (
    st.none()
    | st.booleans()
    | st.sampled_from([0, 1, -1, 2, 0.5, 1.0, 100, 10**9, -0.0, 3.25])
    | st.integers(-5, 200)
    | st.floats(-10, 1000, allow_nan=False)
    | st.sampled_from(["", "x", "A", "YES", "NOTHING", "AFFIRMATIVE", "en", "a b", "A-B", "Q/1"])
)


def _json(names: list[str]) -> st.SearchStrategy[Any]:
    keys = st.sampled_from(names) | st.text(max_size=5)
    leaves = _leaves | st.sampled_from(names)
    return st.recursive(
        leaves,
        lambda inner: st.lists(inner, max_size=3) | st.dictionaries(keys, inner, max_size=3),
        max_leaves=6,
    )


def _nodes(value: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    found = [path]
    if isinstance(value, dict):
        for key, item in value.items():
            found += _nodes(item, (*path, key))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            found += _nodes(item, (*path, index))
    return found


def _get(value: Any, path: tuple[Any, ...]) -> Any:
    for part in path:
        value = value[part]
    return value


def _mutate(data: st.DataObject, doc: Any, names: list[str]) -> Any:
    """One change at one node: delete, replace (with a value from elsewhere in the document
    or a new one), duplicate an item, add a key, or edit a string."""
    nodes = _nodes(doc)
    path = data.draw(st.sampled_from(nodes))
    node = _get(doc, path)
    how = data.draw(st.sampled_from(["delete", "replace", "borrow", "duplicate", "add", "edit"]))
    if how == "add" and isinstance(node, dict):
        node[data.draw(st.sampled_from(names) | st.text(max_size=4))] = data.draw(_json(names))
        return doc
    if how == "duplicate" and isinstance(node, list) and node:
        node.append(json.loads(json.dumps(data.draw(st.sampled_from(node)))))
        return doc
    if not path:
        return doc
    parent, last = _get(doc, path[:-1]), path[-1]
    if how == "delete":
        del parent[last]
    elif how == "borrow":
        parent[last] = json.loads(json.dumps(_get(doc, data.draw(st.sampled_from(nodes)))))
    elif how == "edit" and isinstance(node, str):
        parent[last] = data.draw(st.sampled_from([node + "x", node.lower(), "", node + " ", "9"]))
    else:
        parent[last] = data.draw(_json(names))
    return doc


@pytest.mark.parametrize("name", SCHEMAS)
def test_every_bundled_schema_compiles(name: str) -> None:
    assert compile_check(_schema(name)) is not None


@pytest.mark.parametrize("name", SCHEMAS)
def test_every_real_document_is_accepted_as_jsonschema_accepts_it(name: str) -> None:
    check, reference = compile_check(_schema(name)), Draft202012Validator(_schema(name))
    assert check is not None
    assert _real(name), f"no document of {name} to test on"
    for doc in _real(name):
        assert check(doc) == reference.is_valid(doc)


@pytest.mark.parametrize("name", SCHEMAS)
@settings(
    max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.data())
def test_mutated_documents_get_jsonschemas_verdict(name: str, data: st.DataObject) -> None:
    schema = _schema(name)
    check, reference = _both(name)
    assert check is not None
    doc = json.loads(json.dumps(data.draw(st.sampled_from(_real(name)))))
    names = _strings(schema)
    for _ in range(data.draw(st.integers(1, 3))):
        doc = _mutate(data, doc, names)
    assert check(doc) == reference.is_valid(doc), json.dumps(doc)[:2000]


KEYWORD_SCHEMAS: list[Any] = [
    {"type": "integer", "minimum": 1, "exclusiveMaximum": 5},
    {"type": ["number", "null"], "maximum": 2.5, "exclusiveMinimum": 0},
    {"enum": [1, "a", None, [1, 2], {"k": True}]},
    {"const": False},
    {"const": 1},
    {"type": "array", "items": {"type": "string", "minLength": 1}, "uniqueItems": True},
    {"type": "array", "minItems": 1, "maxItems": 2, "uniqueItems": True},
    {"type": "string", "pattern": "^[A-Z][A-Z-]*$", "maxLength": 4},
    {
        "type": "object",
        "properties": {"a": {"type": "integer"}, "b": {"type": "string"}},
        "patternProperties": {"^x": {"type": "boolean"}},
        "additionalProperties": False,
        "required": ["a"],
        "minProperties": 1,
        "maxProperties": 3,
    },
    {"type": "object", "propertyNames": {"pattern": "^[a-z]+$"}, "additionalProperties": {}},
    {"oneOf": [{"type": "integer"}, {"type": "number", "minimum": 0}, {"type": "string"}]},
    {"anyOf": [{"type": "string"}, {"type": "array", "items": {"$ref": "#"}}]},
    {"allOf": [{"type": "object"}, {"not": {"required": ["x"]}}]},
    {"if": {"properties": {"k": {"const": "a"}}}, "then": {"required": ["a"]}, "else": {}},
    {"$defs": {"n": {"type": "integer"}}, "properties": {"n": {"$ref": "#/$defs/n"}}},
    True,
    False,
]


@pytest.mark.parametrize("index", range(len(KEYWORD_SCHEMAS)))
@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(value=_json(["a", "b", "k", "n", "x", "xa", "A", "AB-C"]))
def test_each_keyword_gives_jsonschemas_verdict(index: int, value: Any) -> None:
    schema = KEYWORD_SCHEMAS[index]
    check = compile_check(schema)
    assert check is not None
    assert check(value) == Draft202012Validator(schema).is_valid(value)


EDGES: list[tuple[int, Any]] = [
    (0, 1.0),  # an integral float is an integer
    (0, 4.0),
    (0, True),  # a bool is not
    (1, False),
    (2, True),  # True is not 1
    (2, 1.0),
    (2, [1.0, 2]),
    (3, 0),
    (4, True),
    (4, 1.0),
    (5, ["a", "a"]),
    (6, [1, True]),
    (6, [1, 1.0]),
    (6, [[1], [1.0]]),
    (6, [{"a": 1}, {"a": 1.0}]),
    (8, {"a": 1, "x": True}),  # a pattern property is not an additional one
    (8, {"a": 1, "x": 1}),
    (8, {"a": 1, "y": True}),
    (8, {"a": 1, "b": "s", "xa": False, "xb": True}),
    (9, {"ok": 1, "Bad": 2}),
    (9, {"ok": 1}),
    (13, {"k": "a"}),
    (13, {"k": "a", "a": 0}),
    (13, {"k": "b"}),
    (14, {"n": 2.0}),
    (14, {"n": "2"}),
]


@pytest.mark.parametrize(("index", "value"), EDGES)
def test_edge_values_get_jsonschemas_verdict(index: int, value: Any) -> None:
    schema = KEYWORD_SCHEMAS[index]
    check = compile_check(schema)
    assert check is not None
    assert check(value) == Draft202012Validator(schema).is_valid(value)


@pytest.mark.parametrize(
    "schema",
    [
        {"type": "array", "prefixItems": [{"type": "string"}]},
        {"type": "number", "multipleOf": 2},
        {"properties": {"a": {"contains": {"type": "string"}}}},
        {"$ref": "other.schema.json#/$defs/x"},
        {"items": {"$id": "https://example.org/x", "type": "string"}},
        {"type": "object", "dependentRequired": {"a": ["b"]}},
        {"unevaluatedProperties": False},
        {"type": "colour"},
    ],
)
def test_a_keyword_it_does_not_implement_is_refused(schema: Any) -> None:
    assert compile_check(schema) is None


def test_a_researchers_schema_it_refuses_still_validates(tmp_path: Path) -> None:
    """A kind whose schema uses ``multipleOf`` is checked by jsonschema, diagnostics and all."""

    def compile_note(doc: Any, ctx: Any) -> None:
        return None

    schema = {
        "type": "object",
        "properties": {"kind": {}, "version": {}, "beats": {"type": "integer", "multipleOf": 4}},
        "additionalProperties": False,
    }
    kinds = KindRegistry([*KINDS, Kind("beat", frozenset({1}), schema, compile_note)])
    (tmp_path / "ruleset.yaml").write_text("kind: rule-set\nversion: 1\n")
    (tmp_path / "beat.yaml").write_text("kind: beat\nversion: 1\nbeats: 6\n")
    _, diagnostics = compile_rule_set(tmp_path, kinds)
    errors = [d for d in diagnostics if d.is_error]
    assert [d.code for d in errors] == ["E104"]
    assert "beat.yaml:3:8" in errors[0].format() and "multiple of 4" in errors[0].message
    (tmp_path / "beat.yaml").write_text("kind: beat\nversion: 1\nbeats: 8\n")
    _, diagnostics = compile_rule_set(tmp_path, kinds)
    assert not [d for d in diagnostics if d.is_error]


def test_a_valid_first_load_imports_neither_jsonschema_nor_numpy(tmp_path: Path) -> None:
    """Every check runs (an empty cache), yet the schemas are checked without jsonschema and
    the emotion kinds compile to plain data without numpy."""
    code = (
        "import sys, empathy_rules as er; er.load_default();"
        " print(sorted(m for m in ('jsonschema', 'numpy') if m in sys.modules))"
    )
    env = {"EMPATHY_RULES_CACHE": str(tmp_path / "cache"), "PATH": ""}
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
    )
    assert done.stdout.strip() == "[]"
