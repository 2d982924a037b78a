"""The dialogue verbs: ``respond``, ``chat`` and ``test``."""

from __future__ import annotations

import builtins
import importlib.util
import io
import json
import math
import re
import sys
import textwrap
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.cli import run
from empathy_rules.cli._chat import history_file
from empathy_rules.cli._test import coverage_line

from .conftest import EXTENDS_DEFAULT, RunCli, WriteRuleSet

PROFILE_POSITIONS = "abdomen, head, left-foot, left-hand, right-foot, right-hand"
"""The default device profile's sensor positions, as the error hints list them."""


def run_test_verb(cli: RunCli, write_rule_set: WriteRuleSet, tests: str) -> tuple[int, str, str]:
    """``empathy-rules test`` on the default rules plus the rule tests ``tests`` (YAML items).

    They are written to ``t.yaml`` below a three-line header, so the first item is line 4.
    """
    document = "kind: dialogue-tests\nversion: 1\ntests:\n" + textwrap.dedent(tests)
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "t.yaml": document})
    return cli("test", str(root))


def test_respond_json_shape(cli: RunCli) -> None:
    code, out, _ = cli(
        "respond",
        "--question",
        "REQUEST/TOUCH/HEAD",
        "--utterance",
        "I am tired.",
        "--touch",
        "left-hand",
        "--json",
    )
    assert code == 0
    record = json.loads(out)
    assert {
        "question",
        "speech",
        "utterance",
        "answer",
        "touch",
        "meaning",
        "reply",
        "policy",
        "trace",
    } <= set(record)
    assert record["answer"] == "OTHERS" and record["touch"] == "MIS-TOUCHED"
    assert record["meaning"]["utterance"] == ["TIRED", None]
    assert record["meaning"]["action"] == ["TOUCH", "LEFT-HAND"]
    assert record["reply"] == "You touch my left hand, but you make me happy by your action."
    assert record["trace"]["cell"]["case"] == 8


def test_respond_non_touch_question_has_null_touch(cli: RunCli) -> None:
    code, out, _ = cli(
        "respond",
        "--question",
        "<QUESTION>/<TEMPERATURE>/<COLD>",
        "--utterance",
        "I feel cold",
        "--json",
    )
    record = json.loads(out)
    assert code == 0 and record["touch"] is None and record["meaning"]["action"] is None
    assert record["reply"] == "It is better to turn on heating."


def test_respond_explain_and_policies(cli: RunCli) -> None:
    code, out, _ = cli(
        "respond", "--question", "REQUEST/TOUCH/HEAD", "--touch", "head", "--explain"
    )
    assert code == 0
    assert "PRIORITY(NOTHING, TOUCHED) = action (PAPER-TABLE-2, case 2)" in out
    assert "robot: I think I feel better. Thank you." in out
    code, out, _ = cli(
        "respond", "--question", "REQUEST/TOUCH/HEAD", "--policy", "tbc", "--touch", "head"
    )
    assert "robot: Thank you for touching me" in out


def test_respond_bad_input_is_one_line(cli: RunCli) -> None:
    code, _, err = cli("respond", "--question", "REQUEST/TOUCH/HAED")
    assert code == 1 and "did you mean `REQUEST/TOUCH/HEAD`" in err and "Traceback" not in err
    code, _, err = cli("respond", "--question", "REQUEST/TOUCH/HEAD", "--touch", "tail")
    assert code == 1 and "unknown touch position `tail`" in err
    code, _, err = cli("respond", "--question", "REQUEST/TOUCH/HEAD", "--policy", "x")
    assert code == 1 and "unknown policy" in err


def test_chat_scripted() -> None:
    script = io.StringIO(
        ":touch left-hand\nI am tired.\n:explain\n:silence\n:touch tail\nyes\n:quit\n"
    )
    out, err = io.StringIO(), io.StringIO()
    code = run(
        [
            "chat",
            "--question",
            "REQUEST/TOUCH/HEAD",
            "--question",
            "QUESTION/TEMPERATURE/COLD",
            "--seed",
            "1",
        ],
        stdout=out,
        stderr=err,
        stdin=script,
    )
    text = out.getvalue()
    assert code == 0, err.getvalue()
    assert "robot: You touch my left hand, but you make me happy by your action." in text
    assert "MEANING(a) = [TOUCH, LEFT-HAND]" in text
    assert "robot: Oh, you might not hear." in text  # the cold question, answered with silence
    assert "unknown touch position `tail`" in text
    assert "robot: Thanks, how nice of you. I can forget a headache." in text


def test_chat_logs(tmp_path) -> None:  # type: ignore[no-untyped-def]
    log = tmp_path / "chat.jsonl"
    run(
        ["chat", "--question", "QUESTION/TEMPERATURE/COLD", "--log", str(log)],
        stdout=io.StringIO(),
        stderr=io.StringIO(),
        stdin=io.StringIO("yes\n"),
    )
    elements = [json.loads(line)["element"] for line in log.read_text().splitlines()]
    assert elements == ["ROBOT APPROACH", "HUMAN REACTION", "ROBOT RESPONSE", "ROBOT APPROACH"]


