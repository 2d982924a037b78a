"""A researcher's workflow — sessions, answer windows, templates, chat manners."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules.cli import _chat, run
from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
from empathy_rules.errors import RuleSetError
from empathy_rules.knowledge.resources import bundled
from tests.conftest import EXTENDS_DEFAULT, RunCli, WriteRuleSet

COLD = "QUESTION/TEMPERATURE/COLD"
HEAD = "REQUEST/TOUCH/HEAD"


def _chat_run(*argv: str, script: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = run(["chat", *argv], stdout=out, stderr=err, stdin=io.StringIO(script))
    return code, out.getvalue(), err.getvalue()


def _records(log: Path) -> list[dict[str, object]]:
    return [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]


# -- 1: sessions named, unique by default, analysed together -------------------------------------
def test_two_participants_chat_logs_are_measured_together(tmp_path: Path, cli: RunCli) -> None:
    """The complaint: every chat log said ``"session": "session"``, so a second file was refused."""
    logs = [tmp_path / "p1.jsonl", tmp_path / "p2.jsonl"]
    for log, answer in zip(logs, ("yes", "no"), strict=True):
        code, _, err = _chat_run("--question", COLD, "--log", str(log), script=f"{answer}\n")
        assert code == 0, err
    sessions = {r["session"] for log in logs for r in _records(log)}
    assert len(sessions) == 2 and all(str(s).startswith("default-") for s in sessions)

    notes = tmp_path / "notes.csv"
    code, _, err = cli("metrics", "annotate", *map(str, logs), "-o", str(notes))
    assert code == 0 and "wrote 2 components" in err
    rows = list(csv.DictReader(notes.open(encoding="utf-8")))
    assert [r["set"] for r in rows] == ["TI", "TI"] and {r["session"] for r in rows} == sessions
    for row in rows:
        row.update(cr="1", er="2")
    with notes.open("w", encoding="utf-8", newline="") as stream:
        writer = csv.DictWriter(stream, list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    code, out, err = cli("metrics", "interactions", *map(str, logs), "--annotations", str(notes))
    assert code == 0, err
    assert "F(TI, IC(i_m))" in out


def test_chat_session_option_names_the_session(tmp_path: Path) -> None:
    log = tmp_path / "p1.jsonl"
    _chat_run("--question", COLD, "--log", str(log), "--session", "P01", script="yes\n")
    assert {r["session"] for r in _records(log)} == {"P01"}


def test_conversations_get_distinct_default_sessions() -> None:
    kb = er.load_default()
    first, second = er.Conversation(kb), er.Conversation(kb)
    assert first.session != second.session
    assert first.session.startswith(f"{kb.name}-")


def test_annotation_template_from_the_api(tmp_path: Path) -> None:
    from empathy_rules.experiments import annotation_template, read_interaction_logs

    log = tmp_path / "p.jsonl"
    conversation = er.Conversation(er.load_default(), log=str(log), session="S", policy="dbc")
    conversation.respond(conversation.ask(COLD), "yes")
    conversation.log.close()  # type: ignore[union-attr]
    rows = annotation_template(read_interaction_logs([log]))
    assert rows == [
        {"session": "S", "component": "1", "set": "DI", "cr": "", "er": "", "note": f"{COLD}: yes"}
    ]


# -- 2: the answer window is an option; lateness is shown and logged -----------------------------
class _Typist:
    """A clock that moves on only when the person 'types': each read advances it."""

    def __init__(self, seconds_per_line: float) -> None:
        self.now, self.step = 0.0, seconds_per_line

    def __call__(self) -> float:
        return self.now


def test_a_late_chat_answer_is_shown_and_logged(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The complaint: an answer typed 11 s late silently became NOTHING; the log had no field."""
    clock = _Typist(11.0)
    monkeypatch.setattr(_chat, "CLOCK", clock)
    real = _chat.stream_reader

    def slow_reader(stdin: io.TextIOBase) -> _chat.Reader:
        read = real(stdin)  # type: ignore[arg-type]

        def typed() -> str | None:
            clock.now += clock.step
            return read()

        return typed

    monkeypatch.setattr(_chat, "stream_reader", slow_reader)
    log = tmp_path / "late.jsonl"
    code, out, err = _chat_run(
        "--question", HEAD, "--answer-window", "10", "--log", str(log), script=":touch head\nyes\n"
    )
    assert code == 0, err
    assert "(late: 22.0 s after the question; the answer window is 10 s" in out
    assert "your answer was read as silence, touches ignored" in out
    reaction = next(r for r in _records(log) if r["element"] == "HUMAN REACTION")
    assert reaction["late"] is True and reaction["answer_window"] == 10.0


