"""``empathy-rules metrics`` and ``empathy-rules wizard``."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules.cli import run
from empathy_rules.dialogue import Conversation, tick_clock
from empathy_rules.experiments import WizardConsole, read_interaction_logs

from .conftest import RunCli


def test_interactions_example_text_and_json(cli: RunCli) -> None:
    code, out, err = cli("metrics", "interactions", "--example", "paper-000")
    assert code == 0, err
    assert "constructed to the paper's counts, not the paper's raw data" in out
    assert "F(TI, IC(i_m))  1    115       0.8695652173913043  0.87" in out
    assert "F(DI, LTE(i_m))  6   129       4.651162790697675   4.7" in out
    code, out, _ = cli("metrics", "interactions", "--example", "paper-000", "--format", "json")
    data = json.loads(out)
    expected = {"TI": {"IC": (1, 115), "CC": (113, 115), "IE": (25, 115), "CE": (2, 115),
                       "LTE": (12, 115)},
                "DI": {"IC": (1, 129), "CC": (127, 129), "IE": (18, 129), "CE": (2, 129),
                       "LTE": (6, 129)}}  # fmt: skip
    for set_, measures in expected.items():
        for measure, (total, count) in measures.items():
            row = data[set_][measure]
            assert (row["sum"], row["count"]) == (total, count)
            assert row["rate"] == 100 * total / count


def test_recognition_example(cli: RunCli) -> None:
    code, out, _ = cli("metrics", "recognition", "--example", "paper-000", "--format", "json")
    data = json.loads(out)
    assert data["RRT"]["rate"] == 80.0 and (data["RRT"]["NCT"], data["RRT"]["TIN"]) == (28, 35)
    assert (data["RRV"]["NCV"], data["RRV"]["DIN"]) == (161, 290)
    code, out, _ = cli("metrics", "recognition", "--example", "paper-000", "--format", "csv")
    assert code == 0
    assert "RRV,161,290,55.51724137931034,55.5" in out


def test_questionnaire_example_formats(cli: RunCli, tmp_path: Path) -> None:
    code, out, err = cli("metrics", "questionnaire", "--example", "paper-000", "--format",
                         "markdown", "--plot", str(tmp_path))  # fmt: skip
    assert code == 0, err
    assert "| TC1 | AFFIRMATIVE | TOUCHED | 84.42% | 78.46% |" in out
    assert "| **4.5e-09** |" in out  # significance marks p, not the values
    assert "| TC4 | NOTHING | TOUCHED | 87.55% | 85.50% |" in out  # no significant difference
    assert "| 84.4 / 78.5 |" in out  # the printed Table 7 beside the constructed value
    assert "| 84.7 / 64.0 |" in out  # Table 9 as printed (not what Tables 7-8 imply)
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "efv-per-condition.png",
        "ffv-per-condition.png",
    ]
    code, out, _ = cli("metrics", "questionnaire", "--example", "paper-000", "--test", "welch",
                       "--format", "csv")  # fmt: skip
    assert code == 0
    assert out.splitlines()[0].startswith("factor,condition,answer,touch,robot_A,robot_B")
    assert ",welch," in out.splitlines()[1]


def test_bad_input_is_one_line_exit_1(cli: RunCli, tmp_path: Path) -> None:
    responses = tmp_path / "r.csv"
    responses.write_text("subject,robot,tc,item,rating\nS1,A,TC14,kind-cruel,5\n")
    code, out, err = cli("metrics", "questionnaire", str(responses))
    assert code == 1 and out == ""
    assert err.count("\n") == 1 and f"{responses}:2: unknown test condition `TC14`" in err
    code, out, err = cli("metrics", "questionnaire", str(responses), "--skip-bad")
    assert code == 1 and "no usable ratings" in err
    log = tmp_path / "torn.jsonl"
    log.write_text('{"schema": "empathy-rules/interaction-log/1", "sess')
    notes = tmp_path / "n.csv"
    notes.write_text("session,component,cr,er\n")
    code, _, err = cli("metrics", "interactions", str(log), "--annotations", str(notes))
    assert code == 1 and f"{log}:1: the log ends mid-record" in err


def test_usage_errors_exit_2(cli: RunCli) -> None:
    assert cli("metrics", "interactions")[0] == 2
    assert cli("metrics", "questionnaire")[0] == 2
    assert cli("metrics", "anova")[0] == 2
    assert cli("metrics", "bogus")[0] == 2
    code, _, err = cli("metrics", "interactions", "--example", "paper-000", "x.jsonl")
    assert code == 2 and "--example replaces" in err


def test_skip_bad_and_progress(cli: RunCli, tmp_path: Path) -> None:
    from empathy_rules.experiments._construct import _records, to_jsonl

    paths = []
    rows = ["session,component,set,cr,er"]
    for s in range(3):
        path = tmp_path / f"s{s}.jsonl"
        records = _records(f"s{s}", 1, 0.0, "combined", True, "OK")
        records += _records(f"s{s}", 2, 9.0, "combined", False, "yes")
        path.write_text(to_jsonl(records))
        paths.append(str(path))
        rows += [f"s{s},1,TI,0,0", f"s{s},2,TI,1,2"]
    rows.append("s9,1,TI,1,1")
    notes = tmp_path / "notes.csv"
    notes.write_text("\n".join(rows) + "\n")
    code, out, err = cli("metrics", "interactions", *paths, "--annotations", str(notes),
                         "--skip-bad", "--progress")  # fmt: skip
    assert code == 0, err
    assert "1 row(s) skipped:" in out and f"{notes}:8: annotates component 1 of session `s9`" in out
    assert "3/3 files" in err
    code, out, err = cli("metrics", "interactions", str(tmp_path), "--annotations", str(notes),
                         "--sequence", "session", "--format", "json", "--skip-bad")  # fmt: skip
    data = json.loads(out)
    assert data["TI"]["IE"] == {"sum": 3, "count": 6, "rate": 50.0}
    assert data["TI"]["LTE"]["sum"] == 3 and data["sequence"] == "session"


def test_anova_simulated_with_plots(cli: RunCli, tmp_path: Path) -> None:
    code, out, err = cli("metrics", "anova", "--simulate", "--participants", "8",
                         "--trials-per-behaviour", "1", "--seconds", "5", "--plot",
                         str(tmp_path), "--format", "json")  # fmt: skip
    assert code == 0, err
    data = json.loads(out)
    assert data["simulated"] and data["trials"] == 32
    assert {r["effect"] for r in data["mixed"]} >= {"feedback", "behaviour"}
    assert (tmp_path / "figure-5-score-by-behaviour.png").is_file()
    trials = tmp_path / "t.csv"
    trials.write_text("participant,feedback,behaviour,trial,score\nP1,a,low,1,1\nP1,a,high,1,2\n"
                      "P2,b,low,1,3\nP2,b,high,1,5\nP3,a,low,1,2\nP3,a,high,1,2\n"
                      "P4,b,low,1,1\nP4,b,high,1,4\n")  # fmt: skip
    code, out, err = cli("metrics", "anova", str(trials))
    assert code == 0, err
    assert "One-way ANOVA per factor (8 trials pooled)" in out


def test_anova_example_paper_001_prints_the_papers_figures(cli: RunCli, tmp_path: Path) -> None:
    code, out, err = cli("metrics", "anova", "--example", "paper-001", "--format", "json",
                         "--plot", str(tmp_path))  # fmt: skip
    assert code == 0, err
    data = json.loads(out)
    assert "constructed to the paper's counts" in data["note"] and data["trials"] == 192
    one_way = {r["effect"]: r for r in data["one_way"]}
    assert (
        round(one_way["feedback"]["F"], 2) == 1.92 and round(one_way["feedback"]["p"], 3) == 0.127
    )
    assert round(one_way["behaviour"]["F"], 2) == 8.86 and one_way["behaviour"]["df"] == 3
    assert data["paper"]["behaviour"] == {"F": 8.86, "p": 0.003}
    assert (tmp_path / "figure-7-medium-by-participant.png").is_file()
    code, out, _ = cli("metrics", "anova", "--example", "paper-001")
    assert code == 0
    [feedback] = [line for line in out.splitlines() if line.startswith("feedback  ")][:1]
    assert feedback.endswith("F 1.92, p 0.127       F 1.92, p 0.127")
    code, _, err = cli("metrics", "anova", "--example", "paper-001", "--simulate")
    assert code == 2 and "give one of a trials CSV, --simulate or --example" in err
    assert cli("metrics", "anova", "--example", "paper-000")[0] == 2  # no trials in paper-000
    assert cli("metrics", "questionnaire", "--example", "paper-001")[0] == 2


def test_wizard_scripted_session_is_logged(tmp_path: Path) -> None:
    log = tmp_path / "wizard.jsonl"
    script = io.StringIO(
        "affirmative touched\nTC8 right-hand\nbogus\n:question QUESTION/TEMPERATURE/COLD\n"
        "others non -- I am tired\nnothing\n"
    )
    out, err = io.StringIO(), io.StringIO()
    code = run(["wizard", "--question", "REQUEST/TOUCH/HEAD", "--log", str(log), "--session",
                "w1", "--turns", "3"], stdout=out, stderr=err, stdin=script)  # fmt: skip
    assert code == 0, err.getvalue()
    text = out.getvalue()
    assert "robot: Thanks, how nice of you. I can forget a headache." in text
    assert "robot: I knew you are sweet. I'm happy." in text  # TC8: NEGATIVE + MIS-TOUCHED
    assert "?? unknown answer `bogus`" in text
    assert "3 turns logged" in err.getvalue()
    components = read_interaction_logs(log).components
    assert [(c.answer, c.touch, c.wizard) for c in components] == [
        ("AFFIRMATIVE", "TOUCHED", True),
        ("NEGATIVE", "MIS-TOUCHED", True),
        ("OTHERS", "NON-TOUCHED", True),
    ]
    assert components[2].utterance == "I am tired"


def test_wizard_tbc_robot_ignores_the_answer(tmp_path: Path) -> None:
    out, err = io.StringIO(), io.StringIO()
    code = run(["wizard", "--policy", "tbc", "--question", "REQUEST/TOUCH/HEAD", "--turns", "1"],
               stdout=out, stderr=err, stdin=io.StringIO("affirmative non-touched\n"))  # fmt: skip
    assert code == 0, err.getvalue()
    assert "robot: Don't you want to touch me? I'm sad." in out.getvalue()


def test_wizard_console_checks_its_mis_touch_position() -> None:
    conversation = Conversation(er.load_default(), clock=tick_clock())
    with pytest.raises(er.InputError) as caught:
        WizardConsole(
            conversation,
            ["REQUEST/TOUCH/HEAD"],
            stdin=io.StringIO(),
            stdout=io.StringIO(),
            mis_touch_position="tail",
        )
    assert str(caught.value) == (
        "mis-touch position: unknown touch position `tail`; "
        "positions: abdomen, head, left-foot, left-hand, right-foot, right-hand"
    )
    out = io.StringIO()
    console = WizardConsole(
        conversation,
        ["REQUEST/TOUCH/HEAD"],
        stdin=io.StringIO("others mis\n"),
        stdout=out,
        mis_touch_position="left hand",
    )
    assert console.run(turns=1) == 1
    assert "robot: You touch my left hand, but you make me happy by your action." in out.getvalue()


def test_compare_names_the_robots(cli: RunCli) -> None:
    code, out, err = cli("metrics", "questionnaire", "--example", "paper-000", "--compare", "B",
                         "A", "--format", "json")  # fmt: skip
    assert code == 0, err
    first = json.loads(out)["tests"][0]
    assert first["robots"] == ["B", "A"] and first["difference"] < 0
    code, _, err = cli("metrics", "questionnaire", "--example", "paper-000", "--compare", "A", "A")
    assert code == 1 and "two different robots" in err


def test_examples_carry_the_papers_values_in_json(cli: RunCli) -> None:
    code, out, err = cli("metrics", "questionnaire", "--example", "paper-000", "--format", "json")
    assert code == 0, err
    assert json.loads(out)["paper"]["FFV"]["TC1"] == [84.4, 78.5]  # Table 7 as printed
    code, out, _ = cli("metrics", "interactions", "--example", "paper-000", "--format", "json")
    assert code == 0 and "paper" not in json.loads(out)  # printed beside only where it exists
