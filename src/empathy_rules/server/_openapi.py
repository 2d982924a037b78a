"""The OpenAPI 3.1 description of the HTTP API, built from the body schemas.

``openapi.json`` beside this module is its output (a test keeps the two in step); the server
serves it at ``GET /v1/openapi.json``. Regenerate with
``python -m empathy_rules.server._openapi > src/empathy_rules/server/openapi.json``.
"""

from __future__ import annotations

import json
import sys
from typing import Any

from empathy_rules.server._bodies import BODIES, schema
from empathy_rules.server._errors import CATALOGUE

__all__ = ["API_VERSION", "build", "render"]

API_VERSION = "1.0.0"
"""The wire API's version (the ``/v1`` prefix is its major number)."""

_ERROR = {
    "type": "object",
    "required": ["error"],
    "properties": {
        "error": {
            "type": "object",
            "required": ["code", "message"],
            "properties": {
                "code": {"enum": sorted(CATALOGUE)},
                "message": {"type": "string"},
            },
        }
    },
}

_OPEN = {"type": "object", "additionalProperties": True}


def _body(name: str) -> dict[str, Any]:
    return {
        "required": name not in ("ask", "close"),
        "content": {"application/json": {"schema": {"$ref": f"#/components/schemas/{name}"}}},
    }


def _op(summary: str, ok: str, body: str | None = None, status: str = "200") -> dict[str, Any]:
    operation: dict[str, Any] = {
        "summary": summary,
        "responses": {
            status: {"description": ok, "content": {"application/json": {"schema": _OPEN}}},
            "4XX": {"$ref": "#/components/responses/error"},
        },
    }
    if body is not None:
        operation["requestBody"] = _body(body)
    return operation


def _paths() -> dict[str, Any]:
    sid = [{"name": "session", "in": "path", "required": True, "schema": {"type": "string"}}]
    log = _op("the session's log (JSON Lines, the format `empathy-rules metrics` reads)", "log")
    log["responses"]["200"]["content"] = {"application/x-ndjson": {"schema": {"type": "string"}}}
    metrics = _op("Prometheus text (operator token)", "metrics")
    metrics["responses"]["200"]["content"] = {"text/plain": {"schema": {"type": "string"}}}
    plan = _op("plan a study (operator): YAML in, its trials in running order out", "trials")
    plan["requestBody"] = {
        "required": True,
        "content": {"application/yaml": {"schema": {"type": "string"}}},
    }
    export = _op("every session's logs and scores as a zip (operator)", "the zip")
    export["responses"]["200"]["content"] = {
        "application/zip": {"schema": {"type": "string", "contentMediaType": "application/zip"}}
    }
    return {
        "/healthz": {"get": {**_op("the store answers", "ok"), "security": []}},
        "/metrics": {"get": metrics},
        "/v1/openapi.json": {"get": {**_op("this document", "OpenAPI"), "security": []}},
        "/v1/profile": {
            "get": _op("the device profile: touch sensors, rates, features", "profile")
        },
        "/v1/sessions": {
            "post": _op("create a session", "created", "create-session", "201"),
            "get": _op("the sessions this token may see", "sessions"),
        },
        "/v1/sessions/{session}": {"parameters": sid, "get": _op("one session", "summary")},
        "/v1/sessions/{session}/ask": {
            "parameters": sid,
            "post": _op("Step 1: ask a question (none: the script's next)", "turn", "ask"),
        },
        "/v1/sessions/{session}/answer": {
            "parameters": sid,
            "post": _op("Steps 2-5: the reply; idempotent by turn", "reply", "answer"),
        },
        "/v1/sessions/{session}/wizard": {
            "parameters": sid,
            "post": _op("Wizard of Oz (operator): reply to observed attributes", "reply", "wizard"),
        },
        "/v1/sessions/{session}/emotion": {
            "parameters": sid,
            "post": _op("one emotion-model step", "expression", "emotion-step"),
        },
        "/v1/sessions/{session}/close": {
            "parameters": sid,
            "post": _op("close the session", "closed", "close"),
        },
        "/v1/sessions/{session}/log": {"parameters": sid, "get": log},
        "/v1/studies/plan": {"post": plan},
        "/v1/export": {"get": export},
    }


def build() -> dict[str, Any]:
    """The OpenAPI document."""
    schemas = {}
    for name in BODIES:
        body = dict(schema(name))
        body.pop("$schema", None)
        body.pop("$id", None)
        schemas[name] = body
    schemas["error"] = _ERROR
    return {
        "openapi": "3.1.0",
        "info": {
            "title": "empathy_rules robot server",
            "version": API_VERSION,
            "description": "See docs/server.md. Every /v1 request and /metrics needs "
            "`Authorization: Bearer TOKEN` (from `empathy-rules robots add`).",
        },
        "servers": [{"url": "http://127.0.0.1:8765"}],
        "security": [{"bearer": []}],
        "paths": _paths(),
        "components": {
            "schemas": schemas,
            "responses": {
                "error": {
                    "description": "a code and a sentence",
                    "content": {
                        "application/json": {"schema": {"$ref": "#/components/schemas/error"}}
                    },
                }
            },
            "securitySchemes": {"bearer": {"type": "http", "scheme": "bearer"}},
        },
    }


def render() -> str:
    """The document as committed: sorted keys, two-space indent."""
    return json.dumps(build(), indent=2, sort_keys=True, ensure_ascii=False) + "\n"


if __name__ == "__main__":
    sys.stdout.write(render())