def test_an_answer_in_the_window_is_not_late(tmp_path: Path) -> None:
    log = tmp_path / "ok.jsonl"
    code, out, _ = _chat_run("--question", COLD, "--log", str(log), script="yes\n")
    assert code == 0 and "(late:" not in out
    reaction = next(r for r in _records(log) if r["element"] == "HUMAN REACTION")
    assert reaction["late"] is False


def test_respond_answer_window_and_answered_after(cli: RunCli) -> None:
    args = ("respond", "--question", COLD, "--utterance", "yes", "--answer-window", "5")
    code, out, _ = cli(*args, "--answered-after", "11")
    assert code == 0 and "answer NOTHING" in out and "(late: answered 11 s" in out
    code, out, _ = cli(*args, "--answered-after", "4")
    assert code == 0 and "answer AFFIRMATIVE" in out and "late" not in out


@pytest.mark.parametrize("value", ["0", "-1", "nan", "soon"])
def test_answer_window_must_be_positive(cli: RunCli, value: str) -> None:
    code, _, err = cli("respond", "--question", COLD, "--answer-window", value)
    assert code == 2 and "--answer-window" in err


def test_conversation_answer_window_is_checked() -> None:
    with pytest.raises(er.InputError, match="answer_window"):
        er.Conversation(er.load_default(), answer_window=0)


def test_wizard_takes_the_answer_window(cli: RunCli) -> None:
    code, _, err = cli("wizard", "--answer-window", "x")
    assert code == 2 and "--answer-window" in err


# -- 10: chat manners -----------------------------------------------------------------------------
def test_chat_help_lists_the_commands() -> None:
    code, out, _ = _chat_run("--question", COLD, script=":help\n:quit\n")
    assert code == 0
    assert ":touch POSITION" in out and ":explain" in out and "unknown command" not in out


def test_piped_chat_echoes_the_persons_lines() -> None:
    code, out, _ = _chat_run("--question", COLD, script="yes\n")
    lines = out.splitlines()
    assert code == 0
    assert (
        lines.index("you: yes") == lines.index(next(x for x in lines if x.startswith("robot:"))) + 1
    )


def test_speech_order_cycle_from_the_cli() -> None:
    question = er.load_default().question(HEAD)
    script = "yes\n" * len(question.speech)
    _, out, _ = _chat_run("--question", HEAD, "--speech-order", "cycle", script=script)
    asked = [
        x[len("robot: ") :] for x in out.splitlines() if x.startswith("robot: ") and "(" not in x
    ]
    assert asked[: len(question.speech)] == list(question.speech)


# -- 4: the bundled default's diagnostics are not the user's --------------------------------------
def _bundled_warning() -> Diagnostic:
    where = bundled("rules/default") / "emotion" / "trees.yaml"
    return Diagnostic(SourceLocation(str(where), 3, 1), Severity.WARNING, "W701", "bundled")


def test_er_check_leaves_the_bundled_warnings_out(
    write_rule_set: WriteRuleSet, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The complaint: ``er.check("my_rules/")`` returned the bundled warnings the CLI hides."""
    import empathy_rules._assembly as assembly

    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT})
    mine = Diagnostic(SourceLocation(str(root / "ruleset.yaml")), Severity.WARNING, "W999", "mine")
    monkeypatch.setattr(
        assembly, "compile_rule_set", lambda *a, **k: (None, [_bundled_warning(), mine])
    )
    assert er.check(root) == [mine]
    assert er.check(root, inherited=True) == [_bundled_warning(), mine]
    assert er.check() == [_bundled_warning(), mine]  # the default itself: its own


def test_a_failing_user_rule_set_shows_only_its_own_diagnostics(
    cli: RunCli, write_rule_set: WriteRuleSet, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The complaint: ``meaning``/``simulate`` printed bundled W701 before the user's errors."""
    from empathy_rules.cli import _common

    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT})
    error = Diagnostic(SourceLocation(str(root / "ruleset.yaml")), Severity.ERROR, "E104", "mine")

    def failing(path: object) -> None:
        raise RuleSetError([_bundled_warning(), error])

    monkeypatch.setattr(_common, "load", failing)
    code, _, err = cli("chat", "--rules", str(root))
    assert code == 1 and "error[E104]: mine" in err and "W701" not in err


