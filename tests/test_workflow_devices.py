"""Device output: touch events in `features`, a touch recording driving respond and chat,
plots with units, band lines and titles, and `facing=False` in text mode."""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import empathy_rules as er
from empathy_rules.cli import _chat, run
from tests.conftest import RunCli

HEAD = "REQUEST/TOUCH/HEAD"
COLD = "QUESTION/TEMPERATURE/COLD"


def _recording(path: Path, *presses: tuple[str, float, float]) -> Path:
    """A 100 Hz touch recording of the default profile: (sensor, onset s, duration s) each."""
    sensors = er.load_default().devices["default"].touch.sensor_ids  # type: ignore[union-attr]
    end = max(onset + duration for _, onset, duration in presses) + 1.0
    samples = np.zeros((len(sensors), int(end * 100)))
    for sensor, onset, duration in presses:
        first, last = round(onset * 100), round((onset + duration) * 100)
        samples[sensors.index(sensor), first:last] = 0.8
    np.savez(path, samples=samples, rate=np.array(100.0), sensors=np.array(sensors))
    return path


def test_features_lists_touch_events_with_onset_duration_peak_gesture(
    tmp_path: Path, cli: RunCli
) -> None:
    """The complaint: touch output listed only positions per step."""
    recording = _recording(tmp_path / "t.npz", ("head", 0.5, 0.7), ("left-hand", 2.0, 0.3),
                           ("left-hand", 2.6, 0.3))  # fmt: skip
    code, out, err = cli("features", str(recording))
    assert code == 0, err
    assert "touch_events=[HEAD 0.50+0.70s peak 0.8 STROKE]" in out
    assert "touch_events=[LEFT-HAND 2.00+0.30s peak 0.8 PAT]" in out
    code, out, _ = cli("features", str(recording), "--json", "--touch-events",
                       str(tmp_path / "events.npz"))  # fmt: skip
    events = [e for line in out.splitlines() for e in json.loads(line)["touch_events"]]
    assert events[0] == {"sensor": "head", "position": "HEAD", "onset": 0.5, "duration": 0.7,
                         "peak": 0.8, "gesture": "STROKE"}  # fmt: skip
    with np.load(tmp_path / "events.npz") as saved:
        assert list(saved) == ["sensor", "position", "onset", "duration", "peak", "gesture"]
        assert list(saved["gesture"]) == ["STROKE", "PAT", "PAT"]
        assert saved["onset"].tolist() == [0.5, 2.0, 2.6]


def test_touch_events_need_a_touch_recording(tmp_path: Path, cli: RunCli) -> None:
    np.save(tmp_path / "v.npy", np.zeros((12, 48, 64), np.uint8))
    code, _, err = cli("features", str(tmp_path / "v.npy"), "--touch-events", "x.npz")
    assert code == 1 and "--touch-events needs a touch recording" in err


def test_features_text_shows_facing_false(tmp_path: Path, cli: RunCli) -> None:
    pytest.importorskip("cv2")
    np.save(tmp_path / "blank.npy", np.zeros((12, 48, 64), np.uint8))
    code, out, _ = cli("features", str(tmp_path / "blank.npy"))
    assert code == 0 and "facing=False" in out.splitlines()[0]


def test_features_plot_has_units_band_lines_and_titles(
    tmp_path: Path, cli: RunCli, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    saved: list[Any] = []
    original = Figure.savefig

    def spy(self: Any, *args: Any, **kwargs: Any) -> Any:
        saved.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", spy)
    rate, seconds = 16000, 3
    t = np.arange(rate * seconds) / rate
    tone = 0.5 * np.sin(2 * np.pi * np.cumsum(150 + 40 * np.sin(np.pi * t)) / rate)
    import wave

    with wave.open(str(tmp_path / "talk.wav"), "wb") as stream:
        stream.setnchannels(1)
        stream.setsampwidth(2)
        stream.setframerate(rate)
        stream.writeframes((tone * 32767).astype("<i2").tobytes())
    recording = _recording(tmp_path / "t.npz", ("head", 0.5, 0.7))
    code, _, err = cli("features", str(tmp_path / "talk.wav"), str(recording), "--plot",
                       str(tmp_path / "f.png"))  # fmt: skip
    assert code == 0, err
    (figure,) = saved
    assert figure.get_suptitle() == "features of talk.wav, t.npz"
    labels = {ax.get_ylabel(): ax for ax in figure.axes}
    assert {"pitch [Hz]", "pitch_variance [Hz²]", "touch [position]"} <= set(labels)
    assert all(ax.get_title(loc="left") for ax in figure.axes)
    lines = {round(line.get_ydata()[0], 6) for line in labels["pitch_variance [Hz²]"].lines[1:]}
    assert {1.0, 1000.0, 10000.0, 40000.0} <= lines  # Figure 2's pitch bands
    assert figure.axes[-1].get_xlabel() == "t [s]"


def test_respond_takes_a_touch_recording_and_counts_the_answer_window(
    tmp_path: Path, cli: RunCli
) -> None:
    """The complaint: a touch recording could not drive respond."""
    recording = _recording(tmp_path / "t.npz", ("left-hand", 3.0, 0.3), ("head", 12.0, 1.0))
    code, out, err = cli("respond", "--question", HEAD, "--utterance", "yes",
                         "--touch-recording", str(recording), "--json")  # fmt: skip
    assert code == 0, err
    trace = json.loads(out)["trace"]["touch"]
    assert trace["attribute"] == "MIS-TOUCHED"  # the head at 12 s is after the 10 s window
    assert [t["position"] for t in trace["ignored"]] == ["HEAD"]
    assert trace["considered"][0]["gesture"] == "TAP"
    code, out, _ = cli("respond", "--question", HEAD, "--touch-recording", str(recording),
                       "--answer-window", "15")  # fmt: skip
    assert "touch TOUCHED" in out


def test_chat_plays_a_touch_recording_along_the_session(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    recording = _recording(tmp_path / "t.npz", ("head", 1.0, 0.5), ("left-hand", 6.0, 0.3))
    now = [0.0]
    monkeypatch.setattr(_chat, "CLOCK", lambda: now[0])
    real = _chat.stream_reader

    def typed_after_two_seconds(stdin: io.TextIOBase) -> _chat.Reader:
        read = real(stdin)  # type: ignore[arg-type]

        def typed() -> str | None:
            now[0] += 2.5
            return read()

        return typed

    monkeypatch.setattr(_chat, "stream_reader", typed_after_two_seconds)
    out = io.StringIO()
    code = run(["chat", "--question", HEAD, "--touch-recording", str(recording)], stdout=out,
               stderr=io.StringIO(), stdin=io.StringIO("yes\nyes\nyes\n"))  # fmt: skip
    assert code == 0
    replies = [
        line for line in out.getvalue().splitlines() if line.startswith("robot: ") and "(" in line
    ]
    touch = [line.rsplit(", ", 1)[1].rstrip(")") for line in replies]
    # turn 1 (0-2.5 s) felt the head, turn 2 (2.5-5 s) nothing, turn 3 (5-7.5 s) the left hand
    assert touch == ["TOUCHED", "NON-TOUCHED", "MIS-TOUCHED"], replies
