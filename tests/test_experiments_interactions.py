"""Interaction logs, annotations, IC/CC/IE/CE/LTE, F(X, Y) and RRT/RRV (paper 000 §4.2)."""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.experiments import (
    Annotations,
    InteractionSet,
    Measure,
    example_file,
    f_measure,
    indicators,
    measure_interactions,
    measure_recognition,
    normalise_utterance,
    paper_rounding,
    read_annotations,
    read_interaction_logs,
    transitions,
)
from empathy_rules.experiments._construct import _records, to_jsonl


def _log(components: int = 3, session: str = "s1", policy: str = "combined") -> str:
    records: list[dict[str, Any]] = []
    for n in range(1, components + 1):
        records.extend(_records(session, n, 10.0 * n, policy, n % 2 == 1, "OK"))
    return to_jsonl(records)


# -- the log reader ------------------------------------------------------------------------------
def test_reads_components_in_order(tmp_path: Path) -> None:
    path = tmp_path / "a.jsonl"
    path.write_text(_log(3), encoding="utf-8")
    log = read_interaction_logs(path)
    assert [c.key for c in log.components] == [("s1", 1), ("s1", 2), ("s1", 3)]
    first = log.components[0]
    assert first.touch_request and first.touch == "TOUCHED" and first.touches == ("HEAD",)
    assert log.components[1].touch is None
    assert first.file == str(path) and first.line == 1


def test_truncated_last_line_is_named(tmp_path: Path) -> None:
    text = _log(2)
    path = tmp_path / "torn.jsonl"
    path.write_text(text[: len(text) - 40], encoding="utf-8")
    with pytest.raises(er.InputError, match=rf"{path}:6: the log ends mid-record"):
        read_interaction_logs(path)
    log = read_interaction_logs(path, skip_bad=True)
    assert [c.component for c in log.components] == [1]
    assert any("torn last line" in str(s) for s in log.skipped)
    assert any("component 2 of session `s1` has no ROBOT RESPONSE" in str(s) for s in log.skipped)


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (lambda r: r.pop("session"), "missing `session`"),
        (lambda r: r.update(component="2"), "`component` must be an integer"),
        (lambda r: r.update(component=True), "`component` must be an integer"),
        (lambda r: r.update(t=None), "`t` must be a number"),
        (lambda r: r.update(schema="other/1"), "unknown schema"),
        (lambda r: r.update(element="ROBOT DANCE"), "unknown element"),
        (lambda r: r.update(wizard="no"), "`wizard` must be true or false"),
    ],
)
def test_bad_records_name_file_and_line(mutate: Any, message: str) -> None:
    records = [json.loads(line) for line in _log(2).splitlines()]
    mutate(records[4])
    stream = io.StringIO(to_jsonl(records))
    stream.name = "x.jsonl"
    with pytest.raises(er.InputError, match=message) as caught:
        read_interaction_logs(stream)
    assert "x.jsonl:5:" in str(caught.value)


def test_structure_problems() -> None:
    records = [json.loads(line) for line in _log(2).splitlines()]
    swapped = [*records[:1], records[2], records[1], *records[3:]]
    with pytest.raises(er.InputError, match="ROBOT RESPONSE comes before its HUMAN REACTION"):
        read_interaction_logs(io.StringIO(to_jsonl(swapped)))
    doubled = [*records[:2], records[1], *records[2:]]
    with pytest.raises(er.InputError, match="second HUMAN REACTION"):
        read_interaction_logs(io.StringIO(to_jsonl(doubled)))
    gap = records[:2] + records[3:]  # component 1 lacks its response, component 2 follows
    with pytest.raises(er.InputError, match="has no ROBOT RESPONSE"):
        read_interaction_logs(io.StringIO(to_jsonl(gap)))
    with pytest.raises(er.InputError, match="not JSON"):
        read_interaction_logs(io.StringIO("{nope}\n"))
    with pytest.raises(er.InputError, match="no such file"):
        read_interaction_logs("/nonexistent/log.jsonl")


