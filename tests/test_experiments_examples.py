"""The bundled example data: shipped in the package, labelled, and what the constructor builds."""

from __future__ import annotations

from importlib import resources

import pytest

import empathy_rules as er
from empathy_rules.experiments import EXAMPLE_LABEL, example_file
from empathy_rules.experiments._construct import example_files
from empathy_rules.experiments._construct_study import (
    PAPER_001_ANOVA,
    construct_study,
    one_way_f,
    study_example_files,
)


def test_bundled_files_are_the_constructors_output() -> None:
    q = er.load_default().questionnaires["paper-000-sd"]
    root = resources.files("empathy_rules") / "_data" / "examples" / "paper-000"
    for relative, text in example_files(q).items():
        shipped = root.joinpath(*relative.split("/")).read_text(encoding="utf-8")
        assert shipped == text, f"rebuild {relative} with experiments._construct.example_files"


def test_bundled_study_is_the_constructors_output() -> None:
    root = resources.files("empathy_rules") / "_data" / "examples" / "paper-001"
    for relative, text in study_example_files().items():
        shipped = root.joinpath(*relative.split("/")).read_text(encoding="utf-8")
        assert shipped == text, f"rebuild {relative} with _construct_study.study_example_files"
    assert EXAMPLE_LABEL in root.joinpath("README.md").read_text(encoding="utf-8")


def test_constructed_study_has_the_papers_design_and_f_values() -> None:
    rows = construct_study()
    assert len(rows) == 192 and len({r["participant"] for r in rows}) == 16
    groups: dict[str, set[str]] = {}
    for r in rows:
        groups.setdefault(r["feedback"], set()).add(r["participant"])
        assert isinstance(r["score"], int) and 0 <= r["score"] <= 1800
    assert sorted(len(g) for g in groups.values()) == [4, 4, 4, 4]
    assert round(one_way_f(rows, "feedback"), 2) == PAPER_001_ANOVA["feedback"]["F"]
    assert round(one_way_f(rows, "behaviour"), 2) == PAPER_001_ANOVA["behaviour"]["F"]
    mean = {b: sum(r["score"] for r in rows if r["behaviour"] == b) / 48 for b in
            ("low", "medium", "high", "either")}  # fmt: skip
    ranked = sorted(mean, key=mean.__getitem__)
    assert ranked[0] == "medium" and set(ranked[2:]) == {"low", "either"}
    assert round(one_way_f(construct_study(3.0, 5.0), "feedback"), 2) == 3.0


def test_examples_are_labelled_as_constructed() -> None:
    root = resources.files("empathy_rules") / "_data" / "examples" / "paper-000"
    assert EXAMPLE_LABEL in root.joinpath("README.md").read_text(encoding="utf-8")
    for folder in ("questionnaire", "interactions", "recognition"):
        assert EXAMPLE_LABEL in root.joinpath(folder, "README.md").read_text(encoding="utf-8")


def test_unknown_example_and_file() -> None:
    with pytest.raises(er.InputError, match="unknown example `paper-999`"):
        example_file("paper-999", "questionnaire/responses.csv")
    with pytest.raises(er.InputError, match="has no file"):
        example_file("paper-000", "nothing.csv")
