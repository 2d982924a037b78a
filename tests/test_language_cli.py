"""``empathy-rules meaning "TEXT" [--question ID] [--json]``."""

from __future__ import annotations

import json

from tests.conftest import RunCli


def test_text_output(cli: RunCli) -> None:
    code, out, err = cli("meaning", "I don't feel cold", "--question", "QUESTION/TEMPERATURE/COLD")
    assert code == 0, err
    assert "intention: STATE-COLD" in out
    assert "[FEEL, COLD]  (negated)" in out
    assert "answer:    NEGATIVE" in out


def test_json_output(cli: RunCli) -> None:
    code, out, _ = cli("meaning", "Hungry", "--question", "question/temperature/cold", "--json")
    assert code == 0
    record = json.loads(out)
    assert record["utterance"] == "Hungry"
    assert record["intention"] == "STATE-HUNGRY"
    assert record["concepts"] == ["HUNGRY", None]
    assert record["negated"] is False
    assert record["answer"] == "OTHERS"
    assert record["reply"] == "Sleeping and eating is very important"


def test_json_without_question_has_no_answer(cli: RunCli) -> None:
    code, out, _ = cli("meaning", "O.K. I will do it", "--json")
    assert code == 0
    record = json.loads(out)
    assert record["intention"] == "ANSWER-ACCEPT"
    assert "answer" not in record


def test_empty_utterance_is_nothing(cli: RunCli) -> None:
    code, out, _ = cli("meaning", "  ", "--question", "REQUEST/TOUCH/HEAD", "--json")
    assert code == 0
    record = json.loads(out)
    assert record["concepts"] == ["NOTHING", None] and record["answer"] == "NOTHING"


def test_unknown_question_is_a_one_line_error(cli: RunCli) -> None:
    code, out, err = cli("meaning", "yes", "--question", "QUESTION/TEMPERATURE/COLDD")
    assert code == 1 and out == ""
    assert err.count("\n") == 1 and "did you mean `QUESTION/TEMPERATURE/COLD`" in err


def test_unknown_language_is_a_one_line_error(cli: RunCli) -> None:
    code, _, err = cli("meaning", "oui", "--language", "fr")
    assert code == 1 and "no language `fr`" in err and "Traceback" not in err


def test_usage_error(cli: RunCli) -> None:
    code, _, _ = cli("meaning")
    assert code == 2
