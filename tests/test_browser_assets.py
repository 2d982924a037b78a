"""The platform without a browser: the pages and modules are in the package and served with
their security headers, reference nothing outside the server, and the study planner and the
export behave (Starlette's TestClient; no Chromium needed)."""

from __future__ import annotations

import csv
import io
import re
import zipfile
from collections.abc import Iterator
from importlib import resources
from pathlib import Path

import pytest

pytest.importorskip("starlette", reason="the server extra (starlette) is not installed")
pytest.importorskip("httpx", reason="the server extra (httpx) is not installed")

from starlette.testclient import TestClient

import empathy_rules as er
from empathy_rules.server import WireError, create_app, open_store
from empathy_rules.server._platform import PAGES, parse_label, plan_study
from tests.server_support import add_principals, auth

STATIC = Path(str(resources.files("empathy_rules.server").joinpath("static")))


@pytest.fixture(scope="module")
def kb() -> er.KnowledgeBase:
    return er.load_default()


@pytest.fixture
def client(tmp_path: Path, kb: er.KnowledgeBase) -> Iterator[tuple[TestClient, dict[str, str]]]:
    url = f"sqlite:///{tmp_path / 's.sqlite3'}"
    tokens = add_principals(url, robot="robot", lab="operator")
    with TestClient(create_app(kb, open_store(url))) as test_client:
        yield test_client, tokens


def test_every_page_and_module_is_served_with_its_headers(
    client: tuple[TestClient, dict[str, str]],
) -> None:
    http, _ = client
    for path in PAGES:
        page = http.get(path)
        assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
        assert "default-src 'self'" in page.headers["content-security-policy"]
        for ref in re.findall(r'(?:src|href)="(/[^"]*)"', page.text):
            assert http.get(ref).status_code == 200, (path, ref)
    for module in sorted((STATIC / "js").glob("*.js")):
        served = http.get(f"/static/js/{module.name}")
        assert served.status_code == 200
        assert served.headers["content-type"].startswith("text/javascript")
        for ref in re.findall(r'from "\./([^"]+)"', served.text):
            assert (STATIC / "js" / ref).is_file(), (module.name, ref)
    assert http.get("/static/../_platform.py").status_code == 404


def test_the_static_files_load_nothing_from_outside() -> None:
    files = [p for p in STATIC.rglob("*") if p.is_file()]
    assert {p.suffix for p in files} <= {".html", ".js", ".css"}
    for path in files:
        text = path.read_text("utf-8")
        assert not re.search(
            r"(?:https?:)?//(?!www\.w3\.org/2000/svg)[a-z0-9.-]+\.[a-z]{2,}", text
        ), path


def test_study_plans_paper_000_counterbalanced() -> None:
    plan = plan_study("design: paper-000\nparticipants: 11\nrobots: {A: combined, B: tbc}\n")
    first = [t for t in plan["trials"] if t["order"] == 1]
    assert len(plan["trials"]) == 22 and len(first) == 11
    # paper 000 §4.1: 6 subjects met A first, 5 the reversed order
    assert sum(t["condition"] == "robot A" for t in first) == 6
    assert {t["params"]["policy"] for t in plan["trials"]} == {"combined", "tbc"}
    assert parse_label(first[1]["params"]["label"]) == {
        "participant": "P02",
        "trial": "1",
        "study": "study",
    }


def test_study_plans_paper_001_four_by_four() -> None:
    plan = plan_study("design: paper-001\nparticipants: 16\nseed: 3\n")
    trials = plan["trials"]
    assert len(trials) == 16 * 4 * 3
    groups: dict[str, set[str]] = {}
    for t in trials:
        groups.setdefault(t["params"]["feedback"], set()).add(t["participant"])
    assert sorted(len(people) for people in groups.values()) == [4, 4, 4, 4]
    for person in plan["participants"]:
        order = [t["params"]["behaviour"] for t in trials if t["participant"] == person]
        assert sorted(set(order)) == ["either", "high", "low", "medium"]
        assert all(order[i] == order[i - i % 3] for i in range(12))  # trials grouped by 3
    orders = {
        tuple(t["params"]["behaviour"] for t in trials if t["participant"] == p)
        for p in plan["participants"]
    }
    assert len(orders) > 1  # randomised per participant
    assert plan_study("design: paper-001\nparticipants: 16\nseed: 3\n") == plan  # seeded


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("design: [", "line 1"),
        ("- a list", "mapping"),
        ("design: paper-002\nparticipants: 2", "paper-000"),
        ("design: paper-001\nparticipants: 0", "1..1000"),
        ("design: paper-001\nparticipants: [a, a]", "twice"),
        ("design: paper-001\nparticipants: 2\nfeedback: [smell]", "smell"),
        ("design: paper-001\nparticipants: 2\ntrials_per_behaviour: true", "whole number"),
        ("design: paper-000\nparticipants: 2\nrobots: {A: combined}", "two robots"),
        ("design: paper-000\nparticipants: 2\ncolour: red", "colour"),
    ],
)
def test_bad_studies_are_a_sentence(text: str, words: str) -> None:
    with pytest.raises(WireError) as caught:
        plan_study(text)
    assert words in caught.value.message


