"""The bundled schemas are valid draft 2020-12 (a load trusts them and skips this check)."""

from __future__ import annotations

import json

import pytest
from jsonschema import Draft202012Validator

from empathy_rules.knowledge.resources import bundled

SCHEMAS = sorted(p.name for p in bundled("schemas").iterdir() if p.name.endswith(".json"))


@pytest.mark.parametrize("name", SCHEMAS)
def test_bundled_schema_is_valid_draft_2020_12(name: str) -> None:
    schema = json.loads(bundled(f"schemas/{name}").read_text(encoding="utf-8"))
    Draft202012Validator.check_schema(schema)  # raises SchemaError if not


def test_there_are_bundled_schemas() -> None:
    assert "conditional-questions.schema.json" in SCHEMAS
