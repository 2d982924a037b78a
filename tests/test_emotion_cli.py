"""``empathy-rules simulate``: JSON Lines, determinism, plots and user errors."""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import pytest

from tests.conftest import RunCli
from tests.emotion_support import emotion_rules


@pytest.fixture(scope="module")
def rules(tmp_path_factory: pytest.TempPathFactory) -> str:
    return str(emotion_rules(tmp_path_factory.mktemp("emotion") / "rules"))


def test_one_player_json_lines(cli: RunCli, rules: str) -> None:
    code, out, err = cli("simulate", "--rules", rules, "--seconds", "2", "--json")
    assert code == 0, err
    rows = [json.loads(line) for line in out.splitlines()]
    assert len(rows) == 20
    for key in ("t", "state", "level", "face", "motion", "score"):
        assert key in rows[0]
    assert set(rows[0]["state"]) == {"friend", "foe", "absorbed"}
    assert [r["t"] for r in rows[:3]] == [0.0, 0.1, 0.2]


def test_two_player_json_lines(cli: RunCli, rules: str) -> None:
    code, out, err = cli(
        "simulate",
        "--rules",
        rules,
        "--players",
        "2",
        "--seconds",
        "1",
        "--json",
        "--behavior",
        "medium",
        "--opponent",
        "either",
    )
    assert code == 0, err
    rows = [json.loads(line) for line in out.splitlines()]
    assert len(rows) == 10
    for player in ("a", "b"):
        for key in ("state", "level", "face", "motion", "score"):
            assert key in rows[0]["players"][player]
    assert "offset" in rows[0]


def test_same_seed_same_bytes(cli: RunCli, rules: str) -> None:
    args = ("simulate", "--rules", rules, "--seconds", "5", "--json", "--behavior", "high")
    first = cli(*args, "--seed", "11")[1]
    assert first == cli(*args, "--seed", "11")[1]
    assert first != cli(*args, "--seed", "12")[1]


def test_text_summary(cli: RunCli, rules: str) -> None:
    code, out, _ = cli("simulate", "--rules", rules, "--players", "2")
    assert code == 0 and "winner" in out
    code, out, _ = cli("simulate", "--rules", rules)
    assert code == 0 and out.startswith("low: score ")