def test_planning_and_export_need_an_operator(client: tuple[TestClient, dict[str, str]]) -> None:
    http, tokens = client
    study = "design: paper-000\nparticipants: 2\n"
    assert http.post("/v1/studies/plan", content=study).status_code == 401
    refused = http.post("/v1/studies/plan", content=study, headers=auth(tokens["robot"]))
    assert refused.status_code == 403 and refused.json()["error"]["code"] == "forbidden"
    assert http.get("/v1/export", headers=auth(tokens["robot"])).status_code == 403
    ok = http.post("/v1/studies/plan", content=study, headers=auth(tokens["lab"]))
    assert ok.status_code == 200 and len(ok.json()["trials"]) == 4
    bad = http.post("/v1/studies/plan", content=b"\xff", headers=auth(tokens["lab"]))
    assert bad.status_code == 422 and "UTF-8" in bad.json()["error"]["message"]


def test_export_holds_logs_annotations_and_trials(
    client: tuple[TestClient, dict[str, str]],
) -> None:
    http, tokens = client
    robot = auth(tokens["robot"])
    talk = http.post(
        "/v1/sessions", json={"kind": "conversation", "label": "participant=S1"}, headers=robot
    ).json()["session"]
    turn = http.post(
        f"/v1/sessions/{talk}/ask", json={"question": "REQUEST/TOUCH/HEAD"}, headers=robot
    ).json()["turn"]
    wizard = {"turn": turn, "answer": "NEGATIVE", "touch": "MIS-TOUCHED", "touched": "left-hand"}
    assert (
        http.post(
            f"/v1/sessions/{talk}/wizard", json=wizard, headers=auth(tokens["lab"])
        ).status_code
        == 200
    )
    game = http.post(
        "/v1/sessions",
        headers=robot,
        json={
            "kind": "emotion-game",
            "behaviour": "low",
            "feedback": "motion+score",
            "label": "participant=P7;trial=3",
        },
    ).json()["session"]
    for step in range(30):
        features = {"facing": True, "pitch_variance": 30.0, "face_motion_variance": 0.5}
        http.post(
            f"/v1/sessions/{game}/emotion",
            json={"features": features, "at": step / 10},
            headers=robot,
        )
    bundle = http.get("/v1/export", headers=auth(tokens["lab"]))
    assert bundle.status_code == 200 and bundle.headers["content-type"] == "application/zip"
    with zipfile.ZipFile(io.BytesIO(bundle.content)) as z:
        names = set(z.namelist())
        log = z.read("interactions.jsonl").decode()
        sheet = list(csv.DictReader(io.StringIO(z.read("annotations.csv").decode())))
        trials = list(csv.DictReader(io.StringIO(z.read("trials.csv").decode())))
    assert names == {
        "README.txt",
        "interactions.jsonl",
        "annotations.csv",
        "trials.csv",
        "emotion-steps.jsonl",
    }
    assert log.count("\n") == 3  # ROBOT APPROACH, HUMAN REACTION, ROBOT RESPONSE
    assert sheet == [
        {
            "session": talk,
            "component": "1",
            "set": "TI",
            "cr": "",
            "er": "",
            "true_touch": "MIS-TOUCHED",
            "true_answer": "NEGATIVE",
            "note": "wizard",
        }
    ]
    assert len(trials) == 1 and trials[0]["participant"] == "P7" and trials[0]["trial"] == "3"
    assert (trials[0]["feedback"], trials[0]["behaviour"]) == ("motion+score", "low")
    assert int(trials[0]["score"]) > 0


def test_page_grey_and_pcm_agree_with_python(tmp_path: Path) -> None:
    """The page's only signal code (grey frames, PCM16) against the device layer's."""
    import numpy as np

    from empathy_rules.devices._video import gray
    from tests.browser_support import LiveServer, browser_unavailable, chromium

    why = browser_unavailable()
    if why is not None:
        pytest.skip(why)
    rng = np.random.default_rng(5)
    rgb = rng.integers(0, 256, (16, 24, 3), dtype=np.uint8)
    rgba = np.concatenate([rgb, np.full((16, 24, 1), 255, np.uint8)], axis=2)
    samples = np.concatenate([rng.uniform(-1.2, 1.2, 300), [1.0, -1.0, 0.0]])
    server = LiveServer(tmp_path)
    driver = chromium(tmp_path)
    try:
        driver.get(f"{server.base}/")
        page = driver.execute_async_script(
            """
            const [rgba, samples, done] = arguments;
            import('/static/js/media.js').then((m) => done({
              grey: Array.from(m.grayFromRGBA(Uint8ClampedArray.from(rgba))),
              pcm: Array.from(
                new Int16Array(m.decimateToPcm16(Float32Array.from(samples), 3).buffer)),
            }));
            """,
            rgba.ravel().tolist(),
            samples.tolist(),
        )
    finally:
        driver.quit()
        server.stop()
    assert page["grey"] == gray(rgb).ravel().tolist()
    wide = samples.astype(np.float32).astype(np.float64).reshape(-1, 3)
    means = np.clip((wide[:, 0] + wide[:, 1] + wide[:, 2]) / 3, -1, 1)  # as the page adds them
    expected = np.where(means < 0, np.round(means * 32768), np.round(means * 32767))
    assert page["pcm"] == expected.astype(np.int16).tolist()