def test_unanswered_final_approach_is_left_out_and_named() -> None:
    records = [json.loads(line) for line in _log(2).splitlines()] + [
        json.loads(_log(3).splitlines()[6])
    ]
    log = read_interaction_logs(io.StringIO(to_jsonl(records)))
    assert len(log.components) == 2
    assert "component 3 of session `s1` was never answered" in str(log.skipped[0])


def test_reads_the_conversation_engines_log(tmp_path: Path) -> None:
    from empathy_rules.dialogue import Conversation, Touch

    kb = er.load_default()
    ticks = iter(float(t) for t in range(100))
    path = tmp_path / "engine.jsonl"
    conv = Conversation(kb, clock=lambda: next(ticks), log=str(path), session="e1")
    turn = conv.ask("REQUEST/TOUCH/HEAD")
    conv.respond(turn, "OK, I will do it", [Touch("LEFT-HAND")])
    turn = conv.ask("QUESTION/TEMPERATURE/COLD")
    conv.respond(turn, None)
    wiz = conv.ask("REQUEST/TOUCH/HEAD")
    conv.respond_attributes(wiz, answer="NEGATIVE", touch="TOUCHED")
    assert conv.log is not None
    conv.log.close()
    log = read_interaction_logs(path)
    assert [(c.touch, c.answer, c.wizard) for c in log.components] == [
        ("MIS-TOUCHED", "AFFIRMATIVE", False),
        (None, "NOTHING", False),
        ("TOUCHED", "NEGATIVE", True),
    ]


# -- annotations ---------------------------------------------------------------------------------
def test_annotation_for_a_missing_component_names_file_and_line(tmp_path: Path) -> None:
    log = read_interaction_logs(io.StringIO(_log(2)))
    path = tmp_path / "notes.csv"
    path.write_text("session,component,set,cr,er\ns1,1,TI,0,0\ns1,2,TI,1,1\ns1,7,TI,1,0\n")
    notes = read_annotations(path)
    with pytest.raises(er.InputError, match=rf"{path}:4: annotates component 7 of session `s1`"):
        measure_interactions(log, notes)
    report = measure_interactions(log, notes, skip_bad=True)
    assert report.result("TI", "IE").sum == 1
    assert "components 1-2" in str(report.skipped[0])


def test_component_without_annotation_is_an_error() -> None:
    log = read_interaction_logs(io.StringIO(_log(3)))
    notes = Annotations.from_records([{"session": "s1", "component": 1, "cr": 1, "er": 0}])
    with pytest.raises(er.InputError, match="component 2 of session `s1` has no annotation"):
        measure_interactions(log, notes)


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ("s1,1,TI,2,0", "cr `2` is not one of 0, 1"),
        ("s1,1,TI,1,3", "er `3` is not one of 0, 1, 2"),
        ("s1,1,XI,1,1", "set `XI` is not TI or DI"),
        ("s1,one,TI,1,1", "component `one` is not a whole number"),
        (",1,TI,1,1", "empty session"),
    ],
)
def test_bad_annotation_rows(row: str, message: str) -> None:
    stream = io.StringIO(f"session,component,set,cr,er\n{row}\n")
    stream.name = "notes.csv"
    with pytest.raises(er.InputError, match=f"notes.csv:2: {message}"):
        read_annotations(stream)


def test_duplicate_annotation_and_unknown_column() -> None:
    with pytest.raises(er.InputError, match="annotated twice"):
        read_annotations(io.StringIO("session,component,cr,er\ns1,1,1,1\ns1,1,0,0\n"))
    with pytest.raises(er.InputError, match="unknown column mood"):
        read_annotations(io.StringIO("session,component,mood\ns1,1,happy\n"))


