"""The experimenter console in a real browser: study plans, live watching, the Wizard of Oz
reaching the robot's page, and the one-click export that ``empathy-rules metrics`` reads."""

from __future__ import annotations

import csv
import zipfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.browser_support import (
    LiveServer,
    browser_unavailable,
    chromium,
    make_speech_wav,
    make_y4m,
    wait_for,
)
from tests.conftest import RunCli
from tests.test_browser import SPEECH, asked, check_layout, press, reply_of, touch_url

pytest.importorskip("starlette", reason="the server extra (starlette, uvicorn) is not installed")
pytest.importorskip("httpx", reason="the server extra (httpx) is not installed")
_WHY = browser_unavailable()
pytestmark = pytest.mark.skipif(_WHY is not None, reason=_WHY or "")


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    live = LiveServer(tmp_path_factory.mktemp("console-server"))
    yield live
    live.stop()


@pytest.fixture
def browsers() -> Iterator[list[Any]]:
    opened: list[Any] = []
    yield opened
    for driver in opened:
        driver.quit()


def open_console(server: LiveServer, browsers: list[Any], tmp: Path, **kwargs: Any) -> Any:
    console = chromium(tmp, **kwargs)
    browsers.append(console)
    console.get(f"{server.base}/console?autoconnect=1#token={server.tokens['operator']}")
    wait_for(
        lambda: console.execute_script("return document.body.dataset.live") == "live",
        15,
        what="the console's socket",
    )
    return console


def watch(console: Any, session: str) -> None:
    row = wait_for(
        lambda: console.find_element("css selector", f'#sessions tr[data-session="{session}"]'),
        15,
        what=f"session {session} listed",
    )
    row.find_element("tag name", "button").click()
    wait_for(lambda: console.find_element("id", "watching").text == session, 5)


def test_the_wizard_of_oz_choice_reaches_the_robot_page(
    server: LiveServer, browsers: list[Any], tmp_path: Path
) -> None:
    robot = chromium(tmp_path)
    browsers.append(robot)
    robot.get(touch_url(server, window=60, autostart="1"))
    asked(robot, 1)
    session = robot.execute_script("return document.body.dataset.session")
    console = open_console(server, browsers, tmp_path)
    watch(console, session)
    wait_for(
        lambda: console.find_element("id", "wizard-turn").get_attribute("data-turn") == "1",
        10,
        what="the pending turn in the console",
    )
    console.find_element("css selector", 'input[name="answer"][value="NEGATIVE"]').click()
    console.find_element("css selector", 'input[name="touch"][value="MIS-TOUCHED"]').click()
    from selenium.webdriver.support.ui import Select

    Select(console.find_element("id", "touched")).select_by_value("left-hand")
    console.find_element("id", "wizard-send").click()
    reply = reply_of(robot, 1)
    assert reply == {
        "text": "I knew you are sweet. I'm happy.",
        "touch": "MIS-TOUCHED",
        "answer": "NEGATIVE",
        "wizard": "true",
    }
    wait_for(
        lambda: "I knew you are sweet" in console.find_element("id", "transcript").text,
        10,
        what="the reply in the console's transcript",
    )
    check_layout(console, "console", ["#token", "#export", "#sessions", "#wizard-send", "#plot"])


def test_study_plans_follow_the_papers_designs(
    server: LiveServer, browsers: list[Any], tmp_path: Path
) -> None:
    from selenium.webdriver.support.ui import Select

    console = open_console(server, browsers, tmp_path)
    rows = (
        "return [...document.querySelectorAll('#plan-table tbody tr')]"
        ".map(r => [...r.cells].map(c => c.textContent))"
    )
    console.find_element("id", "plan").click()
    plan = wait_for(lambda: console.execute_script(rows), 10, what="the paper-000 plan")
    assert len(plan) == 22  # 11 subjects × robots A and B
    assert [p[2] for p in plan[:4]] == [
        "robot A",
        "robot B",
        "robot B",
        "robot A",
    ]  # counterbalanced
    Select(console.find_element("id", "study-sample")).select_by_value("paper-001")
    console.find_element("id", "plan").click()
    plan = wait_for(
        lambda: len(r := console.execute_script(rows)) == 192 and r, 10, what="4 × 4 plan"
    )
    groups = {p[0]: p[2].split(" / ")[0] for p in plan}
    assert sorted(set(groups.values())) == [
        "motion",
        "motion+face",
        "motion+face+score",
        "motion+score",
    ]
    first = [p[2].split(" / ")[1] for p in plan if p[0] == "P01"]
    assert len(first) == 12 and all(first[i] == first[i - i % 3] for i in range(12))  # grouped by 3
    console.find_element("id", "study-yaml").clear()
    console.find_element("id", "study-yaml").send_keys("design: paper-001\nparticipants: [a, a]\n")
    console.find_element("id", "plan").click()
    wait_for(
        lambda: "twice" in console.find_element("id", "status").text, 10, what="the study error"
    )