def test_test_verb_passes_on_the_default(cli: RunCli) -> None:
    code, out, _ = cli("test")
    assert code == 0 and "30 passed, 0 failed" in out


def test_test_verb_reports_failures_with_location(
    cli: RunCli, write_rule_set: WriteRuleSet
) -> None:
    tests = """\
      - name: wrong on purpose
        question: REQUEST/TOUCH/HEAD
        utterance: "O.K. I will do it"
        touches: [head]
        expect: {answer: NEGATIVE, reply: "nope"}
    """
    code, out, _ = run_test_verb(cli, write_rule_set, tests)
    assert code == 1
    assert "t.yaml:4:" in out and "FAILED wrong on purpose" in out
    assert "answer: expected 'NEGATIVE', got 'AFFIRMATIVE'" in out


def test_test_verb_coverage(cli: RunCli) -> None:
    code, out, _ = cli("test", "--coverage", "--format", "json")
    report = json.loads(out)
    cells = report["coverage"]["cells"]
    touch_requests = [q for q in er.load_default().questions.values() if q.is_touch_request]
    assert code == 0 and cells["total"] == 12 * len(touch_requests)
    assert "REQUEST/TOUCH/HEAD OTHERS × MIS-TOUCHED" not in cells["missing"]
    assert "REQUEST/PAT/ABDOMEN OTHERS × MIS-TOUCHED" in cells["missing"]
    code, out, _ = cli("test", "--min-coverage", "99")
    assert code == 1 and "below the minimum" in out


def test_test_verb_usage(cli: RunCli) -> None:
    assert cli("test", "--format", "xml")[0] == 2


# -- chat: readline at a terminal, lines from a stream otherwise -----------------------------------

COLD = "QUESTION/TEMPERATURE/COLD"


class FakeTerminal(io.StringIO):
    """A stdin that says it is a terminal; reading it directly is a mistake the test catches."""

    def isatty(self) -> bool:
        return True

    def readline(self, size: int | None = -1) -> str:  # type: ignore[override]
        raise AssertionError("a terminal session must read with input(), not readline()")


def _typed(monkeypatch: pytest.MonkeyPatch, lines: list[str]) -> list[str]:
    """Make input() answer ``lines`` (then end of input); returns the prompts it was given."""
    prompts: list[str] = []
    answers = iter(lines)

    def fake_input(prompt: str = "") -> str:
        prompts.append(prompt)
        try:
            return next(answers)
        except StopIteration:
            raise EOFError from None

    monkeypatch.setattr(builtins, "input", fake_input)
    return prompts


