"""The command line: ``check``, exit codes, formats, ``--version``/``--help`` on every verb."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from empathy_rules import __version__
from empathy_rules.cli import VERBS

from .conftest import EXTENDS_DEFAULT, RunCli, WriteRuleSet

BROKEN = """\
kind: concept-hierarchy
version: 1
concepts:
  A: {is_a: HAED}
  B: {is_a: NOPE}
"""


def test_check_default_is_valid(cli: RunCli) -> None:
    code, out, err = cli("check")
    assert code == 0, out
    assert "ok:" in err and "0 errors" in err


def test_check_reports_every_error_with_source_and_caret(
    cli: RunCli, write_rule_set: WriteRuleSet
) -> None:
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": BROKEN})
    code, out, err = cli("check", str(root))
    assert code == 1
    lines = out.splitlines()
    first = next(i for i, line in enumerate(lines) if "HAED" in line and "error[E301]" in line)
    assert lines[first].endswith("c.yaml:4:13: error[E301]: unknown concept `HAED`")
    assert lines[first + 1].strip() == "A: {is_a: HAED}"
    assert lines[first + 2] == "    " + " " * 12 + "^"
    assert lines[first + 3].strip() == "hint: did you mean `HEAD`?"
    assert "error[E301]: unknown concept `NOPE`" in out
    assert "2 errors" in err


def test_check_json(cli: RunCli, write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": BROKEN})
    code, out, _ = cli("check", str(root), "--format", "json")
    assert code == 1
    report = json.loads(out)
    assert report["valid"] is False
    errors = [d for d in report["diagnostics"] if d["severity"] == "error"]
    assert errors[0] == {
        "file": errors[0]["file"],
        "line": 4,
        "column": 13,
        "severity": "error",
        "code": "E301",
        "message": "unknown concept `HAED`",
        "hint": "did you mean `HEAD`?",
    }
    assert errors[0]["file"].endswith("c.yaml")


def test_strict_fails_on_warnings(cli: RunCli, write_rule_set: WriteRuleSet) -> None:
    questions = """\
    kind: conditional-questions
    version: 1
    questions:
      QUESTION/DIZZY:
        speech: ["Tired?", "Tired?"]
        condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
        reply: {AFFIRMATIVE: a, NEGATIVE: b, NOTHING: c, OTHERS: d}
    """
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "q.yaml": questions})
    assert cli("check", str(root / "q.yaml"))[0] == 0
    code, out, _ = cli("check", str(root), "--strict", "--format", "json")
    assert code == 1 and json.loads(out)["valid"] is False
    assert any(d["code"] == "W402" for d in json.loads(out)["diagnostics"])


def test_several_paths(cli: RunCli, write_rule_set: WriteRuleSet) -> None:
    good = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT})
    bad = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": BROKEN})
    assert cli("check", str(good))[0] == 0
    assert cli("check", str(good), str(bad))[0] == 1


@pytest.mark.parametrize("argv", [["check", "--format", "xml"], ["nonsense"], ["check", "--bogus"]])
def test_usage_errors_exit_2(cli: RunCli, argv: list[str]) -> None:
    code, _, err = cli(*argv)
    assert code == 2
    assert "usage:" in err


@pytest.mark.parametrize("verb", VERBS)
def test_every_verb_has_version_and_help(cli: RunCli, verb: str) -> None:
    code, out, _ = cli(verb, "--version")
    assert (code, out.strip()) == (0, f"empathy-rules {__version__}")
    code, out, _ = cli(verb, "--help")
    assert code == 0 and out.startswith("usage: empathy-rules " + verb)


@pytest.mark.parametrize("measure", ["questionnaire", "interactions", "recognition", "anova"])
def test_metrics_measures_have_version_and_help(cli: RunCli, measure: str) -> None:
    code, out, _ = cli("metrics", measure, "--version")
    assert (code, out.strip()) == (0, f"empathy-rules {__version__}")
    code, out, _ = cli("metrics", measure, "--help")
    assert code == 0 and out.startswith(f"usage: empathy-rules metrics {measure}")


def test_top_level_version_and_help(cli: RunCli) -> None:
    assert cli("--version")[1].strip() == f"empathy-rules {__version__}"
    code, out, _ = cli("--help")
    assert code == 0 and all(verb in out for verb in VERBS)


def test_python_dash_m_runs_the_cli() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "empathy_rules", "check", "--format", "json"],
        capture_output=True,
        text=True,
        check=False,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["valid"] is True


def test_bundled_warnings_are_not_the_users(cli: RunCli, write_rule_set: WriteRuleSet) -> None:
    """``check --strict`` on the bundled default (and on an extension) exits 0."""
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT})
    code, out, err = cli("check", str(root), "--strict")
    assert code == 0 and "W701" not in out, out + err
    code, out, _ = cli("check", str(root), "--strict", "--inherited")
    assert code == 0 and "warning" not in out
    code, out, err = cli("check", "--strict")  # the default itself
    assert code == 0 and "0 errors, 0 warnings" in err