def _emotion_trials(server: LiveServer) -> None:
    """Trials a simulated robot plays over HTTP (the browser's trial completes the design)."""
    import httpx

    headers = {"Authorization": f"Bearer {server.tokens['robot2']}"}
    design = [
        ("P01", "motion+face+score", ["low"]),
        ("P02", "motion+face+score", ["low", "either"]),
        ("P03", "motion", ["low", "either"]),
        ("P04", "motion", ["low", "either"]),
    ]
    with httpx.Client(base_url=server.base, headers=headers, timeout=10) as client:
        for n, (person, feedback, behaviours) in enumerate(design):
            for trial, behaviour in enumerate(behaviours, start=1):
                body = {
                    "kind": "emotion-game",
                    "game": "one-player",
                    "feedback": feedback,
                    "behaviour": behaviour,
                    "label": f"participant={person};trial={trial}",
                }
                session = client.post("/v1/sessions", json=body).json()["session"]
                for step in range(20 + 7 * n + 3 * trial):
                    features = {"facing": True, "pitch_variance": 30.0, "face_motion_variance": 0.5}
                    reply = client.post(
                        f"/v1/sessions/{session}/emotion",
                        json={"features": features, "at": step / 10},
                    )
                    assert reply.status_code == 200, reply.text


@pytest.mark.slow
def test_console_watches_live_and_exports_what_metrics_reads(
    server: LiveServer, browsers: list[Any], tmp_path: Path, cli: RunCli
) -> None:
    _emotion_trials(server)
    video = make_y4m(tmp_path / "sway.y4m", "low")
    audio = make_speech_wav(tmp_path / "speech.wav", SPEECH)
    robot = chromium(tmp_path, video=video, audio=audio)
    browsers.append(robot)
    label = "participant%3DP01%3Btrial%3D2"
    robot.get(
        f"{server.base}/robot-face?behaviour=either&feedback=motion%2Bface%2Bscore"
        f"&label={label}&autostart=1#token={server.tokens['robot']}"
    )
    session = wait_for(
        lambda: robot.execute_script("return window.__robot.store.get().session"), 15
    )
    downloads = tmp_path / "downloads"
    downloads.mkdir()
    console = open_console(server, browsers, tmp_path, downloads=downloads)
    watch(console, session)
    wait_for(
        lambda: int(console.find_element("id", "plot").get_attribute("data-steps") or 0) > 30,
        25,
        what="the state vector plotted live",
    )
    # the experimenter stops the trial from the console; the participant's page ends it
    row = console.find_element("css selector", f'#sessions tr[data-session="{session}"]')
    next(b for b in row.find_elements("tag name", "button") if b.text == "Stop").click()
    wait_for(
        lambda: robot.execute_script("return document.body.dataset.trial") == "over",
        15,
        what="the robot page ending the stopped trial",
    )
    # a touch conversation for the interaction log
    talk = chromium(tmp_path)
    browsers.append(talk)
    talk.get(touch_url(server, window=3, autostart="1"))
    asked(talk, 1)
    press(talk, "head")
    reply_of(talk, 1)
    console.find_element("id", "export").click()
    bundle = wait_for(lambda: next(downloads.glob("*.zip"), None), 15, what="the exported zip")
    with zipfile.ZipFile(bundle) as z:
        z.extractall(tmp_path / "export")
    out = tmp_path / "export"
    trials = (out / "trials.csv").read_text().splitlines()
    assert trials[0] == "participant,feedback,behaviour,trial,score"
    assert any(row.startswith("P01,motion+face+score,either,2,") for row in trials)
    log, sheet = str(out / "interactions.jsonl"), out / "annotations.csv"
    # CR, ER and the true touch are rated from the session video by an annotator: the template
    # has a row per component; Wizard-of-Oz rows come with the experimenter's attributes.
    rows = list(csv.DictReader(sheet.open()))
    assert rows and all(r["cr"] == "" and r["er"] == "" for r in rows)
    assert all(r["true_touch"] for r in rows if r["note"] == "wizard")
    with sheet.open("w", newline="") as f:
        writer = csv.DictWriter(f, list(rows[0]))
        writer.writeheader()
        writer.writerows(
            {**r, "cr": "1", "er": "1", "true_touch": r["true_touch"] or "TOUCHED"} for r in rows
        )
    for verb in ("interactions", "recognition"):
        code, stdout, stderr = cli("metrics", verb, log, "--annotations", str(sheet))
        assert code == 0, stderr
    code, stdout, stderr = cli("metrics", "anova", str(out / "trials.csv"))
    assert code == 0, stderr
    assert "behaviour" in stdout.lower()
