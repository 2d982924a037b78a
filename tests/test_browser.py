"""The browser platform in a real browser: headless Chromium, fake camera and microphone files
made here, the real server on uvicorn at 127.0.0.1. Assertions go through the pages' DOM.

Screenshots land in ``artifacts/browser/`` (or ``$EMPATHY_RULES_ARTIFACTS``), each page at
1280×800 and 800×1280, and their layout is checked (nothing off-screen).
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.browser_support import (
    LiveServer,
    browser_unavailable,
    chromium,
    layout_problems,
    make_speech_wav,
    make_y4m,
    wait_for,
    wav_seconds,
)

pytest.importorskip("starlette", reason="the server extra (starlette, uvicorn) is not installed")
pytest.importorskip("uvicorn", reason="the server extra (starlette, uvicorn) is not installed")
_WHY = browser_unavailable()
pytestmark = pytest.mark.skipif(_WHY is not None, reason=_WHY or "")

SPEECH = "Hello robot. I am happy to see you today. How are you? Let us play together for a while."
SIZES = {"landscape": (1280, 800), "portrait": (800, 1280)}
ROOT = Path(__file__).resolve().parent.parent


def artifacts() -> Path:
    """Where screenshots go (gitignored)."""
    folder = Path(os.environ.get("EMPATHY_RULES_ARTIFACTS", ROOT / "artifacts")) / "browser"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


@pytest.fixture(scope="module")
def media(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The fake camera and microphone files."""
    folder = tmp_path_factory.mktemp("media")
    return {
        "liked": make_y4m(folder / "sway.y4m", "low"),
        "disliked": make_y4m(folder / "jerky.y4m", "high"),
        "still": make_y4m(folder / "still.y4m", "still", seconds=3),
        "speech": make_speech_wav(folder / "speech.wav", SPEECH),
        "silence": make_speech_wav(folder / "silence.wav", "", silence=True),
    }


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    """One real server for the module (each test makes its own sessions)."""
    live = LiveServer(tmp_path_factory.mktemp("server"))
    yield live
    live.stop()


@pytest.fixture
def browsers(tmp_path: Path) -> Iterator[list[Any]]:
    """Browsers a test opens with ``open_browser``; all quit at the end."""
    opened: list[Any] = []
    yield opened
    for driver in opened:
        driver.quit()


def open_browser(opened: list[Any], tmp: Path, **kwargs: Any) -> Any:
    driver = chromium(tmp, **kwargs)
    opened.append(driver)
    return driver


def page_state(driver: Any) -> dict[str, Any]:
    """What the face page shows: face level/name, distance or rope position, score."""
    state: dict[str, Any] = driver.execute_script(
        """
        const robot = document.querySelector('#stage .robot');
        const face = document.querySelector('#stage .face');
        const score = document.getElementById('score');
        return {
          face: face && face.dataset.face, level: face && face.dataset.level,
          distance: robot && robot.dataset.distance, position: robot && robot.dataset.position,
          score: score ? Number(score.dataset.score) : null,
          status: document.getElementById('status').textContent,
        };
        """
    )
    return state


def check_layout(driver: Any, name: str, keys: list[str]) -> None:
    """Screenshot at both sizes; no sideways overflow and every key element in the viewport."""
    for shape, (width, height) in SIZES.items():
        driver.execute_cdp_cmd(
            "Emulation.setDeviceMetricsOverride",
            {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
        )
        driver.execute_script("window.scrollTo(0, 0)")
        time.sleep(0.4)
        driver.save_screenshot(str(artifacts() / f"{name}-{shape}.png"))
        assert layout_problems(driver) == [], (name, shape)
        outside = driver.execute_script(
            """
            const out = [];
            for (const sel of arguments[0]) {
              const el = document.querySelector(sel);
              if (!el) { out.push(sel + ' missing'); continue; }
              const r = el.getBoundingClientRect();
              if (r.top < 0 || r.left < 0 || r.bottom > innerHeight + 1 || r.right > innerWidth + 1)
                out.push(`${sel} at ${[r.left, r.top, r.right, r.bottom].map(Math.round)}`);
            }
            return out;
            """,
            keys,
        )
        assert outside == [], (name, shape, outside)
    # 200 % zoom of a 1280 x 800 screen is a 640 x 400 CSS viewport: it may scroll, not overflow
    driver.execute_cdp_cmd(
        "Emulation.setDeviceMetricsOverride",
        {"width": 640, "height": 400, "deviceScaleFactor": 2, "mobile": False},
    )
    time.sleep(0.4)
    driver.save_screenshot(str(artifacts() / f"{name}-zoom200.png"))
    assert layout_problems(driver) == [], (name, "200% zoom")
    driver.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})


