"""Helpers of the browser tests: media made in the test, a real uvicorn, headless Chromium.

* :func:`make_y4m` writes a Y4M video of scikit-image's astronaut photo moved with a known
  face-motion variance (``still``, ``low``, ``high``) — Chromium plays it as the fake camera.
* :func:`make_speech_wav` speaks a sentence with espeak-ng into a WAV (the fake microphone).
* :class:`LiveServer` runs the app on uvicorn, on 127.0.0.1 and a port the test picks.
* :func:`chromium` starts headless Chromium through Selenium with the fake media devices.

Nothing here talks to anything but loopback; Chromium runs with its background networking off.
"""

from __future__ import annotations

import asyncio
import base64
import contextlib
import functools
import json
import math
import shutil
import socket
import subprocess
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
WIDTH, HEIGHT, FPS = 640, 480, 10


# Where the photo is at each step (x offset in pixels of the 640-wide frame, the device
# layer's unit). Paper 001's face-motion variance M is the variance of the per-step speeds
# over 7 steps: ``still`` M = 0; ``low`` a slow sway, speeds |2.4 cos| px/step, M ~ 0.5
# (the low band is 0.2 < M <= 1.5); ``high`` jerky jumps of 0..40 px, M ~ 130, above every
# band, so the robot dislikes it whatever it wants.
def positions(motion: str, steps: int) -> NDArray[np.float64]:
    """The photo's x offset at each of ``steps`` frames."""
    i = np.arange(steps, dtype=np.float64)
    if motion == "still":
        return np.zeros(steps)
    if motion == "low":
        return 14.0 * np.sin(2 * math.pi * i / 36)
    if motion == "high":
        jumps = np.random.default_rng(7).uniform(0.0, 40.0, steps)
        sign = np.where(np.arange(steps) % 2 == 0, 1.0, -1.0)
        walk: NDArray[np.float64] = np.clip(np.cumsum(jumps * sign) - jumps.mean() / 2, -90, 90)
        return walk
    raise ValueError(f"unknown motion {motion!r}")


def browser_unavailable() -> str | None:
    """Why the browser tests cannot run here, or None."""
    for path in (CHROMIUM, CHROMEDRIVER):
        if not path.exists():
            return f"{path} is not installed (Debian packages chromium and chromium-driver)"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install 'empathy-rules[test]')"
    return None


def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@functools.cache
def _photo() -> NDArray[np.uint8]:
    import cv2
    from skimage import data

    image = np.asarray(data.astronaut())  # type: ignore[no-untyped-call]  # 512 x 512 RGB
    face = image[0:300, 100:400]  # head and shoulders, a frontal face
    photo = np.asarray(cv2.resize(face, (400, 400), interpolation=cv2.INTER_AREA), np.uint8)
    return photo


def video_frames(motion: str, seconds: float = 7.2) -> Iterator[NDArray[np.uint8]]:
    """RGB frames 640 x 480 at 10 fps: the photo at the offsets of :func:`positions`."""
    photo = _photo()
    for x in positions(motion, round(seconds * FPS)):
        frame = np.full((HEIGHT, WIDTH, 3), 60, np.uint8)
        left = round(120 + float(x))
        frame[40:440, left : left + 400] = photo
        yield frame


def _yuv420(frame: NDArray[np.uint8]) -> bytes:
    import cv2

    planes = np.asarray(cv2.cvtColor(frame, cv2.COLOR_RGB2YUV_I420), np.uint8)  # Y, U, V
    return planes.tobytes()


def make_y4m(path: Path, motion: str, seconds: float = 7.2) -> Path:
    """The moving photo as Y4M (4:2:0, 10 fps) for ``--use-file-for-fake-video-capture``.

    Chromium plays the file in a loop; 7.2 s is two periods of the ``low`` sway, so the loop
    is seamless."""
    with path.open("wb") as out:
        out.write(f"YUV4MPEG2 W{WIDTH} H{HEIGHT} F{FPS}:1 Ip A1:1 C420jpeg\n".encode())
        for frame in video_frames(motion, seconds):
            out.write(b"FRAME\n" + _yuv420(frame))
    return path


def make_speech_wav(
    path: Path,
    text: str,
    *,
    silence: bool = False,
    seconds: float = 6.0,
    lead: float = 0.0,
    tail: float = 0.0,
) -> Path:
    """espeak-ng speaking ``text`` (looped by Chromium unless told), or ``seconds`` of silence;
    ``lead``/``tail``: seconds of silence before and after the speech."""
    from empathy_rules.devices import read_wav, write_wav

    if silence:
        write_wav(path, np.zeros(round(16000 * seconds), np.float32), 16000)
        return path
    espeak = shutil.which("espeak-ng")
    if espeak is None:
        raise FileNotFoundError("espeak-ng is not installed")
    subprocess.run([espeak, "-s", "140", "-w", str(path), text], check=True, capture_output=True)
    if lead or tail:
        wav = read_wav(path)
        rate = int(wav.sample_rate)
        pad = [np.zeros(round(rate * s), np.float32) for s in (lead, tail)]
        write_wav(path, np.concatenate([pad[0], np.asarray(wav.samples, np.float32), pad[1]]), rate)
    return path


