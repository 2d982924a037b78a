"""docs/server.md and openapi.json stay in step with the server."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("starlette")

from starlette.routing import Route

from empathy_rules.server import CATALOGUE
from empathy_rules.server import _http as http
from empathy_rules.server._app import routes
from empathy_rules.server._openapi import render

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "server.md").read_text(encoding="utf-8")


def test_every_wire_error_code_is_documented_with_its_status() -> None:
    for code, (status, _meaning) in CATALOGUE.items():
        assert f"| `{code}` | {status} |" in DOC, code


def test_every_http_route_is_documented_and_in_the_openapi_file() -> None:
    committed = (ROOT / "src" / "empathy_rules" / "server" / "openapi.json").read_text("utf-8")
    assert committed == render(), (
        "regenerate: python -m empathy_rules.server._openapi > src/empathy_rules/server/openapi.json"  # noqa: E501
    )
    core = [
        r
        for r in routes()
        if isinstance(r, Route) and getattr(r.endpoint, "__module__", "") == http.__name__
    ]
    assert len(core) >= 13
    for route in core:
        assert route.path.replace("{session}", "{id}") in DOC or route.path in DOC, route.path
        assert route.path in render(), route.path


def test_every_v1_route_of_any_part_is_in_the_openapi_file() -> None:
    document = render()
    api = [r for r in routes() if isinstance(r, Route) and r.path.startswith("/v1/")]
    assert {"/v1/studies/plan", "/v1/export"} <= {r.path for r in api}
    for route in api:
        assert f'"{route.path}"' in document, route.path
