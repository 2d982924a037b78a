"""The questionnaire kind, FFV/EFV, t-tests and the constructed Tables 7-9 (paper 000 §4.1)."""

from __future__ import annotations

import csv
import io
import json
import math
import random
import re
import shutil
import textwrap
from collections.abc import Iterable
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
from empathy_rules.experiments._common import SkippedRow, open_text
from empathy_rules.experiments._construct import (
    NOT_SIGNIFICANT,
    PAPER_TABLE_7,
    PAPER_TABLE_8,
)
from empathy_rules.knowledge.resources import bundled

from .conftest import RunCli


@pytest.fixture(scope="module")
def kb() -> er.KnowledgeBase:
    return er.load_default()


@pytest.fixture(scope="module")
def sd(kb: er.KnowledgeBase) -> Questionnaire:
    q: Questionnaire = kb.questionnaires["paper-000-sd"]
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
    q: Questionnaire = er.load(_rule_set(tmp_path, MINI % extra)).questionnaires["mini"]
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
    assert _mini(tmp_path) == er.load(tmp_path / "rules").questionnaires["mini"]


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
    q = er.load(_rule_set(tmp_path, text)).questionnaires["mini"]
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
    assert reasons[1].startswith("<stream>:9: left out with the incomplete block of subject")
    assert "misses items dull-exciting, good-bad" in reasons[1]
    assert len(responses.ratings) == 6