def test_check_strict_on_the_bundled_default_exits_0(cli: RunCli) -> None:
    code, out, err = cli("check", "--strict")
    assert code == 0 and "warning" not in out, out + err


# -- 3: one diagnostic per mistake ---------------------------------------------------------------
LONELYISH = """\
kind: conditional-questions
version: 1
questions:
  QUESTION/FEELING/BORED:
    speech:
    - Do you feel lonely?
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
    priority: PAPER-TABLE-3
    reply:
      AFFIRMATIVE: I am here.
      NEGATIVE: Good.
      NOTHING: Hello?
      OTHERS: I see.
{slip}cells: {{}}
"""
ITS_TESTS = """\
kind: dialogue-tests
version: 1
tests:
- name: one
  question: QUESTION/FEELING/BORED
  utterance: yes
  expect: {answer: AFFIRMATIVE}
- name: two
  question: QUESTION/FEELING/BORED
  expect: {answer: NOTHING}
"""


def test_a_file_that_does_not_parse_makes_its_dependants_one_note(
    cli: RunCli, write_rule_set: WriteRuleSet
) -> None:
    """The complaint: a one-space slip dropped questions.yaml and each rule test using it failed
    with a misleading "did you mean `QUESTION/FEELING/LONELY`?"."""
    root = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT,
            "questions.yaml": LONELYISH.format(slip="   "),
            "tests.yaml": ITS_TESTS,
        }
    )
    code, out, err = cli("check", str(root))
    assert code == 1
    assert out.count("error[") == 1 and "error[E005]" in out
    assert out.count("warning[W230]") == 1 and "2 unknown-name errors" in out
    assert "did you mean" not in out and "1 error, 1 warning" in err
    fixed = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT,
            "questions.yaml": LONELYISH.format(slip="    "),
            "tests.yaml": ITS_TESTS,
        }
    )
    code, out, err = cli("check", str(fixed))
    assert code == 0 and "W230" not in out, out + err


def test_later_stage_errors_of_files_that_parsed_show_in_the_same_run(
    cli: RunCli, write_rule_set: WriteRuleSet
) -> None:
    """The complaint: E405 appeared only after the E104s were fixed."""
    typo = LONELYISH.format(slip="    ").replace("speech:", "speach:")
    placeholder = (
        LONELYISH.format(slip="    ")
        .replace("BORED", "SAD")
        .replace("I am here.", '"I am here, {nam}."')
    )
    root = write_rule_set(
        {"ruleset.yaml": EXTENDS_DEFAULT, "q1.yaml": typo, "q2.yaml": placeholder}
    )
    code, out, _ = cli("check", str(root))
    assert code == 1 and "error[E104]" in out and "error[E405]" in out


def test_the_e405_caret_points_at_the_placeholder(write_rule_set: WriteRuleSet) -> None:
    text = LONELYISH.format(slip="    ").replace("I am here.", '"I am here, {nam}."')
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "questions.yaml": text})
    [error] = [d for d in er.check(root) if d.code == "E405"]
    line = text.splitlines()[error.location.line - 1]
    assert line[error.location.column - 1 :].startswith("{nam}")


def test_a_touch_typo_suggests_a_position(cli: RunCli, write_rule_set: WriteRuleSet) -> None:
    tests = ITS_TESTS.replace("QUESTION/FEELING/BORED", "REQUEST/TOUCH/HEAD").replace(
        "  utterance: yes\n", "  touches: [ABDOMIN]\n"
    )
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "tests.yaml": tests})
    code, out, _ = cli("check", str(root))
    assert code == 1 and "did you mean `abdomen`?" in out and "REQUEST/" not in out.split("hint")[1]


# -- 5: coverage of the user's own files ---------------------------------------------------------
def _extension(write_rule_set: WriteRuleSet, expect: str = "NOTHING") -> Path:
    return write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT,
            "questions.yaml": LONELYISH.format(slip="    "),
            "tests.yaml": ITS_TESTS.replace("{answer: NOTHING}", f"{{answer: {expect}}}"),
        }
    )


def test_coverage_of_an_extension_is_its_own(cli: RunCli, write_rule_set: WriteRuleSet) -> None:
    """The complaint: ``test my_rules/ --coverage`` listed 150+ bundled entries, said 17.3%."""
    root = _extension(write_rule_set)
    code, out, err = cli("test", str(root), "--coverage")
    assert code == 0, out + err
    assert "coverage replies: 2/4" in out and "coverage: 50.0%" in out
    assert "REQUEST/TOUCH/HEAD" not in out and "own files" in out
    code, out, _ = cli("test", str(root), "--coverage", "--all")
    assert code == 0 and "REQUEST/HOLD/HAND" in out and "own files" not in out