def face_url(server: LiveServer, token: str = "robot", **params: str) -> str:
    query = "&".join(f"{k}={v.replace('+', '%2B')}" for k, v in params.items())
    return f"{server.base}/robot-face?{query}#token={server.tokens[token]}"


# -- the emotional robot -----------------------------------------------------------------------
@pytest.mark.slow
def test_face_page_smiles_approaches_and_scores_on_a_liked_video(
    server: LiveServer, media: dict[str, Path], browsers: list[Any], tmp_path: Path
) -> None:
    driver = open_browser(browsers, tmp_path, video=media["liked"], audio=media["speech"])
    driver.get(face_url(server, behaviour="either", feedback="motion+face+score", autostart="1"))
    wait_for(lambda: page_state(driver)["level"] not in (None, "", "0"), 25, what="a face")
    first = wait_for(
        lambda: page_state(driver) if int(page_state(driver)["level"]) >= 1 else None,
        25,
        what="a friendly face",
    )
    assert first["face"] in ("content", "smiling", "beaming")
    later = wait_for(
        lambda: (s := page_state(driver))["score"] > first["score"] + 5 and s,
        15,
        what="a rising score",
    )
    assert float(later["distance"]) < 150  # it came closer than where it started
    # A network blip: the trial goes on from where it was (the score is not reset).
    before = page_state(driver)["score"]
    driver.execute_script("window.__robot.live.blip()")
    wait_for(lambda: "again" in page_state(driver)["status"], 15, what="the resumed socket")
    wait_for(lambda: page_state(driver)["score"] > before, 15, what="the score after the blip")
    check_layout(
        driver, "robot-face", ["#stage .robot", "#score", "#timer", "#stop", "#projection"]
    )


@pytest.mark.slow
def test_face_page_withdraws_on_a_disliked_video(
    server: LiveServer, media: dict[str, Path], browsers: list[Any], tmp_path: Path
) -> None:
    driver = open_browser(browsers, tmp_path, video=media["disliked"], audio=media["speech"])
    driver.get(face_url(server, behaviour="low", feedback="motion+face+score", autostart="1"))
    state = wait_for(
        lambda: (
            (s := page_state(driver))["level"] not in (None, "") and int(s["level"]) <= -1 and s
        ),
        30,
        what="a foe face",
    )
    assert state["face"] in ("wary", "frowning", "scowling")
    far = wait_for(
        lambda: (s := page_state(driver)) and float(s["distance"]) > 152 and s,
        15,
        what="the robot backing away",
    )
    assert far["score"] == 0  # Figure 1: a foe face scores nothing


@pytest.mark.slow
def test_feedback_conditions_show_only_what_they_allow(
    server: LiveServer, media: dict[str, Path], browsers: list[Any], tmp_path: Path
) -> None:
    driver = open_browser(browsers, tmp_path, video=media["liked"], audio=media["speech"])
    expected = {
        "motion": (False, False),
        "motion+face": (True, False),
        "motion+score": (False, True),
        "motion+face+score": (True, True),
    }
    for feedback, (face, score) in expected.items():
        driver.get(face_url(server, behaviour="either", feedback=feedback, autostart="1"))
        wait_for(
            lambda: float(page_state(driver)["distance"] or 150) < 149,
            25,
            what=f"the robot moving under {feedback}",
        )
        shown = driver.execute_script(
            """
            const face = document.querySelector('#stage .face');
            const visible = (sel) => { const el = document.querySelector(sel);
              return !!el && el.getClientRects().length > 0
                && getComputedStyle(el).display !== 'none'; };
            return { face: face.dataset.face !== 'hidden' && !!face.querySelector('ellipse'),
                     score: visible('#score') || visible('#score-a') };
            """
        )
        assert (shown["face"], shown["score"]) == (face, score), feedback
        if feedback == "motion":
            check_layout(driver, "robot-face-motion-only", ["#stage .robot", "#timer"])
        driver.find_element("id", "stop").click()


