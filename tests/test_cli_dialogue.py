"""The dialogue verbs: ``respond``, ``chat`` and ``test``."""

from __future__ import annotations

import io
import json

import empathy_rules as er
from empathy_rules.cli import run

from .conftest import EXTENDS_DEFAULT, RunCli, WriteRuleSet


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
    kind: dialogue-tests
    version: 1
    tests:
      - name: wrong on purpose
        question: REQUEST/TOUCH/HEAD
        utterance: "O.K. I will do it"
        touches: [head]
        expect: {answer: NEGATIVE, reply: "nope"}
    """
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "t.yaml": tests})
    code, out, _ = cli("test", str(root))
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
