"""Shell completion: verbs, options, question ids and touch positions (argcomplete)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import EXTENDS_DEFAULT, RunCli, WriteRuleSet

pytest.importorskip("argcomplete")


def _complete(line: str, tmp_path: Path) -> list[str]:
    """What the shell would offer at the end of ``line``, asked the way bash asks."""
    answer = tmp_path / "answer"
    env = {
        **os.environ,
        "_ARGCOMPLETE": "1",
        "_ARGCOMPLETE_SHELL": "bash",
        "_ARGCOMPLETE_STDOUT_FILENAME": str(answer),
        "COMP_LINE": line,
        "COMP_POINT": str(len(line)),
    }
    code = "from empathy_rules.cli import main; main()"
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, timeout=60,
                          check=False)  # fmt: skip
    assert done.returncode == 0 and not done.stderr, done.stderr
    return [w.strip() for w in answer.read_text(encoding="utf-8").split("\v")]


@pytest.mark.parametrize("shell", ["bash", "zsh", "fish"])
def test_completion_prints_a_script_for_each_shell(cli: RunCli, shell: str) -> None:
    code, out, _ = cli("completion", shell)
    assert code == 0 and "empathy-rules" in out and "_ARGCOMPLETE" in out


def test_completion_of_an_unknown_shell_is_a_usage_error(cli: RunCli) -> None:
    code, _, err = cli("completion", "csh")
    assert code == 2 and "invalid choice" in err


@pytest.mark.slow
def test_completes_verbs_options_questions_and_positions(
    tmp_path: Path, write_rule_set: WriteRuleSet
) -> None:
    assert _complete("empathy-rules re", tmp_path) == ["respond"]
    assert "--speech-order" in _complete("empathy-rules chat --sp", tmp_path)
    questions = _complete("empathy-rules respond --question QUESTION/TEMP", tmp_path)
    assert questions == ["QUESTION/TEMPERATURE/COLD", "QUESTION/TEMPERATURE/HOT"]
    assert _complete("empathy-rules respond --touch left-", tmp_path) == ["left-foot", "left-hand"]
    # question ids come from the rule set --rules names
    question = """\
kind: conditional-questions
version: 1
questions:
  QUESTION/TEMPERATURE/FREEZING:
    speech: [Stormy?]
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
    reply: {AFFIRMATIVE: a, NEGATIVE: b, NOTHING: c, OTHERS: d}
"""
    mine = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "q.yaml": question})
    line = f"empathy-rules chat --rules {mine} --question QUESTION/TEMP"
    assert "QUESTION/TEMPERATURE/FREEZING" in _complete(line, tmp_path)
