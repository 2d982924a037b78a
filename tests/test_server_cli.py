"""``serve`` refuses bad settings before it binds; exported logs feed ``metrics``; watchers."""

from __future__ import annotations

import asyncio
import json
from pathlib import Path

import pytest

pytest.importorskip("starlette")

from empathy_rules import load_default
from empathy_rules.server import Principal, SessionService, open_store
from tests.conftest import RunCli, WriteRuleSet
from tests.server_support import site


def test_serve_refuses_a_bad_store_url_port_or_workers(cli: RunCli) -> None:
    code, _, err = cli("serve", "--store", "postgres://db/x")
    assert code == 1 and "sqlite:///PATH or redis://" in err
    code, _, err = cli("serve", "--store", "sqlite://relative")
    assert code == 1 and "sqlite:///PATH" in err
    code, _, err = cli("serve", "--port", "70000")
    assert code == 2 and "port" in err
    code, _, err = cli("serve", "--workers", "0")
    assert code == 2 and "workers" in err


def test_serve_reports_a_broken_rule_set_with_its_location(
    cli: RunCli, write_rule_set: WriteRuleSet, tmp_path: Path
) -> None:
    root = write_rule_set(
        {
            "ruleset.yaml": "kind: rule-set\nversion: 1\nname: mine\nextends: default\n",
            "s.yaml": "kind: session-script\nversion: 1\nscripts:\n  x:\n"
            "    steps:\n      - ask: REQUEST/TOUCH/NOSE\n",
        }
    )
    store = f"sqlite:///{tmp_path / 's.sqlite3'}"
    code, _, err = cli("serve", "--rules", str(root), "--store", store)
    assert code == 1 and "E650" in err and "s.yaml:6" in err


def test_an_exported_log_passes_metrics_interactions(cli: RunCli, tmp_path: Path) -> None:
    with site(tmp_path) as web:
        sid = web.session(seed=4)
        for turn, (said, where) in enumerate(
            [("Yes.", "head"), ("No.", "left-hand"), ("Sure.", None)], start=1
        ):
            web.post(f"/v1/sessions/{sid}/ask", {"question": "REQUEST/TOUCH/HEAD"})
            touches = [] if where is None else [{"position": where, "at": 1.0}]
            web.post(f"/v1/sessions/{sid}/answer", {"turn": turn, "utterance": said,
                                                   "touches": touches})  # fmt: skip
        log = tmp_path / "export.jsonl"
        log.write_text(web.get(f"/v1/sessions/{sid}/log").text, encoding="utf-8")
    notes = tmp_path / "annotations.csv"  # the experimenter's CR/ER judgement per component
    notes.write_text(
        "session,component,set,cr,er\n" + "".join(f"{sid},{c},TI,1,1\n" for c in (1, 2, 3)),
        encoding="utf-8",
    )
    code, out, err = cli(
        "metrics", "interactions", str(log), "--annotations", str(notes), "--format", "json"
    )
    assert code == 0, err
    assert "TI" in json.dumps(json.loads(out))


def test_watchers_see_each_committed_step(tmp_path: Path) -> None:
    async def run() -> list[str]:
        store = open_store(f"sqlite:///{tmp_path / 'w.sqlite3'}")
        await store.open()
        service = SessionService(load_default(), store)
        robot = Principal("r1", "robot")
        events: list[str] = []

        async def watch() -> None:
            async for item in service.subscribe(None):
                events.append(item["event"]["type"])
                if len(events) == 3:
                    return

        watcher = asyncio.create_task(watch())
        await asyncio.sleep(0)
        sid = (await service.create(robot, {}))["session"]
        await service.ask(robot, sid, "REQUEST/TOUCH/HEAD")
        await service.answer(robot, sid, 1, "Yes.", [])
        await service.answer(robot, sid, 1, "Yes.", [])  # a replay is not an event
        await asyncio.wait_for(watcher, 5)
        await store.close()
        return events

    assert asyncio.run(run()) == ["created", "asked", "replied"]


@pytest.mark.slow
def test_serve_with_two_workers_on_sqlite_keeps_sessions(tmp_path: Path) -> None:
    pytest.importorskip("uvicorn")
    import httpx

    from tests.server_support import add_principals, auth, uvicorn_server

    store = f"sqlite:///{tmp_path / 'two.sqlite3'}"
    tokens = add_principals(store, r1="robot")
    with (
        uvicorn_server(store, workers=2) as server,
        httpx.Client(base_url=server.url, headers=auth(tokens["r1"]), timeout=10) as client,
    ):
        sid = client.post("/v1/sessions", json={"seed": 1}).json()["session"]
        for turn in range(1, 21):  # requests spread over both worker processes
            assert client.post(f"/v1/sessions/{sid}/ask", json={"question": "REQUEST/TOUCH/HEAD"}
                               ).json()["turn"] == turn  # fmt: skip
            assert client.post(f"/v1/sessions/{sid}/answer", json={"turn": turn}).status_code == 200
        lines = client.get(f"/v1/sessions/{sid}/log").text.splitlines()
        assert len(lines) == 60