def wav_seconds(path: Path) -> float:
    """How long a WAV file plays."""
    from empathy_rules.devices import read_wav

    wav = read_wav(path)
    return float(len(wav.samples) / wav.sample_rate)


class LiveServer:
    """The app on a real uvicorn in a thread, bound to 127.0.0.1:port; ``stop()`` ends it."""

    def __init__(self, tmp: Path) -> None:
        import uvicorn

        import empathy_rules as er
        from empathy_rules.server import create_app, new_token, open_store, token_hash

        url = f"sqlite:///{tmp / 'server.sqlite3'}"
        self.tokens = {"robot": new_token(), "robot2": new_token(), "operator": new_token()}

        async def principals() -> None:
            store = open_store(url)
            await store.open()
            for name, token in self.tokens.items():
                role = "operator" if name == "operator" else "robot"
                await store.add_principal(name, role, token_hash(token))
            await store.close()

        asyncio.run(principals())
        self.port = free_port()
        self.base = f"http://127.0.0.1:{self.port}"
        app = create_app(er.load_default(), open_store(url))
        config = uvicorn.Config(  # on the WebSocket protocol `serve` runs
            app,
            host="127.0.0.1",
            port=self.port,
            log_level="warning",
            ws_max_size=2**21,
            ws="empathy_rules.server:LiveWebSocketProtocol",
        )
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        deadline = time.monotonic() + 20
        while not self.server.started:
            if time.monotonic() > deadline or not self.thread.is_alive():
                raise RuntimeError("uvicorn did not start")
            time.sleep(0.05)

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)


def chromium(
    tmp: Path,
    *,
    video: Path | None = None,
    audio: Path | None = None,
    audio_loop: bool = True,
    size: tuple[int, int] = (1280, 800),
    downloads: Path | None = None,
    deny_media: bool = False,
) -> Any:
    """Headless Chromium (Selenium) with fake camera/microphone files and a fresh profile;
    ``deny_media`` refuses the camera and microphone as a person clicking "Block" would;
    ``audio_loop=False``: the microphone plays ``audio`` once, then silence."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    profile = tmp / f"profile-{time.monotonic_ns()}"
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--no-default-browser-check",
        "--disable-extensions",
        "--use-fake-device-for-media-stream",
        "--autoplay-policy=no-user-gesture-required",
        f"--user-data-dir={profile}",
        f"--window-size={size[0]},{size[1]}",
    ):
        options.add_argument(flag)
    options.add_argument(
        "--deny-permission-prompts" if deny_media else "--use-fake-ui-for-media-stream"
    )
    if video is not None:
        options.add_argument(f"--use-file-for-fake-video-capture={video}")
    if audio is not None:
        once = "" if audio_loop else "%noloop"
        options.add_argument(f"--use-file-for-fake-audio-capture={audio}{once}")
    if downloads is not None:
        options.add_experimental_option(
            "prefs",
            {"download.default_directory": str(downloads), "download.prompt_for_download": False},
        )
    driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
    driver.set_window_size(*size)
    if downloads is not None:
        driver.execute_cdp_cmd(
            "Page.setDownloadBehavior", {"behavior": "allow", "downloadPath": str(downloads)}
        )
    return driver


def wait_for(
    predicate: Callable[[], Any], timeout: float = 20.0, step: float = 0.1, what: str = "condition"
) -> Any:
    """Poll ``predicate`` until it returns something true; AssertionError after ``timeout``."""
    deadline = time.monotonic() + timeout
    last: Any = None
    while time.monotonic() < deadline:
        with contextlib.suppress(Exception):
            last = predicate()
            if last:
                return last
        time.sleep(step)
    raise AssertionError(f"timed out after {timeout} s waiting for {what} (last: {last!r})")


LAYOUT_SCRIPT = """
      const w = document.documentElement.clientWidth;
      const out = [];
      const sw = document.documentElement.scrollWidth;
      if (sw > w + 1) out.push(`page scrolls sideways: ${sw} > ${w}`);
      for (const el of document.querySelectorAll('body *')) {
        const r = el.getBoundingClientRect();
        const s = getComputedStyle(el);
        if (!r.width || !r.height || s.visibility === 'hidden' || s.display === 'none') continue;
        if (el.closest('svg') && el.tagName.toLowerCase() !== 'svg') continue;
        if (el.closest('.skip')) continue;
        let clipped = false;  // inside a scrolling box: reachable by scrolling that box
        for (let p = el.parentElement; p && p !== document.body; p = p.parentElement) {
          if (getComputedStyle(p).overflowX !== 'visible') { clipped = true; break; }
        }
        if (clipped) continue;
        const name = `${el.tagName.toLowerCase()}#${el.id}`;
        if (r.left < -1 || r.right > w + 1)
          out.push(`${name} spans ${Math.round(r.left)}..${Math.round(r.right)} of ${w}`);
      }
      return out.slice(0, 20);