def test_plot(cli: RunCli, rules: str, tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    target = tmp_path / "trial.png"
    code, _, err = cli("simulate", "--rules", rules, "--seconds", "3", "--plot", str(target))
    assert code == 0, err
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_without_matplotlib(
    cli: RunCli, rules: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    code, _, err = cli(
        "simulate", "--rules", rules, "--seconds", "1", "--plot", str(tmp_path / "x.png")
    )
    assert code == 1
    assert "matplotlib" in err and "[plot]" in err and "Traceback" not in err


@pytest.mark.parametrize(
    ("args", "status", "words"),
    [
        (("--behavior", "mediun"), 1, "unknown behaviour `mediun`"),
        (("--seconds", "-1"), 1, "--seconds"),
        (("--seconds", "0"), 1, "--seconds must be above 0, got 0"),
        (("--seconds=inf",), 2, "argument --seconds: `inf` is not a finite number"),
        (("--seconds", "nan"), 2, "argument --seconds: `nan` is not a finite number"),
        (("--seconds=-inf",), 2, "finite"),
        (("--seconds", "1e12"), 1, "is 10,000,000,000,000 steps at the model's 10 steps/s"),
        (("--seconds", "1e308"), 1, "--seconds 1e+308 is inf steps"),
        (("--seconds", "86400.1"), 1, "--seconds 86400.1 is 864,001 steps at the model's 10 "),
        (("--seconds", "86400.1"), 1, "at most 864,000 steps (86400 s at this rate, 24 h at"),
        (("--seed", "-3"), 1, "--seed"),
        (("--players", "3"), 2, "invalid choice"),
        (("--seconds", "abc"), 2, "argument --seconds: `abc` is not a number"),
    ],
)
def test_user_errors(
    cli: RunCli, rules: str, args: tuple[str, ...], status: int, words: str
) -> None:
    code, _, err = cli("simulate", "--rules", rules, *args)
    assert code == status
    assert words in err and "Traceback" not in err


def _recordings(tmp_path: Path) -> tuple[Path, Path]:
    import wave

    import numpy as np

    rate = 16000
    t = np.arange(rate * 2) / rate
    tone = 0.3 * np.sin(2 * np.pi * (180 + 20 * np.sin(2 * np.pi * 2 * t)) * t)
    audio = tmp_path / "voice.wav"
    with wave.open(str(audio), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes((tone * 32767).astype("<i2").tobytes())
    video = tmp_path / "frames.npy"
    frames = np.random.default_rng(0).integers(0, 255, (20, 48, 64, 3), dtype=np.uint8)
    np.save(video, frames)
    return audio, video


def test_recordings_drive_player_a(cli: RunCli, rules: str, tmp_path: Path) -> None:
    audio, video = _recordings(tmp_path)
    code, out, err = cli(
        "simulate", "--rules", rules, "--audio", str(audio), "--video", str(video), "--json"
    )
    assert code == 0, err
    rows = [json.loads(line) for line in out.splitlines()]
    assert 15 <= len(rows) <= 20  # the recording is 2 s long: the trial ends with it


def test_the_longest_trial_is_bounded_in_steps(
    cli: RunCli, rules: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The bound is on steps: the seconds it allows follow the model's rate."""
    fast = emotion_rules(tmp_path / "fast")
    model = fast / "emotion" / "model.yaml"
    text = model.read_text(encoding="utf-8")
    assert "rate: 10.0 " in text
    model.write_text(text.replace("rate: 10.0 ", "rate: 20.0 "), encoding="utf-8")
    code, _, err = cli("simulate", "--rules", str(fast), "--seconds", "43200.1")
    assert code == 1 and "Traceback" not in err
    assert "--seconds 43200.1 is 864,002 steps at the model's 20 steps/s" in err
    assert "at most 864,000 steps (43200 s at this rate" in err
    monkeypatch.setattr("empathy_rules.cli._simulate.MAX_STEPS", 20)  # the edge, cheaply
    code, out, err = cli("simulate", "--rules", rules, "--seconds", "2", "--json")
    assert code == 0, err
    assert len(out.splitlines()) == 20  # exactly the bound: played
    code, _, err = cli("simulate", "--rules", rules, "--seconds", "2.1")
    assert code == 1 and "--seconds 2.1 is 21 steps" in err and "at most 20 steps (2 s" in err


def _wav(path: Path, samples: object, rate: int = 16000) -> Path:
    import wave

    import numpy as np

    data = (np.clip(np.asarray(samples), -1.0, 1.0) * 32767).astype("<i2")
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(data.tobytes())
    return path


def test_audio_repairs_are_reported(cli: RunCli, rules: str, tmp_path: Path) -> None:
    """As `empathy-rules features` does: clipped samples and a file cut short, on stderr."""
    import numpy as np

    t = np.arange(16000 * 2) / 16000
    loud = _wav(tmp_path / "loud.wav", 1.5 * np.sin(2 * np.pi * 180 * t))  # clipped
    args = ("simulate", "--rules", rules, "--assume", "facing=1", "--assume",
            "face_motion_variance=0.5", "--json", "--audio")  # fmt: skip
    code, out, err = cli(*args, str(loud))
    assert code == 0, err
    [warning] = err.splitlines()
    assert warning.startswith(f"empathy-rules simulate: warning: {loud}: ")
    assert "are clipped" in warning and "of 32000 samples" in warning
    assert len(out.splitlines()) == 20  # the rows themselves are unchanged on stdout
    cut = tmp_path / "cut.wav"
    whole = _wav(tmp_path / "whole.wav", 0.3 * np.sin(2 * np.pi * 180 * t)).read_bytes()
    cut.write_bytes(whole[: len(whole) // 2])
    code, _, err = cli(*args, str(cut))
    assert code == 0, err
    assert "cut short" in err and "32000 frames" in err and str(cut) in err
    code, _, err = cli(*args, str(_wav(tmp_path / "clean.wav", 0.3 * np.sin(2 * np.pi * 180 * t))))
    assert code == 0 and "warning" not in err


def test_a_feature_no_recording_provides_is_a_warning(
    cli: RunCli, rules: str, tmp_path: Path
) -> None:
    """`--audio X --assume facing=1 --behavior low`: M is not silently 0."""
    audio, _ = _recordings(tmp_path)
    code, _, err = cli("simulate", "--rules", rules, "--audio", str(audio), "--assume", "facing=1")
    assert code == 0, err
    [warning] = [line for line in err.splitlines() if "face_motion_variance" in line]
    assert warning.startswith("empathy-rules simulate: warning: tree `low-variance` reads ")
    assert "--audio does not provide" in warning and "default 0.0" in warning
    assert "--assume face_motion_variance=VALUE" in warning
    code, _, err = cli("simulate", "--rules", rules, "--audio", str(audio), "--assume", "facing=1",
                       "--assume", "face_motion_variance=0.5")  # fmt: skip
    assert code == 0 and "face_motion_variance" not in err


def test_recordings_errors(cli: RunCli, rules: str, tmp_path: Path) -> None:
    audio, _ = _recordings(tmp_path)
    code, _, err = cli("simulate", "--rules", rules, "--audio", str(tmp_path / "nope.wav"))
    assert code == 1 and "nope.wav" in err and "Traceback" not in err
    code, _, err = cli("simulate", "--rules", rules, "--audio", str(audio))
    assert code == 1 and "facing" in err  # audio alone does not say whether the person faces
    assert "--assume facing=VALUE (e.g. facing=1)" in err


def test_check_reports_the_papers_overlap(cli: RunCli, rules: str) -> None:
    code, out, err = cli("check", "--strict", rules)  # marked `overlap: first-wins`: meant
    assert code == 0 and "W701" not in out, out + err
    trees = Path(rules) / "emotion" / "trees.yaml"
    unmarked = Path(rules).parent / "unmarked"
    shutil.copytree(rules, unmarked)
    text = trees.read_text(encoding="utf-8")
    (unmarked / "emotion" / "trees.yaml").write_text(
        "\n".join(x for x in text.splitlines() if "overlap: first-wins" not in x) + "\n",
        encoding="utf-8",
    )
    code, out, err = cli("check", str(unmarked))
    assert code == 0, out + err
    assert out.count("warning[W701]") == 3
    assert "(10000, 40000]" in out and "0 errors, 3 warnings" in err
    code, _, _ = cli("check", "--strict", str(unmarked))
    assert code == 1