@pytest.mark.slow
def test_two_browsers_in_one_tug_of_war_room_see_the_same_robot(
    server: LiveServer, media: dict[str, Path], browsers: list[Any], tmp_path: Path
) -> None:
    a = open_browser(browsers, tmp_path, video=media["liked"], audio=media["speech"])
    b = open_browser(browsers, tmp_path, video=media["still"], audio=media["silence"])
    room = f"room-{time.monotonic_ns() % 100000}"
    a.get(
        face_url(
            server,
            game="tug-of-war",
            room=room,
            behaviour="either",
            feedback="motion+face+score",
            autostart="1",
        )
    )
    wait_for(lambda: "waiting" in a.find_element("id", "result").text, 15, what="room made")
    b.get(face_url(server, "robot2", room=room, autojoin="1"))
    track = "return window.__robot ? window.__robot.store.get().positions || {} : {}"

    def common() -> Any:
        pa, pb = a.execute_script(track), b.execute_script(track)
        steps = sorted(set(pa) & set(pb), key=int)
        return steps if len(steps) >= 20 and any(pa[s] != 0 for s in steps) else None

    steps = wait_for(common, 40, what="both players' steps")
    pa, pb = a.execute_script(track), b.execute_script(track)
    assert [pa[s] for s in steps] == [pb[s] for s in steps]
    assert pa[steps[-1]] > 0  # A (liked) pulls the robot towards A
    assert b.execute_script("return document.body.dataset.player") == "B"
    check_layout(a, "tug-of-war", ["#stage .robot", "#score-a", "#score-b", "#timer"])


# -- the touch robot ---------------------------------------------------------------------------
def touch_url(server: LiveServer, window: float = 3.0, **params: str) -> str:
    query = "&".join(
        f"{k}={v}"
        for k, v in {
            "question": "REQUEST/TOUCH/HEAD",
            "voice": "off",
            "answer_window": str(window),
            **params,
        }.items()
    )
    return f"{server.base}/touch-robot?{query}#token={server.tokens['robot']}"


def reply_of(driver: Any, turn: int, timeout: float = 15) -> dict[str, str]:
    def found() -> dict[str, str] | None:
        node = driver.find_element("id", "reply")
        if node.get_attribute("data-turn") != str(turn) or not node.text:
            return None
        return {
            "text": node.text,
            "touch": node.get_attribute("data-touch") or "",
            "answer": node.get_attribute("data-answer") or "",
            "wizard": node.get_attribute("data-wizard") or "",
        }

    result: dict[str, str] = wait_for(found, timeout, what=f"the reply to turn {turn}")
    return result


def asked(driver: Any, turn: int) -> str:
    def found() -> str | None:
        node = driver.find_element("id", "question")
        return node.text if node.get_attribute("data-turn") == str(turn) and node.text else None

    text: str = wait_for(found, 15, what=f"question {turn}")
    return text


def press(driver: Any, position: str, seconds: float = 0.5) -> None:
    from selenium.webdriver.common.action_chains import ActionChains

    zone = driver.find_element("css selector", f'.zone[data-position="{position}"]')
    ActionChains(driver).click_and_hold(zone).pause(seconds).release().perform()