def test_verbose_lists_the_tests_that_passed(cli: RunCli, write_rule_set: WriteRuleSet) -> None:
    root = _extension(write_rule_set)
    _, quiet, _ = cli("test", str(root))
    _, loud, _ = cli("test", str(root), "-v")
    assert "passed one" not in quiet and "passed one" in loud and "passed two" in loud


def test_a_failure_shows_its_trace(cli: RunCli, write_rule_set: WriteRuleSet) -> None:
    root = _extension(write_rule_set, expect="OTHERS")
    code, out, _ = cli("test", str(root))
    assert code == 1 and "FAILED two" in out and "expected 'OTHERS', got 'NOTHING'" in out
    assert "trace:" in out and "MEANING(u) = [NOTHING, NULL]" in out
    code, out, _ = cli("test", str(root), "--format", "json")
    [failure] = json.loads(out)["failures"]
    assert "MEANING(u)" in failure["trace"]


def test_run_tests_covering_by_file() -> None:
    kb = er.load_default()
    everything = er.run_tests(kb).coverage
    nothing = er.run_tests(kb, covering=lambda file: False).coverage
    assert everything.cells[1] > 0 and nothing.cells == (0, 0) and nothing.percent == 100.0


# -- 9: messages speak the language of the place they appear --------------------------------------
def test_a_bad_row_names_the_cli_flag_in_the_cli_and_the_parameter_in_the_api(
    cli: RunCli, tmp_path: Path
) -> None:
    """The complaint: "pass skip_bad=True / --skip-bad" mixed the Python API into the CLI."""
    from empathy_rules.experiments import read_interaction_logs

    log = tmp_path / "bad.jsonl"
    log.write_text("not json\n", encoding="utf-8")
    code, _, err = cli("metrics", "annotate", str(log))
    assert code == 1 and "--skip-bad" in err and "skip_bad" not in err
    with pytest.raises(er.InputError) as caught:
        read_interaction_logs([log])
    assert "skip_bad=True" in str(caught.value) and "--skip-bad" not in str(caught.value)


# -- 9: reports star p and carry effect sizes ----------------------------------------------------
def test_questionnaire_report_stars_p_and_gives_cohens_d(cli: RunCli) -> None:
    """The complaint: both robots' values were starred, not p; and no effect sizes."""
    code, out, _ = cli("metrics", "questionnaire", "--example", "paper-000")
    assert code == 0
    tc1 = next(x for x in out.splitlines() if x.startswith("TC1 "))
    assert "%*" not in tc1 and "e-09*" in tc1 and "5.59" in tc1
    code, out, _ = cli("metrics", "questionnaire", "--example", "paper-000", "--format", "csv")
    header, first = out.splitlines()[:2]
    assert header.endswith(",cohens_d") and float(first.split(",")[-1]) > 0


def test_cohens_d_matches_its_definition() -> None:
    from empathy_rules.experiments._sd import TTestKind, _cohens_d

    a, b = {"s1": 10.0, "s2": 12.0, "s3": 15.0}, {"s1": 9.0, "s2": 10.0, "s3": 11.0}
    diffs = [1.0, 2.0, 4.0]
    mean = sum(diffs) / 3
    sd = (sum((d - mean) ** 2 for d in diffs) / 2) ** 0.5
    assert _cohens_d(TTestKind.PAIRED, a, b) == pytest.approx(mean / sd)
    assert _cohens_d(TTestKind.PAIRED, a, a) is None


def test_anova_rows_carry_eta_squared(cli: RunCli) -> None:
    code, out, _ = cli("metrics", "anova", "--example", "paper-001", "--format", "json")
    assert code == 0
    report = json.loads(out)
    for row in report["one_way"]:
        if row["F"] is not None:
            assert row["eta_squared"] == pytest.approx(row["partial_eta_squared"])
            assert 0 <= row["eta_squared"] <= 1
    effects = [r for r in report["mixed"] if r["F"] is not None]
    total = sum(r["ss"] for r in report["mixed"])
    for row in effects:
        assert row["eta_squared"] == pytest.approx(row["ss"] / total)
        assert row["partial_eta_squared"] >= row["eta_squared"]