def test_set_defaults_to_the_policy() -> None:
    text = _log(2, "t1", "combined") + _log(2, "d1", "dbc")
    log = read_interaction_logs(io.StringIO(text))
    rows = [{"session": s, "component": n, "cr": 1, "er": n - 1} for s in ("t1", "d1")
            for n in (1, 2)]  # fmt: skip
    report = measure_interactions(log, Annotations.from_records(rows))
    assert report.result("TI", "IE").count == 2 and report.result("DI", "IE").sum == 1
    tbc = read_interaction_logs(io.StringIO(_log(1, "b1", "tbc")))
    with pytest.raises(er.InputError, match="policy `tbc` has none"):
        measure_interactions(tbc, Annotations.from_records([{"session": "b1", "component": 1,
                                                             "cr": 1, "er": 1}]))  # fmt: skip


# -- the measures --------------------------------------------------------------------------------
def test_indicator_definitions() -> None:
    y = indicators([0, 1, 1, 0, 0], [0, 1, 1, 2, 2])
    assert y[Measure.IC] == [1, 0, 0, 0]
    assert y[Measure.CC] == [0, 1, 0, 1]
    assert y[Measure.IE] == [1, 0, 1, 0]
    assert y[Measure.CE] == [0, 1, 0, 1]  # unchanged at level >= 1
    assert y[Measure.LTE] == [0, 0, 1, 1]
    assert indicators([1, 1], [0, 0])[Measure.CE] == [0]  # unchanged at level 0 is not CE
    assert indicators([1, 1], [0, 0], ce_min_level=0)[Measure.CE] == [1]
    assert indicators([1, 1], [1, 1], ce_min_level=2)[Measure.CE] == [0]


def test_session_sequence_restarts_at_each_session() -> None:
    text = _log(2, "a") + _log(2, "b")
    log = read_interaction_logs(io.StringIO(text))
    rows = [{"session": s, "component": n, "set": "TI", "cr": n - 1, "er": 0} for s in "ab"
            for n in (1, 2)]  # fmt: skip
    notes = Annotations.from_records(rows)
    by_set = measure_interactions(log, notes)
    by_session = measure_interactions(log, notes, sequence="session")
    # set: 0 1 0 1 -> two increases, one decrease; session: (0 1)(0 1) -> two increases
    assert by_set.result("TI", "IC").sum == 2 and by_set.cr_transitions[InteractionSet.TI][1] == 1
    assert by_session.result("TI", "IC").sum == 2
    assert by_session.result("TI", "IC").transitions == 2
    assert by_set.result("TI", "IC").transitions == 3
    with pytest.raises(er.InputError, match="unknown sequence"):
        measure_interactions(log, notes, sequence="day")


levels = st.lists(st.tuples(st.integers(0, 1), st.integers(0, 2)), min_size=1, max_size=60)


@settings(max_examples=150, deadline=None)
@given(levels)
def test_properties_of_f_and_transitions(pairs: list[tuple[int, int]]) -> None:
    cr = [p[0] for p in pairs]
    er_ = [p[1] for p in pairs]
    y = indicators(cr, er_)
    up, down, same = transitions(cr)
    assert sum(y[Measure.IC]) + down + sum(y[Measure.CC]) == len(pairs) - 1
    assert sum(y[Measure.IC]) == up and sum(y[Measure.CC]) == same
    e_up, _e_down, e_same = transitions(er_)
    assert sum(y[Measure.IE]) == e_up and sum(y[Measure.CE]) <= e_same
    for values in y.values():
        assert 0.0 <= f_measure(sum(values), len(pairs)) <= 100.0


# -- the paper's Tables 11-13 from the bundled constructed data -----------------------------------
TABLES_11_12 = {
    ("TI", "IC"): (1, 115, "0.87"), ("DI", "IC"): (1, 129, "0.78"),
    ("TI", "CC"): (113, 115, "98"), ("DI", "CC"): (127, 129, "98"),
    ("TI", "IE"): (25, 115, "22"), ("DI", "IE"): (18, 129, "14"),
    ("TI", "CE"): (2, 115, "1.7"), ("DI", "CE"): (2, 129, "1.6"),
    ("TI", "LTE"): (12, 115, "10"), ("DI", "LTE"): (6, 129, "4.7"),
}  # fmt: skip