def test_skip_bad_names_each_row_of_an_incomplete_block(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    lines = GOOD.splitlines()
    lines[2] = "s1,A,TC1,dull-exciting,0"  # line 3: the block's other rows are lines 2 and 4
    text = "\n".join(lines) + "\n"
    with pytest.raises(er.InputError, match=r"^<stream>:3: rating `0` is outside"):
        read_responses(io.StringIO(text), q)
    skipped = read_responses(io.StringIO(text), q, skip_bad=True).skipped
    assert [(s.line, s.reason.split(",")[0]) for s in skipped] == [
        (3, "rating `0` is outside the scale 1-7 (whole numbers)"),
        (2, "left out with the incomplete block of subject `s1` / robot A / TC1"),
        (4, "left out with the incomplete block of subject `s1` / robot A / TC1"),
    ]
    assert all("misses item dull-exciting" in s.reason for s in skipped[1:])


# a paired design over three subjects and two TCs; s1's robot A block in TC1 gets a bad rating
PAIRED = {
    (s, r, tc): v
    for (s, r, tc), v in zip(
        [(s, r, tc) for tc in ("TC1", "TC2") for r in "AB" for s in ("s1", "s2", "s3")],
        [[7, 6, 5], [6, 6, 7], [7, 4, 6], [3, 2, 4], [4, 5, 3], [2, 2, 4],
         [5, 6, 6], [7, 7, 5], [6, 5, 7], [4, 3, 3], [2, 4, 5], [5, 3, 2]],
        strict=True,
    )
}  # fmt: skip


def _csv(rows: list[dict[str, object]]) -> str:
    return "subject,robot,tc,item,rating\n" + "".join(
        f"{r['subject']},{r['robot']},{r['tc']},{r['item']},{r['rating']}\n" for r in rows
    )


def _lines_of(rows: list[dict[str, object]], subject: str, tc: str) -> set[int]:
    return {n + 2 for n, r in enumerate(rows) if (r["subject"], r["tc"]) == (subject, tc)}


def _numbers(skipped: Iterable[SkippedRow]) -> list[int]:
    """The line of every skipped row, sorted; each must have one."""
    lines = [s.line for s in skipped]
    assert None not in lines
    return sorted(line for line in lines if line is not None)


def test_skip_bad_paired_leaves_the_unpaired_block_out(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    rows = _rows(PAIRED)
    bad = next(
        n for n, r in enumerate(rows) if (r["subject"], r["robot"], r["tc"]) == ("s1", "A", "TC1")
    )
    rows[bad] = dict(rows[bad], rating=8)
    path = tmp_path / "r.csv"
    path.write_text(_csv(rows), encoding="utf-8")
    with pytest.raises(er.InputError, match=rf"^{re.escape(str(path))}:{bad + 2}: rating `8`"):
        read_responses(path, q)
    responses = read_responses(path, q, skip_bad=True)
    report = analyse_questionnaire(responses)
    # every row of s1 in TC1 is named, each once: the bad one, the rest of its block, and the
    # robot B block it leaves unpaired
    assert _numbers(report.skipped) == sorted(_lines_of(rows, "s1", "TC1"))
    unpaired = [s for s in report.skipped if s.reason.startswith("unpaired after skipping")]
    assert len(unpaired) == 3 and all("robot B / TC1" in s.reason for s in unpaired)
    assert all(str(s).startswith(f"{path}:") for s in report.skipped)
    # TC1 is over s2 and s3 for both robots and both factors; s1 still counts in TC2 and overall
    for label in ("FFV", "EFV"):
        assert report.ttest(label, "TC1").n == (2, 2)
        assert report.ttest(label, "TC2").n == (3, 3)
        assert report.ttest(label).n == (3, 3)
    ffv = {(s, r, tc): 100 * (v[0] + v[2]) / 14 for (s, r, tc), v in PAIRED.items()}
    assert report.value("FFV", "B", "TC1") == pytest.approx(
        (ffv[("s2", "B", "TC1")] + ffv[("s3", "B", "TC1")]) / 2
    )
    pooled_b = [v for (s, r, tc), v in PAIRED.items() if r == "B" and (s, tc) != ("s1", "TC1")]
    assert report.value("FFV", "B") == pytest.approx(
        100 * sum(v[0] + v[2] for v in pooled_b) / (14 * len(pooled_b))
    )
    assert report.ttest("FFV", "TC1").pvalue == pytest.approx(
        stats.ttest_rel(
            [ffv[(s, "A", "TC1")] for s in ("s2", "s3")],
            [ffv[(s, "B", "TC1")] for s in ("s2", "s3")],
        ).pvalue
    )
    # Welch needs no pairs: s1's robot B block stays in TC1
    welch = analyse_questionnaire(responses, test="welch")
    assert welch.ttest("FFV", "TC1").n == (2, 3)
    assert not any(s.reason.startswith("unpaired") for s in welch.skipped)
    # asking for errors on the same responses names the block's first line, no skipping
    with pytest.raises(er.InputError, match="in TC1, s1 rated only one") as caught:
        analyse_questionnaire(responses, skip_bad=False)
    assert str(caught.value).startswith(f"{path}:{_numbers(unpaired)[0]}:")


def test_unpaired_block_is_an_error_with_file_and_line(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    rows = [r for r in _rows(PAIRED) if (r["subject"], r["robot"], r["tc"]) != ("s2", "A", "TC2")]
    path = tmp_path / "r.csv"
    path.write_text(_csv(rows), encoding="utf-8")
    responses = read_responses(path, q)  # every row is well-formed
    first_b = min(_lines_of(rows, "s2", "TC2"))
    with pytest.raises(er.InputError, match="in TC2, s2 rated only one") as caught:
        analyse_questionnaire(responses)
    assert str(caught.value).startswith(f"{path}:{first_b}: a paired t-test")
    assert "skip_bad=True" in str(caught.value)  # not given: a way out (the CLI says --skip-bad)
    report = analyse_questionnaire(read_responses(path, q, skip_bad=True))
    assert _numbers(report.skipped) == sorted(_lines_of(rows, "s2", "TC2"))
    assert report.ttest("EFV", "TC2").n == (2, 2)
    # a between-subjects design has nothing left to pair: an error, not an empty report
    between = _rows({("s1", "A", "TC1"): [5, 5, 5], ("s2", "B", "TC1"): [4, 4, 4]})
    responses = Responses.from_records(q, between, skip_bad=True)
    with pytest.raises(er.InputError, match="no subject rated both robots A and B"):
        analyse_questionnaire(responses)
    assert analyse_questionnaire(responses, test="welch").ttest("FFV").n == (1, 1)


def test_hand_built_partial_blocks_are_an_error(tmp_path: Path) -> None:
    q = _mini(tmp_path)
    full = Responses.from_records(q, _rows(PAIRED))
    # s1's robot A block in TC1 holds only its EFV item: FFV in TC1 cannot be paired
    dropped = {("s1", "A", "TC1", "kind-cruel"), ("s1", "A", "TC1", "good-bad")}
    ratings = tuple(
        r for r in full.ratings if (r.subject, r.robot, r.condition, r.item) not in dropped
    )
    partial = Responses(q, ratings, skip_bad=True)
    with pytest.raises(er.InputError, match=r"FFV in TC1: .* s1 rated only one") as caught:
        analyse_questionnaire(partial)
    assert "skip" not in str(caught.value)


def _audit_copies(tmp_path: Path) -> dict[str, tuple[Path, int, set[int]]]:
    """The audit's broken copies of the bundled responses: first bad line, lines left out."""
    lines = open_text(example_file("paper-000", "questionnaire/responses.csv"))[1].splitlines()
    rows = list(csv.DictReader(lines))
    assert (rows[3]["item"], rows[8]["item"], rows[18]["item"]) == (
        "warm-cold", "altruistic-selfish", "safe-dangerous")  # fmt: skip
    assert all((r["subject"], r["robot"]) == ("S01", "A") for r in rows[:32])

    def s01(keep: list[dict[str, str]], tcs: tuple[str, ...]) -> set[int]:
        return {n + 2 for n, r in enumerate(keep) if r["subject"] == "S01" and r["tc"] in tcs}

    bad = [*lines]
    for line, value in ((5, "8"), (10, "0"), (20, "4.5")):
        bad[line - 1] = bad[line - 1].rsplit(",", 1)[0] + "," + value
    miss = lines[:6] + lines[7:]  # drops line 7, S01 / A / TC1 / distinct-vague
    tc = [*lines]
    tc[2] = tc[2].replace(",TC1,", ",TC14,")
    out = {}
    for name, copy, first, tcs in (("q_bad", bad, 5, ("TC1", "TC2")), ("q_miss", miss, 2, ("TC1",)),
                                   ("q_tc", tc, 3, ("TC1", "TC14"))):  # fmt: skip
        path = tmp_path / f"{name}.csv"
        path.write_text("\n".join(copy) + "\n", encoding="utf-8")
        out[name] = (path, first, s01(list(csv.DictReader(copy)), tcs))
    return out


def _named_lines(text: str, path: Path) -> list[int]:
    """Every line number the text report names for ``path`` (``path:2, 3, 4: reason``)."""
    found: list[int] = []
    for entry in text.split("row(s) skipped:", 1)[1].splitlines():
        head = entry.strip().removeprefix(f"{path}:")
        if head != entry.strip():
            numbers = head.split(": ", 1)[0]
            found += [int(n) for n in numbers.split(", ")]
    return found


@pytest.mark.parametrize("case", ["q_bad", "q_miss", "q_tc"])
def test_cli_skip_bad_paired_reports_every_row(cli: RunCli, tmp_path: Path, case: str) -> None:
    path, first_bad, left_out = _audit_copies(tmp_path)[case]
    code, out, err = cli("metrics", "questionnaire", str(path))
    assert code == 1 and out == "" and err.count("\n") == 1
    assert f"error: {path}:{first_bad}: " in err
    code, out, err = cli("metrics", "questionnaire", str(path), "--skip-bad")
    assert code == 0, err
    assert err == ""
    assert "paired t-test" in out and f"{len(left_out)} row(s) skipped:" in out
    named = _named_lines(out, path)
    assert sorted(named) == sorted(left_out)  # every row once, no other
    assert "unpaired after skipping" in out and "--skip-bad" not in out
    code, out, _ = cli("metrics", "questionnaire", str(path), "--skip-bad", "--format", "json")
    data = json.loads(out)
    assert sorted(s["line"] for s in data["skipped"]) == sorted(left_out)
    tc1 = [t for t in data["tests"] if t["condition"] == "TC1"]
    assert [t["n"] for t in tc1] == [[10, 10], [10, 10]]  # FFV and EFV over the same subjects
    code, out, _ = cli("metrics", "questionnaire", str(path), "--skip-bad", "--test", "welch",
                       "--format", "json")  # fmt: skip
    tc1 = [t for t in json.loads(out)["tests"] if t["condition"] == "TC1"]
    assert [t["n"] for t in tc1] == [[10, 11], [10, 11]]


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