"""
"""A script body returning what sticks out of the viewport sideways (see layout_problems)."""


def layout_problems(driver: Any) -> list[str]:
    """Visible elements that stick out of the viewport (nothing may be off-screen sideways),
    and a page taller than the window only if it scrolls (vertical scrolling is allowed)."""
    problems: list[str] = driver.execute_script(LAYOUT_SCRIPT)
    return problems


FIREFOX_PREFS = {
    "media.navigator.streams.fake": True,  # Firefox's own fake camera and microphone
    "media.navigator.permission.disabled": True,
    "browser.shell.checkDefaultBrowser": False,
    "datareporting.policy.dataSubmissionEnabled": False,
    "toolkit.telemetry.reportingpolicy.firstRun": False,
    "app.update.disabledForTesting": True,
    "network.captive-portal-service.enabled": False,
    "network.connectivity-service.enabled": False,
    "browser.safebrowsing.malware.enabled": False,
    "browser.safebrowsing.phishing.enabled": False,
    "extensions.update.enabled": False,
}


def firefox_unavailable() -> str | None:
    """Why the Firefox tests cannot run here, or None."""
    if shutil.which("firefox-esr") is None and shutil.which("firefox") is None:
        return "Firefox is not installed (Debian package firefox-esr)"
    return None


class Firefox:
    """Headless Firefox driven over WebDriver BiDi (Firefox's own remote protocol, so no
    geckodriver download): navigate, evaluate scripts, screenshots, viewport sizes."""

    def __init__(self, tmp: Path) -> None:
        from websockets.sync.client import connect

        binary = shutil.which("firefox-esr") or shutil.which("firefox")
        assert binary is not None
        profile = tmp / f"firefox-{time.monotonic_ns()}"
        profile.mkdir()
        (profile / "user.js").write_text(
            "".join(
                f"user_pref({k!r}, {str(v).lower()});\n" for k, v in FIREFOX_PREFS.items()
            ).replace("'", '"')
        )
        port = free_port()
        self.process = subprocess.Popen(
            [
                binary,
                "--headless",
                "--no-remote",
                "-profile",
                str(profile),
                f"--remote-debugging-port={port}",
                "about:blank",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        self.stack = contextlib.ExitStack()
        deadline = time.monotonic() + 30
        while True:
            try:
                self.ws = self.stack.enter_context(
                    connect(f"ws://127.0.0.1:{port}/session", max_size=2**27)
                )
                break
            except OSError:
                if time.monotonic() > deadline or self.process.poll() is not None:
                    self.process.kill()
                    raise RuntimeError("Firefox did not open its remote protocol") from None
                time.sleep(0.2)
        self.ids = 0
        self.call("session.new", {"capabilities": {}})
        self.context = self.call("browsingContext.getTree", {})["contexts"][0]["context"]

    def call(self, method: str, params: dict[str, Any]) -> Any:
        """One BiDi command; its result (AssertionError on an error)."""
        self.ids += 1
        self.ws.send(json.dumps({"id": self.ids, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv(timeout=60))
            if message.get("id") == self.ids:
                assert message.get("type") == "success", message
                return message["result"]

    def get(self, url: str) -> None:
        self.call(
            "browsingContext.navigate", {"context": self.context, "url": url, "wait": "complete"}
        )

    def evaluate(self, expression: str) -> Any:
        """The JSON value of a script expression (promises awaited)."""
        result = self.call(
            "script.evaluate",
            {
                "expression": f"(async () => JSON.stringify(await ({expression})))()",
                "target": {"context": self.context},
                "awaitPromise": True,
            },
        )
        assert result["type"] == "success", result
        value = result["result"].get("value")
        return None if value is None else json.loads(value)

    def screenshot(self, path: Path, width: int, height: int) -> None:
        self.call(
            "browsingContext.setViewport",
            {"context": self.context, "viewport": {"width": width, "height": height}},
        )
        time.sleep(0.3)
        data = self.call("browsingContext.captureScreenshot", {"context": self.context})["data"]
        path.write_bytes(base64.b64decode(data))

    def quit(self) -> None:
        with contextlib.suppress(Exception):
            self.call("session.end", {})
        with contextlib.suppress(Exception):
            self.stack.close()
        self.process.terminate()
        try:
            self.process.wait(10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait(5)