def test_tables_11_and_12() -> None:
    log = read_interaction_logs(example_file("paper-000", "interactions/sessions.jsonl"))
    notes = read_annotations(example_file("paper-000", "interactions/annotations.csv"))
    report = measure_interactions(log, notes)
    for (set_, measure), (total, count, printed) in TABLES_11_12.items():
        row = report.result(set_, measure)
        assert (row.sum, row.count) == (total, count)
        assert row.rate == pytest.approx(100 * total / count)
        assert paper_rounding(row.rate) == printed
    data = report.to_dict()
    assert data["TI"]["CC"] == {"sum": 113, "count": 115, "rate": pytest.approx(98.2608695652)}


def test_table_13() -> None:
    log = read_interaction_logs(example_file("paper-000", "recognition/sessions.jsonl"))
    notes = read_annotations(example_file("paper-000", "recognition/annotations.csv"))
    report = measure_recognition(log, notes)
    assert (report.nct, report.tin, report.ncv, report.din) == (28, 35, 161, 290)
    assert report.rrt == 80.0 and paper_rounding(report.rrt, 3) == "80"
    assert report.rrv == pytest.approx(55.517, abs=1e-3) and paper_rounding(report.rrv, 3) == "55.5"
    rrt, rrv = report.rrt, report.rrv
    assert rrt is not None and rrv is not None
    assert rrt - rrv == pytest.approx(24.5, abs=0.05)  # "RRT is 24.5 points higher than RRV"


def test_recognition_by_answer_and_false_touches() -> None:
    log = read_interaction_logs(io.StringIO(_log(2)))
    rows = [
        {"session": "s1", "component": 1, "true_touch": "NON-TOUCHED", "true_answer": "NEGATIVE"},
        {"session": "s1", "component": 2, "true_answer": "AFFIRMATIVE"},
    ]
    report = measure_recognition(log, Annotations.from_records(rows))
    assert (report.tin, report.false_touches, report.ncv, report.din) == (0, 1, 1, 2)
    assert report.rrt is None
    with pytest.raises(er.InputError, match="nothing to recognise"):
        measure_recognition(log, Annotations.from_records([{"session": "s1", "component": 1}]))


def test_normalise_utterance() -> None:
    assert normalise_utterance("  Yes, I LIKE chocolates! ") == "yes i like chocolates"
    assert normalise_utterance(None) == ""


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_any_cut_or_corruption_is_a_named_error(data: st.DataObject) -> None:
    text = _log(3)
    cut = data.draw(st.integers(0, len(text)), label="cut")
    junk = data.draw(st.text(max_size=5), label="junk")
    broken = text[:cut] + junk
    stream = io.StringIO(broken)
    stream.name = "cut.jsonl"
    try:
        log = read_interaction_logs(stream)
    except er.InputError as exc:
        assert str(exc).startswith("cut.jsonl:") or "no interaction logs" in str(exc)
    else:
        assert len(log.components) <= 3
    relaxed = io.StringIO(broken)
    relaxed.name = "cut.jsonl"
    log = read_interaction_logs(relaxed, skip_bad=True)  # never raises for bad lines
    assert all(str(s).startswith("cut.jsonl:") for s in log.skipped)


@settings(max_examples=60, deadline=None)
@given(st.text(max_size=200))
def test_annotation_garbage_is_input_error_only(text: str) -> None:
    stream = io.StringIO("session,component,set,cr,er\n" + text)
    stream.name = "g.csv"
    try:
        read_annotations(stream)
    except er.InputError as exc:
        assert str(exc).startswith("g.csv:")