@pytest.mark.slow
def test_touch_robot_head_left_hand_and_waiting(
    server: LiveServer, browsers: list[Any], tmp_path: Path
) -> None:
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    driver = open_browser(browsers, tmp_path)
    driver.get(touch_url(server, trace="1", autostart="1"))
    assert "head" in asked(driver, 1).lower()
    press(driver, "head")
    first = reply_of(driver, 1)
    assert first["touch"] == "TOUCHED"
    assert "PRIORITY" not in first["text"] and driver.find_element("id", "cell").text.startswith(
        "PAPER-TABLE"
    )
    assert "<HEAD>" in driver.find_element("id", "meaning-a").text
    # the left hand, pressed with the keyboard (Tab to the zone, hold Enter)
    driver.find_element("id", "ask").click()
    asked(driver, 2)
    zone = driver.find_element("css selector", '.zone[data-position="left-hand"]')
    driver.execute_script("arguments[0].focus()", zone)
    ActionChains(driver).key_down(Keys.ENTER).pause(0.4).key_up(Keys.ENTER).perform()
    second = reply_of(driver, 2)
    assert second["touch"] == "MIS-TOUCHED"
    # waiting: the answer window closes on the server's clock
    driver.find_element("id", "ask").click()
    asked(driver, 3)
    third = reply_of(driver, 3, timeout=20)
    assert third["touch"] == "NON-TOUCHED"
    assert third["text"] == "Oh, you might not hear."
    # the status line no longer reports the previous question's left-hand touch
    assert "left-hand" not in driver.find_element("id", "heard").text
    check_layout(driver, "touch-robot", ["#bear", "#question", "#reply", "#answer", "#send"])


def test_touch_robot_typed_answer_and_a_network_blip(
    server: LiveServer, browsers: list[Any], tmp_path: Path
) -> None:
    driver = open_browser(browsers, tmp_path)
    driver.get(touch_url(server, window=20, autostart="1"))
    asked(driver, 1)
    driver.execute_script("window.__robot.live.blip()")
    press(driver, "head")  # queued while the socket is down, sent after the resume
    answer = driver.find_element("id", "answer")
    answer.send_keys("I don't want to touch")
    driver.find_element("id", "send").click()
    reply = reply_of(driver, 1)
    assert (reply["answer"], reply["touch"]) == ("NEGATIVE", "TOUCHED")
    assert reply["text"] == "I'm happy because you touch me, though."


def test_touch_zones_follow_the_device_profile(
    server: LiveServer, browsers: list[Any], tmp_path: Path
) -> None:
    driver = open_browser(browsers, tmp_path)
    driver.get(touch_url(server))
    zones = wait_for(
        lambda: driver.execute_script(
            "return [...document.querySelectorAll('.zone')].map(z => z.dataset.position)"
        ),
        10,
    )
    assert sorted(zones) == sorted(
        ["head", "left-hand", "right-hand", "left-foot", "right-foot", "abdomen"]
    )
    other = driver.execute_async_script(
        """
        const done = arguments[arguments.length - 1];
        import('/static/js/zones.js').then((m) => {
          const svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
          const profile = {touch: {sensors: [{id: 'nose', position: 'NOSE'},
            {id: 'back', position: 'BACK'}, {id: 'head', position: 'HEAD'}]}};
          m.drawTouchRobot(svg, m.sensorsOf(profile), () => {});
          done([...svg.querySelectorAll('.zone')].map(z => z.getAttribute('aria-label')));
        });
        """
    )
    assert len(other) == 3 and any("nose" in label for label in other)


def test_refused_camera_and_microphone_are_explained(
    server: LiveServer, browsers: list[Any], tmp_path: Path
) -> None:
    driver = open_browser(browsers, tmp_path, deny_media=True)
    driver.get(face_url(server, behaviour="either", autostart="1"))
    status = wait_for(
        lambda: "refused" in (t := driver.find_element("id", "media").text) and t,
        15,
        what="the refusal message",
    )
    assert "Allow it" in status
    driver.get(touch_url(server, window=20, autostart="1", question="QUESTION/TEMPERATURE/COLD"))
    asked(driver, 1)
    driver.find_element("id", "talk").click()
    wait_for(
        lambda: "type your answer" in driver.find_element("id", "heard").text,
        10,
        what="the microphone message",
    )
    driver.find_element("id", "answer").send_keys("yes")
    driver.find_element("id", "send").click()
    assert reply_of(driver, 1)["answer"] == "AFFIRMATIVE"  # typed answers still work


