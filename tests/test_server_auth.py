"""Tokens and roles: printed once, stored as a hash, revocable, failures limited and logged."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import pytest

pytest.importorskip("starlette")

from empathy_rules.server._auth import FailureLimiter, token_hash
from empathy_rules.server._errors import WireError
from tests.conftest import RunCli
from tests.server_support import auth, site


def test_robots_add_prints_the_token_once_and_stores_only_its_hash(
    cli: RunCli, tmp_path: Path
) -> None:
    url = f"sqlite:///{tmp_path / 'store.sqlite3'}"
    code, out, _ = cli("robots", "add", "nao-1", "--store", url, "--json")
    assert code == 0
    printed = json.loads(out)
    assert printed["robot"] == "nao-1" and printed["token"].startswith("ert_")
    stored = b"".join(p.read_bytes() for p in tmp_path.iterdir())
    assert printed["token"].encode() not in stored
    assert token_hash(printed["token"]).encode() in stored
    code, out, _ = cli("robots", "list", "--store", url, "--json")
    assert code == 0 and printed["token"] not in out and token_hash(printed["token"]) not in out
    assert [r["name"] for r in json.loads(out)["robots"]] == ["nao-1"]
    again, _, err = cli("robots", "add", "nao-1", "--store", url)
    assert again == 1 and "revoke" in err


def test_a_revoked_token_stops_working(cli: RunCli, tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 's.sqlite3'}"
    with site(tmp_path, url, token_ttl=0.0) as web:
        assert web.get("/v1/sessions", "r2").status_code == 200
        code, _, _ = cli("robots", "revoke", "r2", "--store", url)
        assert code == 0
        refused = web.get("/v1/sessions", "r2")
        assert refused.status_code == 401 and refused.json()["error"]["code"] == "unauthorized"
        assert web.get("/v1/sessions", "r1").status_code == 200
    missing, _, err = cli("robots", "revoke", "nobody", "--store", url)
    assert missing == 1 and "nobody" in err


@pytest.mark.parametrize(
    "header", [None, "", "Bearer", "Bearer ", "Basic dXNlcjpwYXNz", "Bearer ert_wrong"]
)
def test_every_api_request_needs_a_valid_bearer_token(tmp_path: Path, header: str | None) -> None:
    with site(tmp_path) as web:
        headers = {} if header is None else {"Authorization": header}
        for method, path in (("GET", "/v1/sessions"), ("POST", "/v1/sessions"),
                             ("GET", "/v1/profile"), ("GET", "/metrics")):  # fmt: skip
            response = web.client.request(method, path, headers=headers, json={})
            assert response.status_code == 401, (method, path)
            assert response.json()["error"]["code"] == "unauthorized"


def test_failures_are_rate_limited_and_logged_without_the_token(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    secret = "ert_this-is-not-a-valid-token-1234567890"
    with site(tmp_path, auth_failures=5) as web, caplog.at_level(logging.WARNING):
        statuses = [
            web.client.get("/v1/sessions", headers=auth(secret)).status_code for _ in range(8)
        ]
        assert statuses == [401] * 5 + [429] * 3
        limited = web.get("/v1/sessions", "r1")  # the same address, with a good token
        assert limited.status_code == 429
        assert limited.json()["error"]["code"] == "too-many-attempts"
        assert limited.headers["retry-after"]
    failures = [r for r in caplog.records if "authentication failed" in r.getMessage()]
    assert len(failures) == 5
    assert all(
        secret not in r.getMessage() and secret[4:20] not in r.getMessage() for r in failures
    )


def test_the_limiter_forgets_old_failures() -> None:
    now = [0.0]
    limiter = FailureLimiter(limit=2, window=10.0, clock=lambda: now[0])
    limiter.fail("a")
    limiter.fail("a")
    with pytest.raises(WireError):
        limiter.check("a")
    limiter.check("b")
    now[0] = 10.5
    limiter.check("a")
