"""The pages in Firefox: headless Firefox ESR over WebDriver BiDi (its own remote protocol),
with Firefox's fake camera and microphone. Firefox's fake camera shows no face, so the robot
stays neutral; what is checked is that the whole live loop runs (getUserMedia, grey frames and
PCM over the socket, expressions back), the touch robot answers a touch, and the layout."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.browser_support import LAYOUT_SCRIPT, Firefox, LiveServer, firefox_unavailable, wait_for
from tests.test_browser import SIZES, artifacts

pytest.importorskip("starlette", reason="the server extra (starlette, uvicorn) is not installed")
pytest.importorskip("websockets", reason="the server extra (websockets) is not installed")
_WHY = firefox_unavailable()
pytestmark = [pytest.mark.skipif(_WHY is not None, reason=_WHY or ""), pytest.mark.slow]


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    live = LiveServer(tmp_path_factory.mktemp("firefox-server"))
    yield live
    live.stop()


@pytest.fixture
def firefox(tmp_path: Path) -> Iterator[Firefox]:
    browser = Firefox(tmp_path)
    yield browser
    browser.quit()


def check_layout(browser: Firefox, name: str) -> None:
    for shape, (width, height) in SIZES.items():
        browser.screenshot(artifacts() / f"firefox-{name}-{shape}.png", width, height)
        assert browser.evaluate(f"(() => {{ {LAYOUT_SCRIPT} }})()") == [], (name, shape)


def test_face_page_streams_and_draws_in_firefox(server: LiveServer, firefox: Firefox) -> None:
    token = server.tokens["robot"]
    firefox.get(f"{server.base}/robot-face?behaviour=either&autostart=1#token={token}")
    steps = wait_for(
        lambda: (n := firefox.evaluate("window.__robot.store.get().history.length")) >= 8 and n,
        30,
        what="expressions computed from Firefox's frames",
    )
    assert steps >= 8
    # The level moves with the frames Firefox's fake camera sends, so what is checked is that
    # the face drawn is the one for the level the page computed, read in one script run.
    drawn, level, store_level = firefox.evaluate(
        "(() => { const f = document.querySelector('#stage .face');"
        " return [f.dataset.face, f.dataset.level, String(window.__robot.store.get().level)]; })()"
    )
    assert drawn not in ("", "hidden")
    assert level == store_level
    assert firefox.evaluate("document.getElementById('media').textContent") == ""
    check_layout(firefox, "robot-face")


def test_touch_robot_answers_a_touch_in_firefox(server: LiveServer, firefox: Firefox) -> None:
    token = server.tokens["robot"]
    firefox.get(
        f"{server.base}/touch-robot?question=REQUEST/TOUCH/HEAD&voice=off&answer_window=3"
        f"&autostart=1#token={token}"
    )
    wait_for(lambda: firefox.evaluate("document.getElementById('question').textContent"), 15)
    firefox.evaluate(
        """(async () => {
          const zone = document.querySelector('.zone[data-position="head"]');
          zone.dispatchEvent(new PointerEvent('pointerdown', {bubbles: true, pointerId: 1}));
          await new Promise((r) => setTimeout(r, 400));
          zone.dispatchEvent(new PointerEvent('pointerup', {bubbles: true, pointerId: 1}));
          return true;
        })()"""
    )
    touch = wait_for(lambda: firefox.evaluate("document.getElementById('reply').dataset.touch"), 15)
    assert touch == "TOUCHED"
    check_layout(firefox, "touch-robot")