@pytest.mark.slow
def test_touch_robot_hears_a_spoken_answer(
    server: LiveServer, browsers: list[Any], tmp_path: Path
) -> None:
    pytest.importorskip("pocketsphinx", reason="the speech extra (pocketsphinx) is not installed")
    # What is heard must not hang on timing: the fake microphone plays the file once (then
    # silence) and its lead-in silence covers a late start (a looped file captured from a
    # moment late clipped the first word); the button is released once the page has sent the
    # whole file, and the waits allow for decoding on a starved CPU (~2 s of CPU took 23 s).
    voice = make_speech_wav(tmp_path / "yes.wav", "yes. yes, I am cold.", lead=1.0, tail=0.5)
    driver = open_browser(browsers, tmp_path, audio=voice, audio_loop=False)
    driver.get(touch_url(server, window=300, autostart="1", question="QUESTION/TEMPERATURE/COLD"))
    asked(driver, 1)
    talk = driver.find_element("id", "talk")
    talk.click()
    wait_for(lambda: talk.get_attribute("aria-pressed") == "true", 30, what="the microphone")
    whole = wav_seconds(voice) + 0.5
    wait_for(
        lambda: float(talk.get_attribute("data-seconds") or 0) >= whole,
        60,
        what=f"{whole:.1f} s of audio sent",
    )
    talk.click()
    heard = wait_for(
        lambda: "Heard" in (t := driver.find_element("id", "heard").text) and t,
        120,
        what="the recogniser's words",
    )
    assert "yes" in heard.lower()
    assert reply_of(driver, 1, timeout=60)["answer"] == "AFFIRMATIVE"


def test_faces_motion_and_conditions_in_the_page_modules(
    server: LiveServer, browsers: list[Any], tmp_path: Path
) -> None:
    driver = open_browser(browsers, tmp_path)
    driver.get(f"{server.base}/")
    found = driver.execute_async_script(
        """
        const done = arguments[arguments.length - 1];
        const modules = [import('/static/js/faces.js'), import('/static/js/game.js')];
        Promise.all(modules).then(([f, g]) => {
          const faces = [-3, -2, -1, 0, 1, 2, 3].map((k) => f.faceSVG(k).outerHTML);
          let state = {level: 0, distance: 150, score: 0, history: [], players: {}};
          const trail = [];
          for (const motion of [3, 3, -1, 1, -2, 2, -1]) {
            const msg = {step: trail.length, level: 1, motion, score: 9};
            state = {...state, ...g.stepOf(msg, state)};
            trail.push([state.distance, g.oscillating(state.history)]);
          }
          done({
            names: [-3, -2, -1, 0, 1, 2, 3].map((k) => f.FACES[k]),
            distinct: new Set(faces).size,
            hidden: f.faceSVG(2, 96, {hidden: true}).outerHTML.includes('ellipse'),
            allows: ['motion', 'motion+face', 'motion+score', 'motion+face+score'].map(
              (c) => [g.allows(c, 'face'), g.allows(c, 'score'), g.allows(c, 'motion')]),
            trail, score: state.score,
            far: g.stepOf({level: -3, motion: -3}, {distance: 299, history: []}).distance,
          });
        });
        """
    )
    assert found["names"] == [
        "scowling",
        "frowning",
        "wary",
        "neutral",
        "content",
        "smiling",
        "beaming",
    ]
    assert found["distinct"] == 7 and found["hidden"] is False
    assert found["allows"] == [
        [False, False, True],
        [True, False, True],
        [False, True, True],
        [True, True, True],
    ]
    assert [d for d, _ in found["trail"]] == [147, 144, 145, 144, 146, 144, 145]
    assert [o for _, o in found["trail"]][-1] is True  # back and forth: it oscillates
    assert not any(o for _, o in found["trail"][:3])
    assert found["score"] == 9 and found["far"] == 300  # never beyond the room's far end
    check_layout(driver, "index", ["#token"])
