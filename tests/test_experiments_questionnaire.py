"""The questionnaire kind, FFV/EFV, t-tests and the constructed Tables 7-9 (paper 000 §4.1)."""

from __future__ import annotations

import io
import math
import random
import shutil
import textwrap
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

import empathy_rules as er
from empathy_rules.experiments import (
    Questionnaire,
    Responses,
    TTestKind,
    analyse_questionnaire,
    example_file,
    read_responses,
)
from empathy_rules.experiments._construct import (
    NOT_SIGNIFICANT,
    PAPER_TABLE_7,
    PAPER_TABLE_8,
)
from empathy_rules.knowledge.resources import bundled


@pytest.fixture(scope="module")
def kb() -> er.KnowledgeBase:
    return er.load_default()


@pytest.fixture(scope="module")
def sd(kb: er.KnowledgeBase) -> Questionnaire:
    q: Questionnaire = kb.section("questionnaires")["paper-000-sd"]
    return q


def _rule_set(tmp_path: Path, questionnaire_yaml: str) -> Path:
    root = tmp_path / "rules"
    root.mkdir()
    shutil.copy(bundled("rules/default/concepts.yaml"), root / "concepts.yaml")
    (root / "q.yaml").write_text(textwrap.dedent(questionnaire_yaml), encoding="utf-8")
    return root


MINI = """\
kind: questionnaire
version: 1
questionnaires:
  mini:
    scale: {min: 1, max: 7%s}
    factors:
      familiarity: {label: FFV}
      enjoyment: {label: EFV}
    items:
      kind-cruel: {pair: [kind, cruel], positive: kind, factors: [familiarity]}
      dull-exciting: {pair: [dull, exciting], positive: exciting, factors: [enjoyment]}
      good-bad: {pair: [good, bad], positive: good, factors: [familiarity, enjoyment]}
    conditions:
      TC1: {answer: AFFIRMATIVE, touch: TOUCHED}
      TC2: {answer: NOTHING, touch: NON-TOUCHED}
    robots:
      A: {policy: combined}
      B: {policy: tbc}
"""


def _mini(tmp_path: Path, extra: str = "") -> Questionnaire:
    q: Questionnaire = er.load(_rule_set(tmp_path, MINI % extra)).section("questionnaires")["mini"]
    return q


# -- the kind ----------------------------------------------------------------------------------
def test_bundled_table_6_reading(sd: Questionnaire) -> None:
    assert len(sd.items) == 16
    assert [len(sd.items_of(f.id)) for f in sd.factors] == [12, 7]
    assert {f.label for f in sd.factors} == {"FFV", "EFV"}
    assert all(i.positive == i.pair[0] for i in sd.items)
    assert [c.id for c in sd.conditions] == [f"TC{n}" for n in range(1, 14)]
    tc13 = sd.conditions[-1]
    assert (tc13.answer, tc13.touch) == ("AFFIRMATIVE", "NON-TOUCHED")
    assert (sd.scale.min, sd.scale.max) == (1, 7)


def test_compiles_equal_twice(tmp_path: Path) -> None:
    assert _mini(tmp_path) == er.load(tmp_path / "rules").section("questionnaires")["mini"]


@pytest.mark.parametrize(
    ("change", "code"),
    [
        (("factors: [familiarity]}", "factors: [familiarty]}"), "E901"),
        (("positive: kind,", "positive: kindly,"), "E902"),
        (("{min: 1, max: 7", "{min: 7, max: 1"), "E903"),
        (("pair: [good, bad]", "pair: [cruel, kind]"), "E904"),
        (("pair: [good, bad]", "pair: [good, good]"), "E904"),
        (("answer: AFFIRMATIVE, touch: TOUCHED", "answer: TOUCHED"), "E905"),
        (("touch: NON-TOUCHED", "touch: NON-TOUCHD"), "E301"),
    ],
)
def test_author_mistakes_are_diagnostics(
    tmp_path: Path, change: tuple[str, str], code: str
) -> None:
    text = (MINI % "").replace(*change)
    assert text != MINI % ""
    found = er.check(_rule_set(tmp_path, text))
    assert code in {d.code for d in found if d.is_error}, [d.format() for d in found]
    first = next(d for d in found if d.code == code)
    assert first.location.file.endswith("q.yaml") and first.location.line > 1