def test_chat_at_a_terminal_reads_with_input(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stdin", terminal)
    prompts = _typed(monkeypatch, ["I feel cold", ":explain", ":touch hand", ":quit"])
    history = tmp_path / "cache" / "chat_history"
    out, err = io.StringIO(), io.StringIO()
    code = run(
        ["chat", "--question", COLD, "--seed", "1", "--history", str(history)],
        stdout=out,
        stderr=err,
        stdin=terminal,
    )
    assert code == 0, err.getvalue()
    text = out.getvalue()
    assert "robot: It is better to turn on heating.  (AFFIRMATIVE)" in text
    assert "MATCH" in text  # :explain printed the trace
    assert (
        "error: no single sensor is at `hand`; "
        "touch one of the positions under it: left-hand, right-hand\n"
    ) in text
    assert prompts == ["> "] * 4
    if importlib.util.find_spec("readline") is not None:
        assert history.is_file()  # readline saved the session's history


def test_chat_at_a_terminal_ends_at_end_of_input_and_survives_a_bad_history(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stdin", terminal)
    prompts = _typed(monkeypatch, ["yes"])
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    out = io.StringIO()
    code = run(
        ["chat", "--question", COLD, "--history", str(blocker / "chat_history")],
        stdout=out,
        stderr=io.StringIO(),
        stdin=terminal,
    )
    assert code == 0 and prompts == ["> ", "> "]  # the answer, then end of input (Ctrl-D)
    assert "robot: Thanks, how nice of you.  (AFFIRMATIVE)" in out.getvalue()


def test_chat_history_off_and_default(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    assert history_file("off") is None and history_file("") is None
    assert history_file(str(tmp_path / "h")) == tmp_path / "h"
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert history_file(None) == tmp_path / "empathy_rules" / "chat_history"
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stdin", terminal)
    _typed(monkeypatch, ["yes"])
    run(["chat", "--question", COLD, "--history", "off"], stdout=io.StringIO(), stdin=terminal)
    assert not (tmp_path / "empathy_rules").exists()


def test_chat_scripted_input_does_not_use_input(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_input(prompt: str = "") -> str:
        raise AssertionError("scripted input must be read from the stream")

    monkeypatch.setattr(builtins, "input", no_input)
    out = io.StringIO()
    code = run(
        ["chat", "--question", COLD], stdout=out, stderr=io.StringIO(), stdin=io.StringIO("yes\n")
    )
    assert code == 0
    assert "robot: Thanks, how nice of you.  (AFFIRMATIVE)" in out.getvalue()
    assert "> " not in out.getvalue()  # no prompt for scripted input


def test_chat_bad_log_is_one_line(cli: RunCli, tmp_path: Path) -> None:
    code, _, err = cli("chat", "--log", str(tmp_path / "no" / "such" / "log.jsonl"))
    assert code == 1 and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert "cannot open the interaction log" in err


# -- touch positions come from the device profile -------------------------------------------------


@pytest.mark.parametrize("position", ["position", "limb", "leg", "arm", "foot", "hand"])
def test_respond_refuses_a_position_no_sensor_provides(cli: RunCli, position: str) -> None:
    code, out, err = cli(
        "respond", "--question", "REQUEST/TOUCH/FOOT", "--touch", position, "--json"
    )
    assert code == 1 and out == "" and "Traceback" not in err
    assert f"no single sensor is at `{position}`" in err
    assert "limb" not in err.replace(f"`{position}`", "")  # the hint lists sensor positions


def test_respond_unknown_position_hint_lists_the_profile(cli: RunCli) -> None:
    code, _, err = cli("respond", "--question", "REQUEST/TOUCH/FOOT", "--touch", "tail")
    assert code == 1
    assert err.strip().endswith(f"unknown touch position `tail`; positions: {PROFILE_POSITIONS}")
    code, out, _ = cli("respond", "--question", "REQUEST/TOUCH/FOOT", "--touch", "left-foot")
    assert code == 0 and "touch TOUCHED" in out


def test_rule_test_touch_positions_follow_the_device_profile(
    cli: RunCli, write_rule_set: WriteRuleSet
) -> None:
    tests = """\
      - question: REQUEST/TOUCH/HEAD
        touches: [tail]
        expect: {touch: MIS-TOUCHED}
      - question: REQUEST/TOUCH/HEAD
        touches: [{position: foot}]
        expect: {touch: MIS-TOUCHED}
    """
    code, _, err = run_test_verb(cli, write_rule_set, tests)
    assert code == 1
    assert "t.yaml:5:" in err and "error[E301]: unknown touch position `tail`" in err
    assert f"hint: positions: {PROFILE_POSITIONS}" in err
    assert "TALK" not in err
    assert "t.yaml:8:" in err and "error[E301]: no single sensor is at `foot`" in err
    assert "hint: touch one of the positions under it: left-foot, right-foot" in err


def test_wizard_mis_touch_position_is_checked_at_start(cli: RunCli) -> None:
    code, _, err = cli("wizard", "--mis-touch-position", "hand", "--turns", "1")
    assert code == 1 and "Traceback" not in err
    assert err.strip().endswith(
        "mis-touch position: no single sensor is at `hand`; "
        "touch one of the positions under it: left-hand, right-hand"
    )


# -- test --min-coverage ------------------------------------------------------------------------


@pytest.mark.parametrize("value", ["nan", "-5", "150", "inf", "-inf", "100.5", "lots"])
def test_min_coverage_is_a_percentage(cli: RunCli, value: str) -> None:
    code, out, err = cli("test", f"--min-coverage={value}")
    assert code == 2 and out == "" and "Traceback" not in err
    assert "--min-coverage" in err and f"`{value}`" in err


def test_min_coverage_bounds_are_accepted(cli: RunCli) -> None:
    assert cli("test", "--min-coverage", "0")[0] == 0
    code, out, _ = cli("test", "--min-coverage", "100")
    assert code == 1 and "(below the minimum 100%)" in out


def test_coverage_below_the_minimum_reads_below_it(cli: RunCli) -> None:
    percent = json.loads(cli("test", "--coverage", "--format", "json")[1])["coverage"]["percent"]
    minimum = math.ceil(percent * 10) / 10  # the figure rounded to one decimal, from above
    assert percent < minimum and f"{percent:.1f}" == f"{minimum:.1f}"
    code, out, _ = cli("test", "--min-coverage", str(minimum))
    assert code == 1
    found = re.search(r"coverage: ([\d.]+)% \(below the minimum ([\d.]+)%\)", out)
    assert found is not None, out
    shown, wanted = found.groups()
    assert float(shown) < float(wanted) == minimum and shown != wanted


@given(st.floats(0, 100), st.floats(0, 100))
def test_the_coverage_line_never_shows_equal_figures_below_the_minimum(
    percent: float, minimum: float
) -> None:
    line = coverage_line(percent, minimum)
    if percent >= minimum:
        assert line == f"coverage: {percent:.1f}%"
        return
    found = re.fullmatch(r"coverage: ([\d.]+)% \(below the minimum ([\d.e+-]+)%\)", line)
    assert found is not None, line
    shown, wanted = found.groups()
    assert float(wanted) == minimum and float(shown) < minimum
    assert len(shown.partition(".")[2]) >= 1