def test_factor_without_items_warns(tmp_path: Path) -> None:
    text = (MINI % "").replace(
        "      enjoyment: {label: EFV}\n", "      enjoyment: {label: EFV}\n      spare: {}\n"
    )
    found = er.check(_rule_set(tmp_path, text))
    assert [d.code for d in found] == ["W901"]


# -- responses and factor values ----------------------------------------------------------------
def _rows(ratings: dict[tuple[str, str, str], list[int]]) -> list[dict[str, object]]:
    items = ["kind-cruel", "dull-exciting", "good-bad"]
    return [
        {"subject": s, "robot": r, "tc": tc, "item": item, "rating": v}
        for (s, r, tc), values in ratings.items()
        for item, v in zip(items, values, strict=True)
    ]


def test_factor_value_is_percentage_of_total(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    data = {("s1", "A", "TC1"): [7, 5, 6], ("s1", "B", "TC1"): [4, 4, 4],
            ("s2", "A", "TC1"): [6, 6, 7], ("s2", "B", "TC1"): [3, 5, 5]}  # fmt: skip
    report = analyse_questionnaire(Responses.from_records(q, _rows(data)))
    # FFV: kind-cruel and good-bad; EFV: dull-exciting and good-bad
    assert report.value("FFV", "A", "TC1") == pytest.approx(100 * (7 + 6 + 6 + 7) / 28)
    assert report.value("EFV", "B", "TC1") == pytest.approx(100 * (4 + 4 + 5 + 5) / 28)
    assert report.value("familiarity", "A") == report.value("FFV", "A", "TC1")


def test_reverse_scored_and_of_range(tmp_path: Path) -> None:
    q = _mini(tmp_path, ", high: second")  # 7 sits at the second adjective printed
    data = {("s1", "A", "TC1"): [1, 7, 1], ("s1", "B", "TC1"): [7, 1, 7],
            ("s2", "A", "TC1"): [1, 7, 1], ("s2", "B", "TC1"): [7, 1, 7]}  # fmt: skip
    report = analyse_questionnaire(Responses.from_records(q, _rows(data)))
    # kind-cruel and good-bad have the positive pole first: 1 there means 7 (the positive pole)
    assert report.value("FFV", "A") == 100.0
    assert report.value("EFV", "A") == 100.0
    assert report.value("FFV", "B") == pytest.approx(100 / 7)


def test_of_range_basis(tmp_path: Path) -> None:
    text = (MINI % "").replace("    factors:\n", "    score: of-range\n    factors:\n", 1)
    q = er.load(_rule_set(tmp_path, text)).section("questionnaires")["mini"]
    data = {("s1", "A", "TC1"): [1, 1, 1], ("s1", "B", "TC1"): [4, 4, 4]}
    report = analyse_questionnaire(Responses.from_records(q, _rows(data)), test="welch")
    assert report.value("FFV", "A") == 0.0
    assert report.value("FFV", "B") == 50.0


def test_ttests_are_scipys(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    rng = random.Random(4)
    data = {(f"s{k}", r, "TC1"): [rng.randint(1, 7) for _ in range(3)]
            for k in range(8) for r in "AB"}  # fmt: skip
    responses = Responses.from_records(q, _rows(data))

    def ffv(s: str, r: str) -> float:
        v = data[(s, r, "TC1")]
        return 100 * (v[0] + v[2]) / 14

    subjects = [f"s{k}" for k in range(8)]
    a = [ffv(s, "A") for s in subjects]
    b = [ffv(s, "B") for s in subjects]
    paired = analyse_questionnaire(responses).ttest("FFV", "TC1")
    assert paired.test is TTestKind.PAIRED
    assert paired.pvalue == pytest.approx(stats.ttest_rel(a, b).pvalue)
    assert paired.df == 7
    welch = analyse_questionnaire(responses, test="welch").ttest("FFV", "TC1")
    expected = stats.ttest_ind(a, b, equal_var=False)
    assert welch.statistic == pytest.approx(expected.statistic)
    assert welch.pvalue == pytest.approx(expected.pvalue)
    strict = analyse_questionnaire(responses, alpha=1e-12).ttest("FFV", "TC1")
    assert not strict.significant


# -- bad input ----------------------------------------------------------------------------------
GOOD = "subject,robot,tc,item,rating\n" + "".join(
    f"s1,{r},TC1,{i},5\n" for r in "AB" for i in ("kind-cruel", "dull-exciting", "good-bad")
)


@pytest.mark.parametrize(
    ("bad_line", "message"),
    [
        ("s1,A,TC1,kind-cruel,8", "outside the scale 1-7"),
        ("s1,A,TC1,kind-cruel,0", "outside the scale 1-7"),
        ("s1,A,TC1,kind-cruel,4.5", "outside the scale 1-7"),
        ("s1,A,TC1,kind-cruel,five", "not a number"),
        ("s1,A,TC99,kind-cruel,5", "unknown test condition `TC99`"),
        ("s1,C,TC1,kind-cruel,5", "unknown robot `C`"),
        ("s1,A,TC1,kind-crual,5", "did you mean `kind-cruel`"),
        ("s1,A,TC1,kind-cruel", "has 4 fields"),
    ],
)
def test_bad_rows_name_file_and_line(tmp_path: Path, bad_line: str, message: str) -> None:
    q = _mini(tmp_path)
    lines = GOOD.splitlines()
    lines[1] = bad_line  # replaces the first A row
    path = tmp_path / "responses.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(er.InputError, match=message) as caught:
        read_responses(path, q)
    assert f"{path}:2:" in str(caught.value)


def test_missing_item_and_duplicates(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    lines = GOOD.splitlines()
    missing = "\n".join(lines[:2] + lines[3:]) + "\n"
    with pytest.raises(er.InputError, match="misses item dull-exciting for robot A in TC1"):
        read_responses(io.StringIO(missing), q)
    twice = GOOD + "s1,A,TC1,good-bad,6\n"
    with pytest.raises(er.InputError, match="twice"):
        read_responses(io.StringIO(twice), q)


def test_skip_bad_names_every_skipped_row(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    text = GOOD + "s2,A,TC1,kind-cruel,9\ns2,A,TC2,kind-cruel,5\n"
    responses = read_responses(io.StringIO(text), q, skip_bad=True)
    reasons = [str(s) for s in responses.skipped]
    assert len(reasons) == 2
    assert "<stream>:8: rating `9` is outside the scale" in reasons[0]
    assert "misses items dull-exciting, good-bad" in reasons[1]
    assert len(responses.ratings) == 6


def test_header_and_file_problems(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    with pytest.raises(er.InputError, match="lacks column rating"):
        read_responses(io.StringIO("subject,robot,tc,item\n"), q)
    with pytest.raises(er.InputError, match="no such file"):
        read_responses(tmp_path / "nope.csv", q)
    with pytest.raises(er.InputError, match="is empty"):
        read_responses(io.StringIO(""), q)
    (tmp_path / "latin.csv").write_bytes(b"subject,robot,tc,item,rating\n\xe9,A,TC1,x,1\n")
    with pytest.raises(er.InputError, match="not UTF-8"):
        read_responses(tmp_path / "latin.csv", q)


def test_paired_test_needs_both_robots(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    data = {("s1", "A", "TC1"): [5, 5, 5], ("s1", "B", "TC1"): [4, 4, 4],
            ("s2", "A", "TC1"): [6, 6, 6]}  # fmt: skip
    responses = Responses.from_records(q, _rows(data))
    with pytest.raises(er.InputError, match="s2 rated only one"):
        analyse_questionnaire(responses)
    assert analyse_questionnaire(responses, test="welch").ttest("FFV").n == (2, 1)
    with pytest.raises(er.InputError, match="alpha"):
        analyse_questionnaire(responses, alpha=1.5)
    with pytest.raises(er.InputError, match="unknown t-test"):
        analyse_questionnaire(responses, test="student")


# -- properties ---------------------------------------------------------------------------------
ratings_blocks = st.lists(st.lists(st.integers(1, 7), min_size=3, max_size=3), min_size=2,
                          max_size=6)  # fmt: skip


@pytest.fixture(scope="module")
def mini(tmp_path_factory: pytest.TempPathFactory) -> Questionnaire:
    return _mini(tmp_path_factory.mktemp("q"))


@settings(max_examples=40, deadline=None)
@given(a=ratings_blocks, b=ratings_blocks, seed=st.integers(0, 10_000))
def test_values_in_range_and_permutation_invariant(
    mini: Questionnaire, a: list[list[int]], b: list[list[int]], seed: int
) -> None:
    q = mini
    n = min(len(a), len(b))
    data = {(f"s{k}", "A", "TC1"): a[k] for k in range(n)}
    data |= {(f"s{k}", "B", "TC1"): b[k] for k in range(n)}
    rows = _rows(data)
    report = analyse_questionnaire(Responses.from_records(q, rows))
    for v in report.values:
        assert 0.0 <= v.percent <= 100.0
        block = a if v.robot == "A" else b
        items = (0, 2) if v.label == "FFV" else (1, 2)
        all_seven = all(block[k][i] == 7 for k in range(n) for i in items)
        assert (v.percent == 100.0) == all_seven
    # permuting the rows and renaming the subjects changes nothing
    rng = random.Random(seed)
    names = {f"s{k}": f"p{rng.randrange(10**6)}-{k}" for k in range(n)}
    shuffled = [dict(r, subject=names[str(r["subject"])]) for r in rows]
    rng.shuffle(shuffled)
    again = analyse_questionnaire(Responses.from_records(q, shuffled))
    assert [(v.label, v.robot, v.condition, v.percent) for v in again.values] == [
        (v.label, v.robot, v.condition, v.percent) for v in report.values
    ]
    for t1, t2 in zip(report.tests, again.tests, strict=True):
        assert (t1.pvalue is None) == (t2.pvalue is None)
        if t1.pvalue is not None and t2.pvalue is not None:
            assert math.isclose(t1.pvalue, t2.pvalue, rel_tol=1e-9, abs_tol=1e-12)


# -- the constructed Tables 7-9 -----------------------------------------------------------------
UNREACHABLE = {("FFV", "TC13", "A"), ("EFV", "TC5", "B")}
"""Cells whose printed one-decimal value no 11-subject data set reaches (sum / 924, / 539)."""


def test_constructed_tables_7_and_8(sd: Questionnaire) -> None:
    report = analyse_questionnaire(
        read_responses(example_file("paper-000", "questionnaire/responses.csv"), sd)
    )
    assert report.subjects == 11
    for label, table in (("FFV", PAPER_TABLE_7), ("EFV", PAPER_TABLE_8)):
        for tc, printed in table.items():
            for robot, value in zip("AB", printed, strict=True):
                got = report.value(label, robot, tc)
                if (label, tc, robot) in UNREACHABLE:
                    assert abs(got - value) < 0.08
                else:
                    assert f"{got:.1f}" == f"{value:.1f}", (label, tc, robot, got)
            test = report.ttest(label, tc)
            assert test.significant == (tc not in NOT_SIGNIFICANT), (label, tc, test.pvalue)
    # Table 9: robot A above robot B in both factors, significantly; the pooled values are
    # what Tables 7-8 imply (their means), not the printed 84.7/64.0 and 78.3/66.2.
    ffv, efv = report.ttest("FFV"), report.ttest("EFV")
    assert ffv.significant and efv.significant
    assert ffv.percents[0] == pytest.approx(
        sum(v[0] for v in PAPER_TABLE_7.values()) / 13, abs=0.05
    )
    assert efv.percents[1] == pytest.approx(
        sum(v[1] for v in PAPER_TABLE_8.values()) / 13, abs=0.05
    )


@settings(max_examples=60, deadline=None)
@given(text=st.text(max_size=200))
def test_response_garbage_is_input_error_only(mini: Questionnaire, text: str) -> None:
    stream = io.StringIO("subject,robot,tc,item,rating\n" + text)
    stream.name = "g.csv"
    try:
        responses = read_responses(stream, mini)
    except er.InputError as exc:
        assert str(exc).startswith("g.csv:")
    else:
        assert all(1 <= r.rating <= 7 for r in responses.ratings)
